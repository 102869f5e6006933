# The two commands of the README (`make demo`, `make test`) and their helpers.
# Every target sets itself up: .venv with the pinned packages, then a colcon build.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
WS := ros2_ws
REQ_STAMP := $(VENV)/.requirements-installed
BUILD_STAMP := $(WS)/install/.colcon-built
PACKAGE_FILES := $(wildcard src/*/package.xml src/*/setup.py src/*/setup.cfg)
PYTEST_ARGS ?= -n 2 --dist loadscope --durations=25

.PHONY: setup demo test check lint bench clean

setup: $(BUILD_STAMP)

$(REQ_STAMP): requirements.txt
	@test -x $(VPY) || $(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	@touch $@

$(BUILD_STAMP): $(REQ_STAMP) $(PACKAGE_FILES)
	cd $(WS) && COLCON_DEFAULTS_FILE=colcon-defaults.yaml ../$(VENV)/bin/colcon --log-base log build
	@touch $@

demo: setup
	./avionics fly --record bag_recordings/demo.mcap --overwrite --summary-json bag_recordings/demo-summary.json

test: setup
	source $(WS)/env.sh && python -m pytest $(PYTEST_ARGS)

# the quick loop: everything but the slow and the system tests (under 3 minutes on two cores)
check: setup
	source $(WS)/env.sh && python -m pytest $(PYTEST_ARGS) -m "not slow and not system"

lint: setup
	$(VENV)/bin/ruff check src tests

bench: setup
	./avionics bench

clean:
	rm -rf $(WS)/build $(WS)/install $(WS)/log
