# The README's commands.  Each sets itself up on a fresh machine:
# Debian packages (only when missing), the virtual environment .venv, the
# package build (incremental, build/py), then does its job.
SHELL := /bin/bash
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(PY) -m pip
BUILD := build/py
SOURCES := $(shell find cpp pgreport -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.py' -o -name '*.pyi' -o -name '*.toml' \)) CMakeLists.txt pyproject.toml

.PHONY: setup report test test-cpp test-asan test-py bench model clean

setup: $(VENV)/.installed

build/.system-packages: tools/system-packages.txt tools/setup-system.sh
	@bash tools/setup-system.sh
	@mkdir -p build && touch $@

$(VENV)/.deps: tools/requirements-dev.txt build/.system-packages
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q -r tools/requirements-dev.txt
	@touch $@

$(VENV)/.installed: $(VENV)/.deps $(SOURCES)
	$(PIP) install -q --no-build-isolation --no-deps .
	@touch $@

report: setup
	$(VENV)/bin/pgreport model

model: setup
	$(VENV)/bin/pgreport model

test: test-cpp test-asan test-py

test-cpp: setup
	$(VENV)/bin/ctest --test-dir $(BUILD) --output-on-failure

# C++ tests again under AddressSanitizer + UBSan (own build tree, no Python).
test-asan: $(VENV)/.deps
	$(VENV)/bin/cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug \
	  -DPG_BUILD_PYTHON=OFF -DPG_BUILD_TESTS=ON -DPG_SANITIZE=ON > /dev/null
	$(VENV)/bin/cmake --build build/asan
	$(VENV)/bin/ctest --test-dir build/asan --output-on-failure

test-py: setup
	$(VENV)/bin/pytest

bench: setup
	$(PY) benchmarks/bench_hbm.py

clean:
	rm -rf build $(VENV)
