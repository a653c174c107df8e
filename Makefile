# tiltwin: a thin Makefile over CMake (the way neovim does it).
#   make demo   install what is missing, build, run the main job on loopback
#   make test   install what is missing, build (warnings fatal), run every test,
#               then the unit and DDS tests again under ASan+UBSan (build-asan/)
# Other targets: build, test-asan (the whole suite under ASan+UBSan),
# reproduce (the paper's table and figures, plant against model), bench,
# install (PREFIX=/usr/local), clean.

BUILD_DIR  ?= build
PREFIX     ?= /usr/local
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=
# Debian 12 packages the build and the tests need (README.md says why each).
DEB_PACKAGES := build-essential cmake pkg-config cyclonedds-dev cyclonedds-tools \
                libode-dev libsundials-dev libcjson-dev libcmocka-dev iproute2 gnuplot-nox

.PHONY: all deps configure build test test-all test-sanitized test-asan demo reproduce bench install clean

all: build

deps:
	@scripts/install-deps.sh $(DEB_PACKAGES)

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DTILTWIN_WERROR=ON $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: test-all test-sanitized

test-all: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 300

# The end-to-end system tests (label "system") run at real-time pace and are
# left out here: the sanitizers watch the same code in the unit and DDS tests.
test-sanitized: deps
	@cmake -S . -B build-asan -DTILTWIN_WERROR=ON -DTILTWIN_SANITIZE=ON $(CMAKE_ARGS) >/dev/null
	@cmake --build build-asan -j $(JOBS)
	@cd build-asan && ctest --output-on-failure -j $(JOBS) --timeout 300 -LE system

test-asan:
	@$(MAKE) --no-print-directory test-all BUILD_DIR=build-asan CMAKE_ARGS="-DTILTWIN_SANITIZE=ON $(CMAKE_ARGS)"

demo: build
	@scripts/demo.sh $(BUILD_DIR)

# The paper's nine situations, plant against model: table, runs, figures.
REPRODUCE_OUT ?= $(BUILD_DIR)/reproduction
reproduce: build
	@$(BUILD_DIR)/reproduce/tiltwin-reproduce --out $(REPRODUCE_OUT)
	@echo "tiltwin: table, runs and figures in $(REPRODUCE_OUT)/"

bench: build
	@scripts/bench.sh $(BUILD_DIR)

install: build
	@cmake --install $(BUILD_DIR) --prefix $(PREFIX)

clean:
	@rm -rf build build-asan
