# The two set-up commands (README): `make demo` and `make test`. Both install
# what is missing (scripts/setup-deps), configure with CMake and build.
BUILD ?= build
SANITIZE_BUILD ?= build-sanitize
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: all deps configure build sanitize-build demo test oracle bench bench-peers bench-scaling clean

all: build

deps:
	@scripts/setup-deps

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	@mkdir -p out
	$(BUILD)/isosurf extract gen:torus:96 -o out/demo.ply --check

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
# bench/setup.sh installs VTK, g++ and the ch2 MRI; writes bench/results.md.
# BENCH_RUNS, BENCH_REPEAT, BENCH_THREADS, BENCH_VOLUMES: see bench/run.sh.
bench: deps
	BENCH_BUILD=$(abspath $(BUILD))/bench bench/run.sh

# isosurf against VTK (Flying Edges, vtkMarchingCubes) and scikit-image from
# Debian's python3-vtk9 / python3-skimage, on the same volumes; writes
# bench/peers.md. PEERS_ARGS: see bench/peers.py (e.g. --volumes gyroid256).
bench-peers: deps
	bench/setup.sh
	cmake -S bench -B $(BUILD)/bench -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
	cmake --build $(BUILD)/bench -j $(JOBS) >/dev/null
	GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=68719476736 \
	    /usr/bin/python3 bench/peers.py --build $(abspath $(BUILD))/bench $(PEERS_ARGS)

# Time against grid size (fitted exponent) and scratch memory; writes
# bench/scaling.md. SCALING_ARGS: see bench/scaling.py.
bench-scaling: deps
	bench/setup.sh
	cmake -S bench -B $(BUILD)/bench -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
	cmake --build $(BUILD)/bench -j $(JOBS) >/dev/null
	GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=68719476736 \
	    python3 bench/scaling.py --build $(abspath $(BUILD))/bench $(SCALING_ARGS)

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) out
