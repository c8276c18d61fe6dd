# The two set-up commands of the README: `make demo` and `make test`. Both install what is
# missing (Debian packages with apt-get), configure, build and run; both are idempotent.
# `make check` is the quick loop of a developer, `make format` formats every source file.
SHELL    := /bin/bash
BUILD    ?= build
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
SUDO     := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
APT_PKGS := cmake g++ make ninja-build pkg-config libeigen3-dev libgtest-dev libgmock-dev libopenblas0-serial \
            libboost-dev libceres-dev libbenchmark-dev libcli11-dev libspectra-dev \
            clang-14 libclang-rt-14-dev libomp-14-dev clang-format-14
# Compiler warnings fail the builds of `make` (the Debian compilers it installs build the tree
# without one); `make WERROR=OFF` for another compiler.
WERROR   ?= ON
# `make test` runs its phases (below) at the same time, each with JOBS processes of its own.
PHASES   ?= 8

# Prints the wall and CPU time of the command that follows it in a recipe line.
timed = TIMEFORMAT='[$@] %R s wall, %U s user + %S s sys'; time
# A test phase that passed is not run again while nothing it depends on has changed: its sources,
# its build tree or installed package, the shared data and the environment variables below
# (tools/run-if-changed keeps the fingerprint of a pass in the phase's stamp file). RETEST=1 runs
# every phase again.
RUN_IF_CHANGED = tools/run-if-changed
SHARED_DATA   ?= $(if $(KINEMA_SHARED_DATA_DIR),$(KINEMA_SHARED_DATA_DIR),../shared/data)
TEST_ENV      := KINEMA_REQUIRE_SHARED_DATA KINEMA_SHARED_DATA_DIR KINEMA_TEST_SAMPLE_SCALE KINEMA_VECTOR_MATH \
                 KINEMA_PYTHON KINEMA_FUZZ_EXAMPLES
# $(call cached,STAMP,ARTEFACTS): the prefix of a test command that runs it only when needed.
cached = $(RUN_IF_CHANGED) $(1) --artefacts $(2) --data $(SHARED_DATA) --env $(TEST_ENV) --

# The builds off the critical path of `make test` run at a lower priority, so that the chain
# kinema program -> Python package -> pytest (its longest) keeps a core while they share the rest.
# (Not the tests: a starved test would run into its time limit.)
BULK := nice -n 10

.PHONY: all deps configure build demo test check format lint clean FORCE

all: build

