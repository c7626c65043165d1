# screwkit: `make help` lists the targets. Every target sets up what it needs on a fresh machine.
SHELL := /bin/bash
.DEFAULT_GOAL := help

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
# maturin and pip look at VIRTUAL_ENV. `make build` tunes the module for this machine's CPU
# (-C target-cpu=native: FMA, AVX2 and wider where present) in target/native/cargo, which
# benches/native.py shares; `pip install .` builds a portable module (its batches still pick AVX2
# at run time).
export VIRTUAL_ENV := $(CURDIR)/$(VENV)
export PATH := $(CURDIR)/$(BIN):$(PATH)

.PHONY: help
help:  ## list the targets
	@grep -hE '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | sed -E 's/^([a-z-]+):.*## (.*)/  make \1\t\2/' | expand -t 24

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

# The build tools, and the test dependencies read from pyproject.toml's `test` extra.
$(VENV)/.deps: pyproject.toml | $(BIN)/python
	$(BIN)/python -c "import tomllib; print('\n'.join(tomllib.load(open('pyproject.toml', 'rb'))['project']['optional-dependencies']['test']))" > $(VENV)/test-requirements.txt
	$(BIN)/python -m pip install --quiet "maturin>=1.9,<2" numpy ruff mypy -r $(VENV)/test-requirements.txt
	touch $@

# The benchmark-only peers, read from pyproject.toml's `bench` extra.
$(VENV)/.bench-deps: pyproject.toml | $(VENV)/.deps
	$(BIN)/python -c "import tomllib; print('\n'.join(tomllib.load(open('pyproject.toml', 'rb'))['project']['optional-dependencies']['bench']))" > $(VENV)/bench-requirements.txt
	$(BIN)/python -m pip install --quiet -r $(VENV)/bench-requirements.txt
	touch $@

# The documentation's tools, read from pyproject.toml's `docs` extra.
$(VENV)/.docs-deps: pyproject.toml | $(BIN)/python
	$(BIN)/python -c "import tomllib; print('\n'.join(tomllib.load(open('pyproject.toml', 'rb'))['project']['optional-dependencies']['docs']))" > $(VENV)/docs-requirements.txt
	$(BIN)/python -m pip install --quiet -r $(VENV)/docs-requirements.txt
	touch $@

.PHONY: install
install: $(VENV)/.deps  ## create .venv and install the test dependencies

# The headless browser of tests/test_view.py: Debian's chromium, driven by Playwright's Python
# package (no browser download of Playwright's own). CI and the developers run as root.
$(VENV)/.browser: | $(BIN)/python
	command -v chromium >/dev/null || (apt-get update -qq && apt-get install -y -qq chromium)
	touch $@

.PHONY: browser
browser: $(VENV)/.browser  ## install the headless browser the viewer's tests look through (chromium)

.PHONY: build
build: install  ## build the native module (release, tuned for this CPU) and install it into .venv, editable
	rm -f python/screwkit/_core.*.so  # an earlier build's module for another ABI (abi3) or Python
	RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR=target/native/cargo $(BIN)/maturin develop --release --quiet

.PHONY: demo
demo: build  ## build, then run the tour (python -m screwkit demo)
	$(BIN)/python -m screwkit demo

# The tutorials' figures are drawn by running each page's code (docs/make_figures.py, in
# docs/images/tutorials); the build is strict (a broken link or API reference fails it) and offline.
.PHONY: docs
docs: build $(VENV)/.docs-deps  ## the documentation site into site/ (MkDocs Material, offline), its figures redrawn
	MPLBACKEND=Agg $(BIN)/python docs/make_figures.py
	NO_MKDOCS_2_WARNING=1 $(BIN)/python -m mkdocs build --strict --quiet
	@echo "site/: $$(find site -name index.html | wc -l) pages"

.PHONY: screenshots
screenshots: build $(VENV)/.browser  ## retake the viewer's screenshots in docs/images (tests/test_view.py)
	SCREWKIT_DOCS_IMAGES=1 $(BIN)/python -m pytest -q tests/test_view.py

.PHONY: test-rs
test-rs:  ## Rust unit, property and doc tests, then the core's unit tests on the portable path
	cargo test --workspace --quiet
	$(MAKE) --no-print-directory test-rs-portable

