# pushflow: the two set-up commands. Both install missing Debian packages, configure and build first.
#   make demo   the closed-loop push in the simulated world
#   make test   the whole test suite (ctest)
BUILD_DIR ?= build/release
JOBS ?= 2
WERROR ?= $(if $(CI),ON,OFF)

# Debian 12 packages the build, the tests and the demo need (PyTorch only for the trainers and their tests, Dask
# distributed for the tools' `--executor dask`).
PACKAGES := build-essential cmake ninja-build pkg-config \
  libeigen3-dev libopencv-dev libtbb-dev libprotobuf-dev protobuf-compiler libspdlog-dev \
  libgtest-dev libgmock-dev libbenchmark-dev libmujoco-dev libosmesa6-dev libqhull-dev libcli11-dev \
  ros-core libroscpp-dev librosbag-dev libsensor-msgs-dev libgeometry-msgs-dev libnav-msgs-dev libtf2-msgs-dev libtopic-tools-dev python3-rosbag \
  python3-torch python3-onnx python3-opencv python3-numpy python3-matplotlib python3-distributed \
  clang libclang-rt-14-dev \
  libzstd-dev liblz4-dev libwebsocketpp-dev libasio-dev nlohmann-json3-dev

.PHONY: deps js-deps configure build test demo bench clean sanitize sanitize-asan sanitize-tsan sanitize-framework fuzz

deps:
	@missing=$$(for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "pushflow: installing missing Debian packages:" $$missing; \
	  SUDO=$$( [ "$$(id -u)" -eq 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "pushflow: all Debian packages present"; fi

# The reference clients the Foxglove and MCAP tests run against (tests/js/package-lock.json), with the machine's
# Node.js and npm, or Debian's where they are missing.
js-deps: deps
	@command -v node >/dev/null && command -v npm >/dev/null || { \
	  SUDO=$$( [ "$$(id -u)" -eq 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends nodejs npm; }
	@if [ ! -f tests/js/node_modules/.package-lock.json ] || [ tests/js/package-lock.json -nt tests/js/node_modules/.package-lock.json ]; then \
	  echo "pushflow: npm ci (tests/js)"; npm ci --prefix tests/js --no-audit --no-fund --loglevel=error; \
	else echo "pushflow: npm packages present"; fi

configure: deps js-deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release -DPUSHFLOW_WERROR=$(WERROR)

build: configure
	cmake --build $(BUILD_DIR) -j$(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS) --timeout 300

demo: build
	$(BUILD_DIR)/bin/pushflow run graphs/demo.pbtxt

bench: build
	$(BUILD_DIR)/bin/pushflow bench

clean:
	rm -rf $(BUILD_DIR)

# Sanitizers and fuzzing (README.md, "Sanitizers and fuzzing"). Each has its own build folder; the runtime options
# and suppression files are in tools/sanitizers/. Builds run under nice, so that they yield to other work.
#   make sanitize            sanitize-asan and sanitize-tsan
#   make sanitize-asan       ASan + UBSan build of everything, the whole test suite (build/asan)
#   make sanitize-tsan       TSan build of the framework, the executor and graph wiring (input aligner) tests
#   make sanitize-framework  ASan + UBSan build of the framework alone, the framework tests (build/asan-framework)
#   make fuzz                the libFuzzer harnesses of tests/fuzz, FUZZ_SECONDS each (build/fuzz, clang)
SAN_SUPP := $(CURDIR)/tools/sanitizers
SAN_NICE ?= nice -n 10
SAN_TIMEOUT ?= 1800
SAN_CONFIGURE := cmake -S . -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPUSHFLOW_WERROR=OFF
ASAN_ENV := ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_string_checks=1 \
  LSAN_OPTIONS=suppressions=$(SAN_SUPP)/lsan.supp \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=$(SAN_SUPP)/ubsan.supp
TSAN_ENV := TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$(SAN_SUPP)/tsan.supp
# The framework alone: the CLI and the two plugins the framework tests' graphs use (the test plugins always build).
SAN_FRAMEWORK_ONLY := -DPUSHFLOW_ONLY="pushflow;scalar_source;scalar_relay"
# Framework tests that need every shipped plugin: they run in sanitize-asan.
SAN_FRAMEWORK_EXCLUDE := ^(Graphs\.EveryShippedGraphValidates|Integration\.|PluginReadme\.)
# Executor.WallClockRunsInRealTime checks wall-clock pacing (at least 10 of 30 ticks in 0.3 s), which TSan's slowdown
# on a busy machine breaks: it is a timing test, not a threading one (it runs without a race report under TSan), and
# runs in every other build.
TSAN_TESTS := ^(Executor|GraphWiring)\.
TSAN_EXCLUDE := ^Executor\.WallClockRunsInRealTime$$
FUZZ_SECONDS ?= 20
FUZZ_DIR ?= build/fuzz

sanitize: sanitize-asan sanitize-tsan

sanitize-asan: deps
	$(SAN_CONFIGURE) -B build/asan -DPUSHFLOW_SANITIZE=address,undefined
	$(SAN_NICE) cmake --build build/asan -j$(JOBS)
	cd build/asan && $(ASAN_ENV) ctest --output-on-failure -j$(JOBS) --timeout $(SAN_TIMEOUT)

sanitize-tsan: deps
	$(SAN_CONFIGURE) -B build/tsan -DPUSHFLOW_SANITIZE=thread $(SAN_FRAMEWORK_ONLY)
	$(SAN_NICE) cmake --build build/tsan -j$(JOBS) --target executor_test graph_wiring_test
	cd build/tsan && $(TSAN_ENV) ctest --output-on-failure -j$(JOBS) --timeout $(SAN_TIMEOUT) \
	  -R '$(TSAN_TESTS)' -E '$(TSAN_EXCLUDE)'

sanitize-framework: deps
	$(SAN_CONFIGURE) -B build/asan-framework -DPUSHFLOW_SANITIZE=address,undefined $(SAN_FRAMEWORK_ONLY)
	$(SAN_NICE) cmake --build build/asan-framework -j$(JOBS)
	cd build/asan-framework && $(ASAN_ENV) ctest --output-on-failure -j$(JOBS) --timeout $(SAN_TIMEOUT) \
	  -E '$(SAN_FRAMEWORK_EXCLUDE)'

fuzz: deps
	tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(JOBS)
