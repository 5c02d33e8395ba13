# The two set-up commands (README): `make demo` and `make test`. Both install
# what is missing (scripts/setup-deps: the demo only a compiler, CMake, zlib
# and libpng; the tests and benches everything), configure with CMake and build.
MAKEFLAGS += --no-print-directory
BUILD ?= build
SANITIZE_BUILD ?= build-sanitize
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: all deps deps-demo configure build install sanitize-build demo test oracle bench bench-mpi \
        bench-peers bench-scaling fuzz fuzz-build clean

all: build

deps:
	@scripts/setup-deps

deps-demo:
	@scripts/setup-deps demo

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The header, libisosurf.a and .so, the CLI, the DICOM module, isosurf.pc and
# the CMake package, the man page and the bash completion into PREFIX
# (cmake/install.cmake); DESTDIR for staging.
PREFIX ?= /usr/local
install: build
	@DESTDIR=$(DESTDIR) cmake --install $(BUILD) --prefix $(PREFIX)

# The library and the CLI only (no tests, no Python module), their CMake and
# compiler output in $(BUILD)/demo-*.log; a few lines on the terminal.
demo: deps-demo
	@mkdir -p $(BUILD) out
	@echo "demo: cmake -S . -B $(BUILD)   (log: $(BUILD)/demo-configure.log)"
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo >$(BUILD)/demo-configure.log 2>&1 || \
	  { cat $(BUILD)/demo-configure.log; exit 1; }
	@echo "demo: cmake --build $(BUILD) --target isosurf_cli   (log: $(BUILD)/demo-build.log)"
	@cmake --build $(BUILD) -j $(JOBS) --target isosurf_cli >$(BUILD)/demo-build.log 2>&1 || \
	  { tail -n 40 $(BUILD)/demo-build.log; exit 1; }
	@echo "demo: $(BUILD)/isosurf extract gen:torus:96 -o out/demo.ply --check --preview out/demo.png"
	@$(BUILD)/isosurf extract gen:torus:96 -o out/demo.ply --check --preview out/demo.png

# The suite runs twice: in the normal build, then built with AddressSanitizer
# and UBSan (leaks reported) in a second build directory, where the slow
# topology oracle runs a smaller sample.
test: build sanitize-build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@echo "== the same tests under AddressSanitizer + UBSan =="
	@cd $(SANITIZE_BUILD) && ISOSURF_ORACLE_GRIDS=200 ctest --output-on-failure -j $(JOBS)

sanitize-build: deps
	@cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=Debug -DISOSURF_SANITIZE=ON >/dev/null
	@cmake --build $(SANITIZE_BUILD) -j $(JOBS)

# The full mc33 topology oracle (issue 3): 100000 random grids plus every sign
# pattern and the near-degenerate sets; the regular tests run 2000.
ORACLE_GRIDS ?= 100000
oracle: build
	ISOSURF_ORACLE_GRIDS=$(ORACLE_GRIDS) $(BUILD)/tests/test_mc33_oracle

# isosurf mc/mc33 against VTK's Flying Edges (issue 4); not part of `make test`.
# bench/setup.sh installs VTK, g++ and the ch2 MRI; writes /tmp/isosurf-bench/results.md
# (UPDATE=1: the tracked bench/results.md; the same for every bench target).
# BENCH_RUNS, BENCH_REPEAT, BENCH_THREADS, BENCH_VOLUMES: see bench/run.sh.
bench: deps
	BENCH_BUILD=$(abspath $(BUILD))/bench bench/run.sh

# isosurf against VTK (Flying Edges, vtkMarchingCubes) and scikit-image from
# Debian's python3-vtk9 / python3-skimage, on the same volumes; writes
# /tmp/isosurf-bench/peers.md (UPDATE=1: bench/peers.md). PEERS_ARGS: see bench/peers.py (e.g. --volumes gyroid256).
# isosurf-mpi against isosurf extract on the gyroid 512^3 (bench/mpi.sh):
# 1 and 2 ranks, time and per-rank peak memory. Not a test.
bench-mpi: build
	BUILD=$(abspath $(BUILD)) bench/mpi.sh $(BENCH_MPI_SIZES)

bench-peers: deps
	bench/setup.sh
	cmake -S bench -B $(BUILD)/bench -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
	cmake --build $(BUILD)/bench -j $(JOBS) >/dev/null
	GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=68719476736 \
	    /usr/bin/python3 bench/peers.py --build $(abspath $(BUILD))/bench $(PEERS_ARGS)

# Time against grid size (fitted exponent) and scratch memory; writes
# /tmp/isosurf-bench/scaling.md (UPDATE=1: bench/scaling.md). SCALING_ARGS: see bench/scaling.py.
bench-scaling: deps
	bench/setup.sh
	cmake -S bench -B $(BUILD)/bench -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
	cmake --build $(BUILD)/bench -j $(JOBS) >/dev/null
	GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=68719476736 \
	    python3 bench/scaling.py --build $(abspath $(BUILD))/bench $(SCALING_ARGS)
# libFuzzer targets (fuzz/, issue 7), built with clang + ASan + UBSan in
# $(FUZZ_BUILD); each runs FUZZ_SECONDS from its seeds in fuzz/corpus/<name>
# (new inputs go to $(FUZZ_BUILD)/corpus/<name>, crashes to
# $(FUZZ_BUILD)/crashes/). A crash stops the run with the input's path.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= raw nrrd nifti npy metaimage vtk vti tiff dicom dicom_series ply obj stl extract
fuzz-build: deps
	@cmake -S fuzz -B $(FUZZ_BUILD) -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE= >/dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS)

fuzz: fuzz-build
	@mkdir -p $(FUZZ_BUILD)/crashes
	@for t in $(FUZZ_TARGETS); do \
	  echo "== fuzz_$$t: $(FUZZ_SECONDS) s"; \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$t; \
	  $(FUZZ_BUILD)/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -max_len=65536 -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/crashes/$$t- \
	    $(FUZZ_BUILD)/corpus/$$t fuzz/corpus/$$t 2>$(FUZZ_BUILD)/fuzz_$$t.log \
	    || { tail -n 60 $(FUZZ_BUILD)/fuzz_$$t.log; exit 1; }; \
	  grep -E '^stat::(number_of_executed_units|new_units_added)' $(FUZZ_BUILD)/fuzz_$$t.log \
	    | tr '\n' ' '; echo; \
	done

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD) out
