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
	$(BIN)/python -m pip install --quiet --upgrade "pip>=24" "setuptools>=68" wheel
	$(BIN)/python -m pip install --quiet -e ".[test,sweeps]" $(addprefix -e ,$(PLUGIN_DIRS))
	touch $@

run: setup
	$(BIN)/tcf $(ARGS)

test: setup
	$(BIN)/python -m pytest $(PYTEST_ARGS)

clean:
	rm -rf $(VENV) outputs multirun .pytest_cache
