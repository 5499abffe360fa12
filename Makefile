# The two commands of the README, and a few helpers. Each target first makes
# sure the build tools rug's GMP build needs are present (see
# scripts/ensure-build-deps), so `make report` and `make test` work on a
# fresh machine with nothing else typed.

CARGO ?= cargo
PYTHON ?= python3
# One target directory for cargo and maturin, so GMP/MPFR are built once.
export CARGO_TARGET_DIR ?= $(CURDIR)/target

.PHONY: report verify test lint bench deps python python-test capi-test library header header-check

deps:
	@scripts/ensure-build-deps

## The main job: certify the note and write the HTML report to reports/out/.
report: deps
	$(CARGO) run --release -- report

## Certify the note and print the result.
verify: deps
	$(CARGO) run --release -- verify

## The whole test suite: the crate, the evaluator alone as a dependency
## would build it, the C header from C, and the Python package from a wheel.
test: deps
	$(CARGO) test
	$(MAKE) library capi-test python-test

## The library as a solver depends on it: the evaluator only, no clap,
## tera or plotters (and its doc tests).
library:
	$(CARGO) build --lib --no-default-features --features criterion
	$(CARGO) test --doc --no-default-features --features criterion timestep

## The C interface: compiles capi/tests/c/*.c against capi/include/dtcheck.h.
capi-test:
	$(CARGO) build -p dtcheck-capi
	$(CARGO) test -p dtcheck-capi

## Build the Python wheel and install it (into the current Python).
python:
	rm -f $(CARGO_TARGET_DIR)/wheels/dtcheck-*.whl
	$(PYTHON) -m maturin build --release --manifest-path python/Cargo.toml \
		--out $(CARGO_TARGET_DIR)/wheels --quiet
	$(PYTHON) -m pip install --quiet --force-reinstall --no-deps \
		$(CARGO_TARGET_DIR)/wheels/dtcheck-*.whl

## The Python package's tests (pytest; includes the Dask sweep).
python-test:
	rm -f $(CARGO_TARGET_DIR)/wheels-test/dtcheck-*.whl
	$(PYTHON) -m maturin build --profile dev --manifest-path python/Cargo.toml \
		--out $(CARGO_TARGET_DIR)/wheels-test --quiet
	$(PYTHON) -m pip install --quiet --force-reinstall --no-deps \
		$(CARGO_TARGET_DIR)/wheels-test/dtcheck-*.whl
	$(PYTHON) -m pytest -q -p no:cacheprovider python/tests

## Regenerate the C header, or check that it is up to date (needs
## cbindgen 0.29: cargo install cbindgen).
header:
	cbindgen --config capi/cbindgen.toml --crate dtcheck-capi --output capi/include/dtcheck.h
header-check:
	cbindgen --config capi/cbindgen.toml --crate dtcheck-capi --output capi/include/dtcheck.h --verify

## Formatting and lints, as CI checks them.
lint: deps
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets -- -D warnings
	$(CARGO) clippy -p dtcheck-capi -p dtcheck-python --all-targets -- -D warnings
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --no-deps

## Benchmarks (criterion) and the measured speed/accuracy table.
bench: deps
	$(CARGO) bench
	$(CARGO) run --release -- bench
