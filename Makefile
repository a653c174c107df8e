# tiltwin: a thin Makefile over CMake (the way neovim does it).
#   make demo   install what is missing, build, run the main job on loopback
#   make test   install what is missing, build (warnings fatal), run every test
# Other targets: build, test-asan (ASan+UBSan build in build-asan/), bench,
# install (PREFIX=/usr/local), clean.

BUILD_DIR  ?= build
PREFIX     ?= /usr/local
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=
# Debian 12 packages the build and the tests need (README.md says why each).
DEB_PACKAGES := build-essential cmake pkg-config cyclonedds-dev cyclonedds-tools \
                libode-dev libsundials-dev libcjson-dev libcmocka-dev iproute2

.PHONY: all deps configure build test test-asan demo bench install clean

all: build

deps:
	@scripts/install-deps.sh $(DEB_PACKAGES)

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DTILTWIN_WERROR=ON $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 300

test-asan:
	@$(MAKE) --no-print-directory test BUILD_DIR=build-asan CMAKE_ARGS="-DTILTWIN_SANITIZE=ON $(CMAKE_ARGS)"

demo: build
	@scripts/demo.sh $(BUILD_DIR)

bench: build
	@scripts/bench.sh $(BUILD_DIR)

install: build
	@cmake --install $(BUILD_DIR) --prefix $(PREFIX)

clean:
	@rm -rf build build-asan
