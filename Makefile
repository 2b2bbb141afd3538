# legbot: `make demo` runs the default scenario, `make test` runs the tests. Both set up
# everything first on a machine with Python 3.11, pip and apt (as root).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test bench system-deps docs clean reproduce-hexapod reproduce-hexapod-quick reproduce-titan8 reproduce-aquro reproduce-centauro reproduce-centauro-sweep reproduce-centauro-random reproduce-hyq reproduce-benchmark \
	sensitivity-hexapod calibrate-hexapod calibrate-hexapod-combinations calibrate-hexapod-compliance validate-hexapod

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet -e '.[test,learn,cluster,live]'
	touch $@

# check_urdf (liburdfdom-tools) validates every robot URDF in the tests; open3d needs libusb-1.0.
system-deps:
	@command -v check_urdf >/dev/null || { apt-get update -q && apt-get install -y -q liburdfdom-tools; }
	@ldconfig -p | grep -q libusb-1.0.so.0 || { apt-get update -q && apt-get install -y -q libusb-1.0-0; }

demo: $(STAMP) system-deps
	$(BIN)/legbot run scenarios/demo.yaml --out logs/demo.mcap
	$(BIN)/legbot analyze logs/demo.mcap --plot logs/demo.png

# Two pytest-xdist workers (one per core); a test file stays on one worker so its module
# fixtures (the shared simulation runs) run once. TEST_JOBS=0 runs in one process.
TEST_JOBS ?= 2
test: $(STAMP) system-deps
	$(BIN)/pytest -q -n $(TEST_JOBS) --dist loadfile

bench: $(STAMP) system-deps
	$(BIN)/python bench/bench_demo.py
	$(BIN)/python bench/bench_ddgng.py
	$(BIN)/python bench/bench_centauro.py
	$(BIN)/python bench/bench_hyq_footholds.py

# The tactile hexapod paper: 16 conditions x (method, blind) x 9 seeds, then the report.
reproduce-hexapod: $(STAMP)
	@start=$$(date +%s); $(BIN)/legbot sweep scenarios/hexapod/sweep.yaml --jobs 2 --out sweeps/hexapod && \
	  echo $$(( $$(date +%s) - start )) > sweeps/hexapod/wall_seconds
	$(BIN)/legbot train-error-model sweeps/hexapod
	$(BIN)/legbot report hexapod sweeps/hexapod --out reports/hexapod

reproduce-hexapod-quick: $(STAMP)
	$(BIN)/legbot sweep scenarios/hexapod/sweep-quick.yaml --jobs 2 --out sweeps/hexapod-quick
	$(BIN)/legbot train-error-model sweeps/hexapod-quick
	$(BIN)/legbot report hexapod sweeps/hexapod-quick --out reports/hexapod-quick

# Issue 13 (docs/results/hexapod/sensitivity.md): robot variants around the PRE-calibration hexapod
# (plate friction PyBullet's default, servo gain 0.3), their sweep over the four calibration cells,
# then the calibration cells and the reduced validation design with the shipped (calibrated) robot.
PRE := plate_friction=none position_gain=0.3
HEXAPOD_VARIANTS := shipped: plate-mu-0.2:plate_friction=0.2 plate-mu-1.0:plate_friction=1.0 \
  servo-kp-0.15:position_gain=0.15 foot-mu-0.6:foot_friction=0.6 foot-r-0.015:foot_radius=0.015 \
  foot-r-0.007:foot_radius=0.007 plate-short:plate_length=0.07,plate_center_z=-0.06