# Installs the Debian packages that are not installed yet (nothing to do on a second run).
deps:
	@missing=""; for p in $(APT_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	fi

# A build tree is configured again, from a new cache, when the arguments this Makefile gives it
# change (the compiler among them, which CMake keeps from an existing cache): TREE/.make-cmake-args
# holds them, rewritten only when they differ. $(call tree_args_file,TREE,NAME OF THE ARGUMENTS).
define tree_args_file
$(1)/.make-cmake-args: FORCE
	@mkdir -p $(1); printf '%s\n' '$$($(2))' | cmp -s - $$@ || printf '%s\n' '$$($(2))' > $$@
endef

# ---- The GCC build (build/): the library's tests, the examples and the `kinema` program ---------
# -O2 rather than CMake's -O3 for the program and the examples; the test programs at -O1, which
# compiles them about 20% faster and runs them as fast (their time goes to the 50-digit oracle).
GCC_ARGS := -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
            -DKINEMA_TEST_COMPILE_OPTIONS=-O1 -DKINEMA_WARNINGS_AS_ERRORS=$(WERROR)
PROGRAM  := $(BUILD)/apps/kinema/kinema
$(eval $(call tree_args_file,$(BUILD),GCC_ARGS))

$(BUILD)/build.ninja: $(BUILD)/.make-cmake-args | deps
	rm -rf $(BUILD)/CMakeCache.txt $(BUILD)/CMakeFiles
	cmake -S . -B $(BUILD) $(GCC_ARGS)
	touch $@

configure: deps $(BUILD)/build.ninja

# The program first, alone: the Python package installs it (KINEMA_PREBUILT_PROGRAM) while the
# rest builds. Its rule always asks ninja; make compares the file's time afterwards.
$(PROGRAM): $(BUILD)/build.ninja FORCE
	@$(timed) cmake --build $(BUILD) -j $(JOBS) --target kinema_cli

build: $(PROGRAM)
	@$(timed) $(BULK) cmake --build $(BUILD) -j $(JOBS)

test-cpp: build
	@$(timed) $(call cached,$(BUILD)/.tests-passed,$(BUILD)) ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# ---- Python package (pyproject.toml, python/, tests/python/) ------------------------------------
# .venv holds the build requirements, the test and dev extras (pytest, ruff, ...) and the package,
# installed without build isolation into build-py/venv: an incremental build, skipped when no
# source changed. It is the check that `pip install .` works without a system Eigen:
# KINEMA_IGNORE_SYSTEM_EIGEN=ON takes Eigen from the cmeel-eigen wheel, which the rule asserts.
# The `kinema` program is the GCC build's (KINEMA_PREBUILT_PROGRAM); a `pip install .` of its own
# builds it. What a package built without the program says is a test of tests/python/test_cli.py.
PYTHON      ?= python3
VENV        ?= .venv
VPY         := $(VENV)/bin/python
PY_BUILD    := build-py/venv
PY_SOURCES  := pyproject.toml VERSION CMakeLists.txt $(shell find python include apps cmake -type f -not -name '*.pyc' 2>/dev/null)
# Every requirement of pyproject.toml: the build system's, the package's and these extras'.
PY_EXTRAS   := test dev
PY_REQUIREMENTS = $(VPY) -c "import tomllib; p = tomllib.load(open('pyproject.toml', 'rb')); \
  print(' '.join(p['build-system']['requires'] + p['project']['dependencies'] + \
  [r for e in '$(PY_EXTRAS)'.split() for r in p['project']['optional-dependencies'][e]]))"

.PHONY: test-python python-install python-deps

$(VPY):
	$(PYTHON) -m venv $(VENV)

$(VENV)/.deps: pyproject.toml | $(VPY)
	@$(timed) $(VPY) -m pip install -q $$($(PY_REQUIREMENTS))
	touch $@

python-deps: $(VENV)/.deps

$(VENV)/.kinema-installed: $(VENV)/.deps $(PY_SOURCES) $(PROGRAM)
	@$(timed) KINEMA_IGNORE_SYSTEM_EIGEN=ON KINEMA_PREBUILT_PROGRAM=$(abspath $(PROGRAM)) \
	  KINEMA_WARNINGS_AS_ERRORS=$(WERROR) CMAKE_BUILD_PARALLEL_LEVEL=$(JOBS) \
	  $(VPY) -m pip install -q --no-build-isolation --no-deps -Cbuild-dir=$(PY_BUILD) .
	@grep -q '^Eigen3_DIR.*cmeel.prefix' $(PY_BUILD)/CMakeCache.txt || \
	  { echo "the package did not take Eigen from cmeel-eigen: $$(grep '^Eigen3_DIR' $(PY_BUILD)/CMakeCache.txt)"; exit 1; }
	@echo "pip install without a system Eigen (cmeel-eigen): ok"
	touch $@

python-install: $(VENV)/.kinema-installed

# pytest on JOBS processes (pytest-xdist), SciPy's own suites among them (tests/python/scipy_suites),
# then mypy.
test-python: python-install
	@$(VENV)/bin/kinema pgo --help > /dev/null || \
	  { echo "the kinema console script cannot run kinema pgo (was the package built without Ceres?)"; exit 1; }
	@$(timed) $(call cached,$(VENV)/.tests-passed,$(VENV)/.deps $(VENV)/.kinema-installed) \
	  $(VPY) -m pytest -q -n $(JOBS) tests/python
	@$(MAKE) --no-print-directory mypy

# mypy --strict over python/kinema and tests/python/typed_usage.py ([tool.mypy] in pyproject.toml),
# with the installed package's stub of the compiled module (hence here, after the install, and
# not in `make lint`).
.PHONY: mypy
mypy: python-install
	@$(timed) $(VPY) -m mypy

# ---- Formatting and lint ------------------------------------------------------------------------
# clang-format-14 (.clang-format) for the C++, ruff (pyproject.toml) for the Python. `make lint`
# (part of `make test`) fails on any file that is not formatted and on any finding; `make format`
# fixes what it can.
CXX_SOURCES = $(shell find include tests apps examples bench fuzz python/src \
                \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -type f 2>/dev/null | sort)
RUFF := $(VENV)/bin/ruff

lint: $(VENV)/.deps | deps
	@clang-format-14 --dry-run --Werror $(CXX_SOURCES)
	@$(RUFF) format --check --quiet .
	@$(RUFF) check --quiet .
	@echo "lint: ok"

# (What ruff cannot fix it prints, and `make lint` keeps failing on.)
format: $(VENV)/.deps | deps
	clang-format-14 -i $(CXX_SOURCES)
	-$(RUFF) check --fix --quiet .
	$(RUFF) format --quiet .

# ---- `make test` and `make check` -------------------------------------------------------------
# `make test`: every phase, PHASES at a time (they share the cores), each timed: lint, the GCC
# build and its ctest, the Python package and pytest, the sanitizer build and its ctest, the fuzz
# smoke runs. `make check`: the GCC build, its ctest (without the install test) and pytest.
test: deps
	@$(timed) $(MAKE) --no-print-directory -j $(PHASES) --output-sync=target lint test-cpp test-python test-asan test-fuzz-smoke

check: deps
	@$(timed) $(MAKE) --no-print-directory -j 2 --output-sync=target check-cpp test-python

.PHONY: check-cpp
check-cpp: build
	@$(timed) ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) -LE '^install$$'

