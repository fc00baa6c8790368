# pushflow: the two set-up commands. Both install missing Debian packages, configure and build first.
#   make demo   the closed-loop push in the simulated world
#   make test   the whole test suite (ctest)
BUILD_DIR ?= build/release
JOBS ?= 2
WERROR ?= $(if $(CI),ON,OFF)

# Debian 12 packages the build, the tests and the demo need (PyTorch only for the trainers and their tests).
PACKAGES := build-essential cmake ninja-build pkg-config \
  libeigen3-dev libopencv-dev libtbb-dev libprotobuf-dev protobuf-compiler libspdlog-dev \
  libgtest-dev libgmock-dev libbenchmark-dev libmujoco-dev libosmesa6-dev libqhull-dev libcli11-dev \
  python3-torch python3-onnx python3-opencv python3-numpy python3-matplotlib

.PHONY: deps configure build test demo bench clean

deps:
	@missing=$$(for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "pushflow: installing missing Debian packages:" $$missing; \
	  SUDO=$$( [ "$$(id -u)" -eq 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "pushflow: all Debian packages present"; fi

configure: deps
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
