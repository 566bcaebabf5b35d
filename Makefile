# Two commands on a fresh machine (Debian 12/13, root, Python 3.11): `make run`, `make test`.
# Both set everything up first (system packages, .venv, tcf and every in-tree plugin) and
# are quick when it is already done: the install step reruns only when a pyproject changes.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
PLUGIN_DIRS := $(sort $(dir $(wildcard plugins/*/pyproject.toml)))
STAMP := $(VENV)/.stamp-install
SYSTEM_STAMP := $(VENV)/.stamp-system
ARGS ?=
PYTEST_ARGS ?=
# make test: pytest-xdist workers (0: one process, in pytest's order); the work units start longest first
PYTEST_WORKERS ?= 2

.PHONY: setup system run test bench clean

setup: $(SYSTEM_STAMP) $(STAMP)

system:
	bash scripts/setup-system.sh

$(SYSTEM_STAMP): scripts/setup-system.sh | $(BIN)/python
	bash scripts/setup-system.sh
	touch $@

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml $(addsuffix pyproject.toml,$(PLUGIN_DIRS)) | $(BIN)/python
	$(BIN)/python -m pip install --quiet --upgrade "pip>=24" "setuptools>=77" wheel
	@# The core's distribution was called "tcf" (a name taken on the public index by an unrelated
	@# project); it is "tcf-clearing" now. A venv made before keeps the old one: drop it first
	@# (its uninstall would remove the tcf commands the new one installs).
	@if $(BIN)/python -m pip show tcf >/dev/null 2>&1; then $(BIN)/python -m pip uninstall --quiet -y tcf; fi
	$(BIN)/python -m pip install --quiet -e ".[test,sweeps]" $(addprefix -e ,$(PLUGIN_DIRS))
	@# sapien (tcf-sapien) pulls in opencv-python, the GUI build; both it and our
	@# opencv-python-headless provide cv2. Keep headless: drop the GUI build and restore the
	@# headless files it overwrote, at the headless version already installed. Idempotent.
	@if $(BIN)/python -m pip show opencv-python >/dev/null 2>&1; then \
	  v=$$($(BIN)/python -m pip show opencv-python-headless 2>/dev/null | sed -n 's/^Version: //p'); \
	  echo "opencv: removing opencv-python (pulled in by sapien), keeping opencv-python-headless $$v"; \
	  $(BIN)/python -m pip uninstall --quiet -y opencv-python; \
	  $(BIN)/python -m pip install --quiet --force-reinstall --no-deps "opencv-python-headless$${v:+==$$v}"; \
	fi
	$(BIN)/python -c "import cv2" || { echo "cv2 does not import after the opencv fix-up" >&2; exit 1; }
	touch $@

run: setup
	$(BIN)/tcf $(ARGS)

test: setup
	$(BIN)/python -m pytest -n $(PYTEST_WORKERS) --dist loadgroup --no-loadscope-reorder $(PYTEST_ARGS)

clean:
	rm -rf $(VENV) outputs multirun .pytest_cache