# ---- `make demo`: the pose-graph optimiser on its embedded synthetic sphere --------------------
# Builds the `kinema` program, creates or reuses .venv with matplotlib for the plot, and runs
# `kinema pgo` (no file: the synthetic sphere, fixed seed), writing the before/after plot.
DEMO_PLOT ?= $(BUILD)/pgo_demo.png

demo: $(PROGRAM)
	@[ -x $(VPY) ] || $(PYTHON) -m venv $(VENV)
	@$(VPY) -c "import matplotlib" 2>/dev/null || $(VPY) -m pip install -q matplotlib
	KINEMA_PYTHON=$(VPY) ./$(PROGRAM) pgo --plot $(DEMO_PLOT)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD) build-py

# ---- Reliability: sanitizers and fuzzing (fuzz/, tests/cpp/test_bad_input.cpp) -----------------
# `make test-asan`: the whole C++ test suite (every test program and the `kinema` program that
# the kinema_pgo_cli test runs) built with AddressSanitizer + UndefinedBehaviorSanitizer (any
# report fails) in build-asan/, by Clang at -O0. Clang compiles these template-heavy tests about
# 3 times as fast as GCC does, and the suite meets a second compiler; the main build stays GCC's.
# `make fuzz` builds the libFuzzer targets (clang) in build-fuzz/; `make fuzz-smoke` runs each for
# FUZZ_SMOKE_S seconds (both run by `make test`); `make fuzz-long` runs each for FUZZ_LONG_RUNS
# executions at low priority (fuzz/README.md).
ASAN_BUILD     ?= build-asan
FUZZ_BUILD     ?= build-fuzz
FUZZ_TARGETS   := g2o tum kitti euroc
FUZZ_SMOKE_S   ?= 30
FUZZ_LONG_RUNS ?= 10000000
FUZZ_PARALLEL  ?= 2
# The smoke runs are timed (FUZZ_SMOKE_S each), so all four run at once and share the cores.
FUZZ_SMOKE_PARALLEL ?= 4
SAN_FLAGS      := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
# Built and run under the sanitizers: every test program (ASAN_TARGETS names a subset to build).
# The long random loops of the tests run at KINEMA_TEST_SAMPLE_SCALE of their length
# (tests/cpp/test_support.hpp): at -O0 under the sanitizers a sample costs 10-50 times what it
# costs in the GCC build, which runs them in full (test_accuracy's 10⁶ rotations against the
# 50-digit oracle alone would take 200 s); what this build looks for, memory errors and undefined
# behaviour, the special points (never scaled) and the thousands of samples left reach as well.
ASAN_TARGETS ?= all
ASAN_SAMPLE_SCALE ?= 0.05
# Not run under the sanitizers: programs not built there (CTest's *_NOT_BUILT placeholders), the
# install test (a CMake install and a consumer build) and the compile-fail tests (they run the
# compiler, not kinema code).
ASAN_CTEST_EXCLUDE ?= _NOT_BUILT$$
ASAN_CTEST_EXCLUDE_LABELS ?= ^(install|compile_fail)$$
ASAN_ARGS := -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Asan \
             -DCMAKE_CXX_FLAGS_ASAN="-O0 -g0 $(SAN_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS_ASAN="$(SAN_FLAGS)" \
             -DKINEMA_BUILD_EXAMPLES=OFF -DKINEMA_BUILD_APPS=ON -DKINEMA_BUILD_BENCHMARKS=OFF \
             -DKINEMA_WARNINGS_AS_ERRORS=$(WERROR) -DKINEMA_TEST_LABELS=sanitizer -DKINEMA_TEST_TIMEOUT=900
