# legbot: `make demo` runs the default scenario, `make test` runs the tests. Both set up
# everything first on a machine with Python 3.11, pip and apt (as root).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test bench system-deps docs clean reproduce-hexapod reproduce-hexapod-quick reproduce-titan8 \
	sensitivity-hexapod calibrate-hexapod validate-hexapod

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet -e '.[test,learn]'
	touch $@

# check_urdf (liburdfdom-tools) validates every robot URDF in the tests.
system-deps:
	@command -v check_urdf >/dev/null || { apt-get update -q && apt-get install -y -q liburdfdom-tools; }

demo: $(STAMP)
	$(BIN)/legbot run scenarios/demo.yaml --out logs/demo.mcap
	$(BIN)/legbot analyze logs/demo.mcap --plot logs/demo.png

test: $(STAMP) system-deps
	$(BIN)/pytest -q

bench: $(STAMP)
	$(BIN)/python bench/bench_demo.py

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

validate-hexapod: $(STAMP)
	$(BIN)/legbot sweep scenarios/hexapod/sweep-validation.yaml --jobs 2 --out sweeps/hexapod-validation
	$(BIN)/legbot report hexapod sweeps/hexapod-validation --out reports/hexapod-validation

# The TITAN-VIII paper's five experiments (sec. 6), then the report.
TITAN8 := 6.1-stride 6.2-climb 6.3-detour 6.4-detour-stride 6.5-detour-climb
reproduce-titan8: $(STAMP)
	mkdir -p logs/titan8
	for e in $(TITAN8); do $(BIN)/legbot run scenarios/titan8/$$e.yaml --quiet --out logs/titan8/$$e.mcap || exit 1; done
	$(BIN)/legbot report titan8 logs/titan8 --out reports/titan8

docs: $(STAMP)
	$(BIN)/legbot schema > docs/scenario.md

clean:
	rm -rf $(VENV) logs/*.mcap logs/*.png
