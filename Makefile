# saltation front door. On a fresh Debian machine:
#   make run SCENE=scenes/bed_3d.toml   # installs what is missing, builds, runs a scene
#   make test                           # unit, stability and short reference tests (ctest)
# Other targets: build, deps, bench (build the benchmarks), bench-run (run them), test-sanitize,
# clean.
BUILD ?= build
JOBS  ?= $(shell nproc)
SCENE ?= scenes/bed_3d.toml

# The Debian packages the project needs (checked one by one; only the missing ones are installed).
# The only list: .ci/run installs make, then runs `make deps`.
PACKAGES := g++ cmake make libeigen3-dev libgsl-dev libhdf5-dev hdf5-tools libtomlplusplus-dev \
            libcli11-dev libgtest-dev libbenchmark-dev gnuplot-nox
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps configure build test test-sanitize bench bench-run run clean
all: build

deps:
	@missing=""; for p in $(PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The unit and stability tests built with AddressSanitizer and UndefinedBehaviorSanitizer, in a build
# directory of their own (-O2 with debug information: readable stacks, tests not much slower).
SANITIZE_BUILD ?= build-sanitize
test-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSALTATION_SANITIZE=ON -DSALTATION_BENCH=OFF
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS) -L "unit|stability"

bench: deps configure
	cmake --build $(BUILD) -j $(JOBS) --target bench_bed bench_saltation bench_saltation_bare region_cost kernel_cost

# The standard bed, the peer engines' beds (bench/beds), on one and two threads.
bench-run: bench
	bash bench/run_all.sh $(BUILD)

run: build
	$(BUILD)/saltation $(SCENE)

clean:
	rm -rf $(BUILD)

# Cases: make <case> [PRESET=ci|paper|thesis] [ARGS="--set section.key=value ..."]; make <case>-check
# re-checks committed results without running. A case is a directory cases/<name>/ with a main.cpp
# (cases/common/case_runner.hpp): its program draws its own figures (plots/<name>.gp) and fails when
# a run, the regression gate or the figures fail.
PRESET ?= ci
ARGS ?=
CASES := $(patsubst cases/%/main.cpp,%,$(wildcard cases/*/main.cpp))
.PHONY: $(CASES) $(addsuffix -check,$(CASES)) jump_metastability_2d-trade
$(CASES): deps configure
	cmake --build $(BUILD) -j $(JOBS) --target $@
	$(BUILD)/bin/$@ --preset $(PRESET) --out $(BUILD)/cases/$@/$(PRESET) --bed-store $(BUILD)/beds --run-store $(BUILD)/runs $(ARGS)
# The speed-accuracy trade of the 2D case (resumable; the table goes to cases/.../results/trade/).
jump_metastability_2d-trade: deps configure
	cmake --build $(BUILD) -j $(JOBS) --target jump_metastability_2d
	bash cases/jump_metastability_2d/trade.sh $(BUILD)
$(addsuffix -check,$(CASES)): deps configure
	cmake --build $(BUILD) -j $(JOBS) --target $(@:-check=)
	$(BUILD)/bin/$(@:-check=) --preset $(PRESET) --out $(BUILD)/cases/$(@:-check=)/$(PRESET) --check-only \
	  --results $(or $(RESULTS),cases/$(@:-check=)/results/$(PRESET))
