"""Parameters of the Open3D terrain segmentation (legbot.perception.segmentation), apart so
that scenario schemas load without importing Open3D."""

import dataclasses

from legbot.config import field

CROP_LIMIT_M = 100.0  # the crop box's reach: beyond a LiDAR's range (the Puck's is 100 m)
MIN_CELL_M, MAX_CELL_M = 0.001, 1.0  # voxel, map cell and clustering distances: 1 mm to a robot's size
CELL_LIMITS_DOC = f"{MIN_CELL_M * 1000:g} mm to {MAX_CELL_M:g} m"


@dataclasses.dataclass(frozen=True)
class SegmentationParams:
    """Parameters of the segmentation pipeline (SI units)."""

    # a reversed crop kept no point (the robot drove blind into every obstacle); a crop beyond
    # CROP_LIMIT_M or a cell below MIN_CELL_M overflowed Open3D's and numpy's integer cell indices
    crop_ahead_m: tuple[float, float] = field((0.3, 3.5), doc="pass-through crop: x range [min, max] ahead of "
                                              f"the robot in its heading frame, each within {CROP_LIMIT_M:g} m",
                                              unit="m", min=-CROP_LIMIT_M, max=CROP_LIMIT_M)
    crop_side_m: float = field(1.5, doc=f"pass-through crop: half width across the heading, at most {CROP_LIMIT_M:g} m",
                               unit="m", gt=0, max=CROP_LIMIT_M)
    crop_z_m: tuple[float, float] = field((-0.3, 1.0), doc=f"pass-through crop: world z range [min, max], each "
                                          f"within {CROP_LIMIT_M:g} m", unit="m", min=-CROP_LIMIT_M, max=CROP_LIMIT_M)
    voxel_m: float = field(0.03, doc=f"voxel-grid cell (the paper's ~3 cm resolution), {CELL_LIMITS_DOC}", unit="m",
                           min=MIN_CELL_M, max=MAX_CELL_M)
    outlier_neighbours: int = field(10, doc="statistical outlier removal: neighbours", min=1)
    outlier_std_ratio: float = field(2.0, doc="statistical outlier removal: std ratio", gt=0)
    normal_radius_m: float = field(0.08, doc=f"neighbourhood radius for normals, at least {MIN_CELL_M * 1000:g} mm",
                                   unit="m", min=MIN_CELL_M)
    horizontal_deg: float = field(45.0, doc="a normal within this of vertical marks a horizontal surface",
                                  unit="deg", gt=0, max=90)
    plane_distance_m: float = field(0.04, doc="RANSAC plane inlier distance (ground, horizontal regions)",
                                    unit="m", gt=0)
    top_distance_m: float = field(0.02, doc="RANSAC inlier distance of an obstacle's top surface (tighter, "
                                  "so that front-face points near the edge stay out of its mean z)", unit="m", gt=0)
    cluster_eps_m: float = field(0.08, doc="clustering distance (DBSCAN eps, and the Euclidean clusters' step), "
                                 f"at least {MIN_CELL_M * 1000:g} mm", unit="m", min=MIN_CELL_M)
    cluster_min_points: int = field(12, doc="smallest cluster kept", min=1)
    face_min_height_m: float = field(0.25, doc="a sparse cluster (a thin wall or column seen face-on, dropped by "
                                     "the density clustering) is an obstacle when it rises this high above the ground; "
                                     "the range noise's tails stay below (at most 0.12 m seen)", unit="m", gt=0)
    cell_m: float = field(0.03, doc=f"x-y cell of the highest-point map, {CELL_LIMITS_DOC}", unit="m",
                          min=MIN_CELL_M, max=MAX_CELL_M)
    ransac_seed: int = field(0, doc="seed of the RANSAC plane fits' random generator, new for each segmentation", min=0)
    min_obstacle_height_m: float = field(0.06, doc="points lower than this above the ground are ground (above "
                                         "the ~5 cm drivable height and the 99.9th percentile of a 3 cm-noise "
                                         "LiDAR's ground points after filtering)", unit="m", min=0)

    def __post_init__(self):
        for name in ("crop_ahead_m", "crop_z_m"):
            low, high = getattr(self, name)
            if not low < high:
                raise ValueError(f"{name}: expected a range [min, max] with min < max, found [{low:g}, {high:g}]")
