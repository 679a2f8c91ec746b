# Two commands do all the set-up: `make audit` and `make test`.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: audit test check lint types mutation bench generate clean

$(STAMP): pyproject.toml requirements-test.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements-test.txt
	$(BIN)/python -m pip install --quiet -e '.[test]'
	# the bytecode a non-editable install would write (pip compiles what it installs, not an editable source
	# tree): otherwise both test workers compile every module on the first run of a clone (about 3 CPU-s)
	$(BIN)/python -m compileall -q certify derivations paper_checks audits
	touch $(STAMP)

audit: $(STAMP)
	$(BIN)/certify audit --out build/audit

# Bytecode caches on: a PYTHONDONTWRITEBYTECODE in the environment would make every pytest worker re-compile
# the package and re-rewrite every test module's asserts on each run (about 6 s per worker).
unexport PYTHONDONTWRITEBYTECODE

# One thread per pytest worker: -n 2 on 2 cores, so BLAS, OpenMP (torch), numba and Clarabel threads would only
# contend for the same cores (measured: the fast tier 176 s -> 161 s).
TEST_THREADS := OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 NUMBA_NUM_THREADS=1 RAYON_NUM_THREADS=1

# The fast tier: every module, the trust-critical tests included; not the tests marked slow (each says why).
# --dist loadscope: a module's tests run on one worker, so a module-scoped fixture that solves runs once; the modules
# of one tests/conftest.py SHARED_STATE_GROUPS entry (the paper's audit and derivations; the simulator) share one
# worker, and the longest units go first (LONGEST_FIRST).
PYTEST := $(TEST_THREADS) $(BIN)/python -m pytest -q -n 2 --dist loadscope
test: $(STAMP)
	$(PYTEST) -m "not slow"

# Everything: lint, types, then both tiers in one run.  CI runs this (.ci/run).
check: lint types
	$(PYTEST)

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

types: $(STAMP)
	$(BIN)/mypy

# Mutation testing of the trust-critical list (tests/trust_critical.py, docs/testing.md): runs mutmut on
# exactly those functions, prints the score and every surviving mutant, and fails on a survivor that
# docs/testing.md does not judge equivalent.  nice: it shares the cores with other work.
MUTATION_CHILDREN ?= 2
mutation: $(STAMP)
	nice -n 10 $(BIN)/python tests/mutation_run.py --max-children $(MUTATION_CHILDREN)

# Rewrite certify/derived.py from the derivations (tests/test_derived.py fails when it is stale).
generate: $(STAMP)
	$(BIN)/python -m certify.derived_specs

bench: $(STAMP)
	for f in benchmarks/bench_*.py; do $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) build
