# The two commands of the README, and a few helpers. Each target first makes
# sure the build tools rug's GMP build needs are present (see
# scripts/ensure-build-deps), so `make report` and `make test` work on a
# fresh machine with nothing else typed.

CARGO ?= cargo

.PHONY: report verify test lint bench deps

deps:
	@scripts/ensure-build-deps

## The main job: certify the note and write the HTML report to reports/out/.
report: deps
	$(CARGO) run --release -- report

## Certify the note and print the result.
verify: deps
	$(CARGO) run --release -- verify

## The whole test suite.
test: deps
	$(CARGO) test

## Formatting and lints, as CI checks them.
lint: deps
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets -- -D warnings

## Benchmarks (criterion) and the measured speed/accuracy table.
bench: deps
	$(CARGO) bench
	$(CARGO) run --release -- bench
