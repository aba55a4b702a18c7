# Tractor4WS: `make` builds the FMUs into build/, `make run` runs the main job,
# `make test` runs the tests. The venv (.venv, from requirements.txt) is made once.
VENV    := .venv
PY      := $(VENV)/bin/python
CMAKE   := $(VENV)/bin/cmake
STAMP   := $(VENV)/.stamp-requirements
BUILD   := build
JOBS    ?= 2
MAKEFLAGS += --no-print-directory

.PHONY: all fmus run test sanitize clean distclean

all: $(STAMP)
	@test -f $(BUILD)/CMakeCache.txt || \
	  $(CMAKE) -S . -B $(BUILD) -DPython3_EXECUTABLE=$(abspath $(PY))
	$(CMAKE) --build $(BUILD) -j $(JOBS)

fmus: all

$(STAMP): requirements.txt
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --disable-pip-version-check -q -r requirements.txt
	touch $@

# The main job. Hook: the tractor turn (scripts/tractor_turn.py) runs here once it exists.
run: all
	$(PY) scripts/wheel_demo.py --out out
	@if [ -f scripts/tractor_turn.py ]; then $(PY) scripts/tractor_turn.py --out out; fi

test: all
	$(PY) -m pytest fmu_test

# ASan + UBSan variants of the FMUs and C tests in build/sanitize/.
sanitize: $(STAMP)
	@test -f $(BUILD)/sanitize/CMakeCache.txt || \
	  $(CMAKE) -S . -B $(BUILD)/sanitize -DFMU_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug \
	    -DPython3_EXECUTABLE=$(abspath $(PY))
	$(CMAKE) --build $(BUILD)/sanitize -j $(JOBS)

clean:
	rm -rf $(BUILD) out

# also the venv
distclean: clean
	rm -rf $(VENV)