# The kernels' parity tests again with the SIMD paths switched off at run time, so the portable
# (non-AVX2) kernels and, on an AVX-512 machine, the batches' four-wide AVX2 lanes are tested on
# this machine too.
.PHONY: test-rs-portable
test-rs-portable:  ## the core's unit tests with SCREWKIT_PORTABLE=1 (no SIMD), then SCREWKIT_NO_AVX512=1
	SCREWKIT_PORTABLE=1 cargo test -p screwkit --lib --quiet
	SCREWKIT_NO_AVX512=1 cargo test -p screwkit --lib --quiet

.PHONY: test-py
test-py: build $(VENV)/.browser  ## Python tests (and the docstring examples)
	$(BIN)/python -m pytest -q

# A cold release build in a fresh environment (several minutes): CI runs it (.ci/run), `make test`
# does not.
.PHONY: test-install
test-install:  ## `pip install .` into a fresh virtual environment, as a user would, and use it (CI)
	rm -rf target/venv-install
	$(PYTHON) -m venv target/venv-install
	target/venv-install/bin/python -m pip install --quiet .
	cd /tmp && $(CURDIR)/target/venv-install/bin/python -c \
	  "import screwkit, numpy; from screwkit import mr; assert screwkit.__file__.startswith('$(CURDIR)/target/venv-install'); \
	   assert numpy.allclose(mr.MatrixExp6(mr.VecTose3([0, 0, 0, 0, 0, 1]))[2, 3], 1.0); print('pip install . works:', screwkit.__version__)"

.PHONY: test
test: test-rs test-py  ## every Rust and Python test (CI also runs lint and test-install)

# Fuzzing (docs/reliability.md): the cargo-fuzz targets of fuzz/ (nightly, libFuzzer with
# AddressSanitizer), one after the other on one core, FUZZ_SECONDS each, from example-robot-data's
# URDFs and fuzz/regressions/; then the Hypothesis fuzzer of the Python API with FUZZ_EXAMPLES
# examples per callable. An input that crashes, hangs (FUZZ_TIMEOUT s) or runs out of memory is
# copied to fuzz/regressions/<target>/, which `make test` replays (crates/screwkit/tests/
# fuzz_regressions.rs); the run then fails. libFuzzer's output is kept in target/fuzz/.
FUZZ_SECONDS ?= 120
FUZZ_TIMEOUT ?= 10
FUZZ_EXAMPLES ?= 300
FUZZ_TARGETS := urdf_bytes urdf_mutate constructors rigid_log ik

.PHONY: fuzz
fuzz: build fuzz-rs fuzz-py  ## run every fuzz target FUZZ_SECONDS (default 120) and the Python API fuzzer; keeps crashes as regressions

.PHONY: fuzz-rs
fuzz-rs: $(VENV)/.deps  ## the cargo-fuzz targets only (no native module needed)
	rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
	command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
	$(BIN)/python fuzz/seed_corpus.py
	cd fuzz && CARGO_BUILD_JOBS=1 cargo +nightly fuzz build
	mkdir -p target/fuzz
	failed=""; for t in $(FUZZ_TARGETS); do \
	  (cd fuzz && cargo +nightly fuzz run $$t corpus/$$t -- -max_total_time=$(FUZZ_SECONDS) \
	     -timeout=$(FUZZ_TIMEOUT) -rss_limit_mb=4096 -max_len=262144 -print_final_stats=1) \
	     > target/fuzz/$$t.log 2>&1 || failed="$$failed $$t"; \
	  grep -E '^#[0-9]+ +DONE|stat::number_of_executed_units|Done [0-9]+ runs' target/fuzz/$$t.log | sed "s/^/$$t: /"; \
	  for a in fuzz/artifacts/$$t/crash-* fuzz/artifacts/$$t/timeout-* fuzz/artifacts/$$t/oom-*; do \
	    [ -f "$$a" ] && cp "$$a" fuzz/regressions/$$t/ && echo "$$t: kept $$a in fuzz/regressions/$$t"; \
	  done; \
	done; \
	if [ -n "$$failed" ]; then echo "fuzzing found inputs that break:$$failed (see target/fuzz/*.log)"; exit 1; fi

