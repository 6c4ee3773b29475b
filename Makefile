# Set-up and entry points. Needs only Python >= 3.11 (and make).
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: study test lint bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

# install everything and run the default study
study: $(BIN)/python
	$(BIN)/python -m pip install --quiet -e .
	$(BIN)/suspga optimize

# numpy and OpenBLAS choose their SIMD kernels by CPU, and AVX-512 ones round sums
# differently: the tests hold the AVX2 path, on which the bit-exact records
# (tests/data/passive_runs.json) were written (a feature the CPU lacks is ignored)
PINNED_FP := NPY_DISABLE_CPU_FEATURES=X86_V4,AVX512_ICL,AVX512_SPR OPENBLAS_CORETYPE=Haswell

# install what the tests need and run them (lint included)
test: $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test]'
	$(BIN)/ruff check .
	$(PINNED_FP) $(BIN)/python -m pytest -q

bench: $(BIN)/python
	$(BIN)/python -m pip install --quiet -e .
	$(BIN)/python benchmarks/bench_rollout.py

clean:
	rm -rf $(VENV) build dist *.egg-info