FUZZ_ARGS := -G Ninja -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DKINEMA_WARNINGS_AS_ERRORS=$(WERROR)
$(eval $(call tree_args_file,$(ASAN_BUILD),ASAN_ARGS))
$(eval $(call tree_args_file,$(FUZZ_BUILD),FUZZ_ARGS))

.PHONY: test-asan asan-build fuzz fuzz-smoke fuzz-long

$(ASAN_BUILD)/build.ninja: $(ASAN_BUILD)/.make-cmake-args | deps
	rm -rf $(ASAN_BUILD)/CMakeCache.txt $(ASAN_BUILD)/CMakeFiles
	cmake -S . -B $(ASAN_BUILD) $(ASAN_ARGS)
	touch $@

asan-build: $(ASAN_BUILD)/build.ninja
	@$(timed) $(BULK) cmake --build $(ASAN_BUILD) -j $(JOBS) --target $(ASAN_TARGETS)

test-asan: asan-build
	@$(timed) $(call cached,$(ASAN_BUILD)/.tests-passed,$(ASAN_BUILD)) \
	  env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  KINEMA_TEST_SAMPLE_SCALE=$(ASAN_SAMPLE_SCALE) ctest --test-dir $(ASAN_BUILD) --output-on-failure \
	  -j $(JOBS) -E '$(ASAN_CTEST_EXCLUDE)' -LE '$(ASAN_CTEST_EXCLUDE_LABELS)'

$(FUZZ_BUILD)/build.ninja: $(FUZZ_BUILD)/.make-cmake-args | deps
	rm -rf $(FUZZ_BUILD)/CMakeCache.txt $(FUZZ_BUILD)/CMakeFiles
	cmake -S fuzz -B $(FUZZ_BUILD) $(FUZZ_ARGS)
	touch $@

fuzz: $(FUZZ_BUILD)/build.ninja
	@$(timed) $(BULK) cmake --build $(FUZZ_BUILD) -j $(JOBS)

FUZZ_SMOKE = bash -c "printf '%s\n' $(FUZZ_TARGETS) | xargs -P $(FUZZ_SMOKE_PARALLEL) -I{} fuzz/run.sh $(FUZZ_BUILD) {} -max_total_time=$(FUZZ_SMOKE_S)"

fuzz-smoke: fuzz
	@$(timed) $(FUZZ_SMOKE)

# In `make test` the smoke runs (a fixed time each, at the normal priority) wait for pytest, so
# that they take their cores from the phases off the critical path, not from the Python package.
.PHONY: test-fuzz-smoke
test-fuzz-smoke: fuzz test-python
	@$(timed) $(call cached,$(FUZZ_BUILD)/.smoke-passed,$(FUZZ_BUILD)) $(FUZZ_SMOKE)

fuzz-long: fuzz
	@printf '%s\n' $(FUZZ_TARGETS) | xargs -P $(FUZZ_PARALLEL) -I{} nice -n 19 fuzz/run.sh $(FUZZ_BUILD) {} -runs=$(FUZZ_LONG_RUNS)
