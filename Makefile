# The two set-up commands of the README: `make demo` and `make test`. Both install what is
# missing (Debian packages with apt-get), configure, build and run; both are idempotent.
BUILD    ?= build
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
SUDO     := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
APT_PKGS := cmake g++ make ninja-build pkg-config libeigen3-dev libgtest-dev libgmock-dev \
            libboost-dev libceres-dev libbenchmark-dev

.PHONY: all deps configure build demo test clean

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

$(BUILD)/build.ninja:
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release

configure: deps $(BUILD)/build.ninja

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: configure
	cmake --build $(BUILD) -j $(JOBS) --target kinema_demo_rotations
	./$(BUILD)/examples/kinema_demo_rotations

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD)