.PHONY: fuzz-py
fuzz-py:  ## the Hypothesis fuzzer of the Python API, FUZZ_EXAMPLES examples per callable
	SCREWKIT_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(BIN)/python -m pytest -q -p no:randomly tests/test_fuzz_api.py

.PHONY: lint
lint: build lint-portable  ## rustfmt, clippy (pedantic), rustdoc's links, ruff, mypy, stubtest of the stubs, a non-x86 build
	cargo fmt --all --check
	cargo clippy --workspace --all-targets --quiet -- -D warnings
	RUSTDOCFLAGS="-D warnings" cargo doc -p screwkit --no-deps --quiet
	$(BIN)/ruff check python tests benches
	$(BIN)/python -m mypy python/screwkit
	$(BIN)/python -m mypy.stubtest screwkit._core

# The core compiled for a CPU without x86's vector forms (64-bit ARM), warnings as errors: keeps
# the portable fallbacks of the kernels building. Only checked, never linked or run.
.PHONY: lint-portable
lint-portable:
	rustup target add aarch64-unknown-linux-gnu
	RUSTFLAGS="-D warnings" CARGO_TARGET_DIR=target/aarch64-check cargo check -p screwkit --target aarch64-unknown-linux-gnu --quiet

# The benches' native builds share make build's tuned target directory, so nothing compiles twice.
# Absolute: criterion resolves a relative CARGO_TARGET_DIR against the bench's own crate folder.
TUNED := RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR=$(CURDIR)/target/native/cargo

# Each bench script prints its tables and writes its sections to target/bench/<script>.json;
# benches/report.py then assembles docs/benchmarks.md from them, so the page is never edited by hand.
.PHONY: bench
bench: build $(VENV)/.bench-deps  ## side-by-side timings against the peers (and criterion); writes docs/benchmarks.md
	test -d /usr/include/eigen3/Eigen || (apt-get update -qq && apt-get install -y -qq libeigen3-dev)
	$(MAKE) -j2 bench-harness bench-criterion-build
	rm -rf target/bench
	$(BIN)/python benches/compare.py --fragment target/bench/compare.json
	$(BIN)/python benches/methods.py --fragment target/bench/methods.json
	$(BIN)/python benches/ik.py --fragment target/bench/ik.json
	$(BIN)/python benches/native.py --fragment target/bench/native.json
	$(BIN)/python benches/derivatives.py --fragment target/bench/derivatives.json --figures docs/images
	$(BIN)/python benches/studies.py --fragment target/bench/studies.json --figures docs/images
	$(TUNED) cargo bench -p screwkit -- --quiet --warm-up-time 0.2 --measurement-time 0.6
	$(BIN)/python benches/report.py target/bench --out docs/benchmarks.md

# One script again after a change to what it times: its sections and goals put in place on the
# existing page, each marked with its commit (benches/report.py --update); the rest stays as the
# last full `make bench` wrote it.
.PHONY: bench-derivatives
bench-derivatives: build $(VENV)/.bench-deps  ## re-time the derivatives only and update their sections of docs/benchmarks.md
	test -d /usr/include/eigen3/Eigen || (apt-get update -qq && apt-get install -y -qq libeigen3-dev)
	rm -rf target/bench-derivatives
	$(BIN)/python benches/derivatives.py --fragment target/bench-derivatives/derivatives.json --figures docs/images
	$(BIN)/python benches/report.py target/bench-derivatives --update --out docs/benchmarks.md

# Compiled side by side before anything is timed: the C++ harnesses (two long g++ runs one after
# the other on one core; the code-generation one takes some 8 GB and a quarter of an hour on the
# 2-core machine) and the criterion benches (cargo on the other).
.PHONY: bench-harness bench-criterion-build
bench-harness:
	$(BIN)/python benches/native.py --build-only
bench-criterion-build:
	$(TUNED) cargo bench -p screwkit --no-run --quiet

.PHONY: clean
clean:  ## remove build products and the virtual environment
	cargo clean
	rm -rf $(VENV) python/screwkit/_core*.so site