sensitivity-hexapod: $(STAMP)
	for v in $(HEXAPOD_VARIANTS); do $(BIN)/python robots/make_hexapod.py --variant sweeps/hexapod-variants/$${v%%:*} \
	  $(PRE) $$(echo $${v#*:} | tr , ' ') || exit 1; done
	$(BIN)/legbot sweep scenarios/hexapod/sweep-sensitivity.yaml --jobs 2 --out sweeps/hexapod-sensitivity
	mkdir -p reports && $(BIN)/python -m legbot.reports.hexapod_sensitivity scenarios/hexapod/sweep-sensitivity.yaml \
	  sweeps/hexapod-sensitivity --out reports/hexapod-sensitivity.md

calibrate-hexapod: $(STAMP)
	$(BIN)/legbot sweep scenarios/hexapod/sweep-calibration.yaml --jobs 2 --out sweeps/hexapod-calibration
	mkdir -p reports && $(BIN)/python -m legbot.reports.hexapod_sensitivity scenarios/hexapod/sweep-calibration.yaml \
	  sweeps/hexapod-calibration --out reports/hexapod-calibration.md

# Second calibration round: the calibrated robot with the four numbers that each moved ~10 cm alone.
calibrate-hexapod-combinations: $(STAMP)
	$(BIN)/python robots/make_hexapod.py --variant sweeps/hexapod-variants/cal
	$(BIN)/python robots/make_hexapod.py --variant sweeps/hexapod-variants/cal-short plate_length=0.07 plate_center_z=-0.06
	$(BIN)/legbot sweep scenarios/hexapod/sweep-combinations.yaml --jobs 2 --out sweeps/hexapod-combinations
	mkdir -p reports && $(BIN)/python -m legbot.reports.hexapod_sensitivity scenarios/hexapod/sweep-combinations.yaml \
	  sweeps/hexapod-combinations --reference cal --variant cal --out reports/hexapod-combinations.md

# Third calibration round: servo compliance (force cap, position gain) and 1 kg loose obstacles.
calibrate-hexapod-compliance: $(STAMP)
	$(BIN)/python robots/make_hexapod.py --variant sweeps/hexapod-variants/cal
	for v in 0.10 0.07 0.05; do $(BIN)/python robots/make_hexapod.py --variant sweeps/hexapod-variants/cal-kp-$$v position_gain=$$v || exit 1; done
	for v in 1.5 1.25 1.0; do $(BIN)/python robots/make_hexapod.py --variant sweeps/hexapod-variants/cal-effort-$$v joint_effort=$$v || exit 1; done
	$(BIN)/legbot sweep scenarios/hexapod/sweep-compliance.yaml --jobs 2 --out sweeps/hexapod-compliance
	$(BIN)/legbot sweep scenarios/hexapod/sweep-compliance-trap.yaml --jobs 2 --out sweeps/hexapod-compliance
	mkdir -p reports && $(BIN)/python -m legbot.reports.hexapod_sensitivity scenarios/hexapod/sweep-compliance.yaml \
	  sweeps/hexapod-compliance --reference cal --variant cal --out reports/hexapod-compliance.md

validate-hexapod: $(STAMP)
	$(BIN)/legbot sweep scenarios/hexapod/sweep-validation.yaml --jobs 2 --out sweeps/hexapod-validation
	$(BIN)/legbot report hexapod sweeps/hexapod-validation --out reports/hexapod-validation
	$(BIN)/legbot sweep scenarios/hexapod/sweep-validation-2.yaml --jobs 2 --out sweeps/hexapod-validation-2
	$(BIN)/legbot report hexapod sweeps/hexapod-validation-2 --out reports/hexapod-validation-2

# The TITAN-VIII paper's five experiments (sec. 6), then the report.
TITAN8 := 6.1-stride 6.2-climb 6.3-detour 6.4-detour-stride 6.5-detour-climb
reproduce-titan8: $(STAMP)
	mkdir -p logs/titan8
	for e in $(TITAN8); do $(BIN)/legbot run scenarios/titan8/$$e.yaml --quiet --out logs/titan8/$$e.mcap || exit 1; done
	$(BIN)/legbot report titan8 logs/titan8 --out reports/titan8

# The AQuRo paper: the S_STIM ramp, both injured-leg runs, the sudden obstacle, the ladder; then the report.
AQURO := ramp injured-rf injured-lh sudden-obstacle ladder
reproduce-aquro: $(STAMP)
	mkdir -p logs/aquro
	for e in $(AQURO); do $(BIN)/legbot run scenarios/aquro/$$e.yaml --quiet --out logs/aquro/$$e.mcap || exit 1; done
	$(BIN)/legbot report aquro logs/aquro --out reports/aquro

# The CENTAURO paper (sec. 3): obstacles A-D, A without StepOver and the three-obstacle course.
CENTAURO := A B C D A-no-stepover course
reproduce-centauro: $(STAMP) system-deps
	mkdir -p logs/centauro
	for s in $(CENTAURO); do $(BIN)/legbot run scenarios/centauro/$$s.yaml --quiet --out logs/centauro/$$s.mcap || exit 1; done
	$(BIN)/legbot report centauro logs/centauro --out reports/centauro

# The CENTAURO robustness test (sec. 3, Fig. 11): eight arrangements x five perturbed starts.
reproduce-centauro-sweep: $(STAMP) system-deps
	$(BIN)/legbot sweep scenarios/centauro/sweep.yaml --out logs/centauro-sweep
	$(BIN)/legbot report centauro logs/centauro-sweep --out reports/centauro-sweep

# 14 boxes of sizes and poses no shipped scenario uses (docs/results/centauro/random-boxes.md).
reproduce-centauro-random: $(STAMP) system-deps
	$(BIN)/legbot sweep scenarios/centauro/sweep-random.yaml --out logs/centauro-random
	$(BIN)/legbot report centauro logs/centauro-random --out reports/centauro-random

# The HyQ paper (sec. VII): pallet, four bars and a single bar, with vision and blind, 3 seeds
# each, then the report. The foothold classifier ships in the repository; regenerate it with
# `legbot train-foothold-classifier`.
reproduce-hyq: $(STAMP) system-deps
	$(BIN)/legbot sweep scenarios/hyq/sweep.yaml --jobs 2 --out sweeps/hyq
	$(BIN)/legbot report hyq sweeps/hyq --out reports/hyq

# Issue 11: every method x robot x course of the benchmark suite over its seeds, then the matrix.
# Failed runs (exit code 1) are in the report; a bad suite (2) or Ctrl-C (130) stops here. The wall
# time is that of this invocation (a resumed benchmark records only what it ran).
reproduce-benchmark: $(STAMP) system-deps
	@start=$$(date +%s); $(BIN)/legbot benchmark scenarios/benchmark/suite.yaml --jobs 2 --out sweeps/benchmark; \
	  code=$$?; [ $$code -le 1 ] || exit $$code; echo $$(( $$(date +%s) - start )) > sweeps/benchmark/wall_seconds
	$(BIN)/legbot report benchmark sweeps/benchmark --out reports/benchmark

docs: $(STAMP)
	$(BIN)/legbot schema > docs/scenario.md
	$(BIN)/legbot schema sweep > docs/sweep.md

clean:
	rm -rf $(VENV) logs/*.mcap logs/*.png
