# saltation front door. On a fresh Debian machine:
#   make run SCENE=scenes/bed_3d.toml   # installs what is missing, builds, runs a scene
#   make test                           # unit, stability and short reference tests (ctest)
#   make report                         # build/report/index.html: every case's results on one page
# Other targets: build, deps, deps-cluster, bench (build the benchmarks), bench-run (run them), install,
# test-sanitize, clean.
BUILD ?= build
JOBS  ?= $(shell nproc)
SCENE ?= scenes/bed_3d.toml

# The Debian packages the project needs (checked one by one; only the missing ones are installed).
# The only list: .ci/run installs make, then runs `make deps`.
PACKAGES := g++ cmake make libeigen3-dev libgsl-dev libhdf5-dev hdf5-tools libtomlplusplus-dev \
            libcli11-dev libpng-dev libgtest-dev libbenchmark-dev gnuplot-nox python3 chromium
# The single-node Slurm of the cluster test (ctest -L cluster), installed by `make deps-cluster`
# (CI does; not `make deps`: on a machine with systemd the packages start their daemons) without
# their Recommends (which would pull in some thirty plugins' libraries).
CLUSTER_PACKAGES := munge slurmctld slurmd slurm-client
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps deps-cluster configure build test test-sanitize bench bench-run run report install clean
all: build

deps:
	@missing=""; for p in $(PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi

deps-cluster:
	@missing=""; for p in $(CLUSTER_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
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

# One static page of every case's results, fresh (build/cases/) and committed (cases/*/results/),
# with its figures copied beside it: open $(BUILD)/report/index.html in a browser.
report:
	python3 tools/report.py --out $(BUILD)/report --fresh $(BUILD)/cases

# The core library, its headers and its CMake package (find_package(saltation)) into PREFIX.
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD)

# Cases: make <case> [PRESET=ci|paper|thesis] [ARGS="--set section.key=value ..."]; make <case>-check
# re-checks committed results without running; make <case>-archive copies the preset's kept runs
# into cases/<case>/results/<preset>/runs/ (commit them: `make <case>` restores them into the run
# store first, so a long preset continues from what is committed; cases/common/archive_runs.sh). A case is a directory cases/<name>/ with a main.cpp
# (cases/common/case_runner.hpp): its program draws its own figures (plots/<name>.gp) and fails when
# a run, the regression gate or the figures fail.
# RUNNER=workers (default): the case program's own workers. RUNNER=processes: one process per run,
# JOBS at a time. RUNNER=slurm: a Slurm job array and a gather job (cases/common/sweep.sh; its
# options in SWEEP, e.g. SWEEP="--partition short --time 2:00:00 --runs-per-task 4 --dry-run").
PRESET ?= ci
ARGS ?=
RUNNER ?= workers
SWEEP ?=
CASES := $(patsubst cases/%/main.cpp,%,$(wildcard cases/*/main.cpp))
TRADES := $(patsubst cases/%/trade.conf,%,$(wildcard cases/*/trade.conf))
.PHONY: $(CASES) $(addsuffix -check,$(CASES)) $(addsuffix -archive,$(CASES)) $(addsuffix -trade,$(TRADES))
$(CASES): deps configure
	cmake --build $(BUILD) -j $(JOBS) --target $@
	bash cases/common/archive_runs.sh restore $@ $(PRESET) $(BUILD)
	$(if $(filter workers,$(RUNNER)),$(BUILD)/bin/$@,bash cases/common/sweep.sh --runner $(RUNNER) --program $(BUILD)/bin/$@ \
	  $(if $(filter processes,$(RUNNER)),--jobs $(JOBS)) $(SWEEP) --) \
	  --preset $(PRESET) --out $(BUILD)/cases/$@/$(PRESET) --bed-store $(BUILD)/beds --run-store $(BUILD)/runs $(ARGS)
# A case's speed-accuracy trade (cases/<case>/trade.conf; resumable; the table goes to
# cases/<case>/results/trade/trade.tsv).
$(addsuffix -trade,$(TRADES)): deps configure
	cmake --build $(BUILD) -j $(JOBS) --target $(@:-trade=)
	bash cases/common/trade.sh $(@:-trade=) $(BUILD)
$(addsuffix -archive,$(CASES)): deps configure
	cmake --build $(BUILD) -j $(JOBS) --target $(@:-archive=)
	bash cases/common/archive_runs.sh save $(@:-archive=) $(PRESET) $(BUILD) $(if $(ARGS),-- $(ARGS))
$(addsuffix -check,$(CASES)): deps configure
	cmake --build $(BUILD) -j $(JOBS) --target $(@:-check=)
	$(BUILD)/bin/$(@:-check=) --preset $(PRESET) --out $(BUILD)/cases/$(@:-check=)/$(PRESET) --check-only \
	  --results $(or $(RESULTS),cases/$(@:-check=)/results/$(PRESET))
