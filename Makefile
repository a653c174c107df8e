# tiltwin: a thin Makefile over CMake (the way neovim does it).
#   make demo   install what is missing, build, run the main job on loopback and
#               print the live view's and the metrics' URLs (KEEP=1: run until Ctrl-C)
#   make test   install what is missing, build (warnings fatal), run every test,
#               then every test again under ASan+UBSan (build-asan/), each
#               libFuzzer target for a few seconds (build-fuzz/, clang) and the
#               multi-threaded twin end to end under ThreadSanitizer (build-tsan/)
# Other targets: build, test-asan (the same as test-sanitized), test-fuzz,
# test-tsan, fuzz (each libFuzzer target for FUZZ_SECONDS, default 60),
# reproduce (the paper's table and figures, plant against model), bench,
# install (PREFIX=/usr/local; DESTDIR=DIR stages it under DIR), clean.

BUILD_DIR  ?= build
PREFIX     ?= /usr/local
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=
FUZZ_SECONDS ?= 60
# Debian 12 packages the build and the tests need (README.md says why each).
DEB_PACKAGES := build-essential cmake pkg-config cyclonedds-dev cyclonedds-tools \
                libode-dev libsundials-dev libcjson-dev libcmocka-dev iproute2 nftables gnuplot-nox \
                clang libclang-rt-14-dev libsqlite3-dev sqlite3 jq openssl tcpdump \
                libsystemd-dev systemd \
                libmicrohttpd-dev prometheus curl chromium nodejs
# npm drives the browser test's puppeteer-core; Debian's nodejs ships without
# it, other builds of nodejs (NodeSource) bundle it and conflict with Debian's.
DEB_PACKAGES += $(if $(shell command -v npm 2>/dev/null),,npm)

.PHONY: all deps configure build test test-all test-sanitized test-asan test-fuzz test-tsan \
        fuzz fuzz-build demo reproduce bench install clean

all: build

deps:
	@scripts/install-deps.sh $(DEB_PACKAGES)

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DTILTWIN_WERROR=ON $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: test-all test-sanitized test-fuzz test-tsan

test-all: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 300

# Every test, the multi-process system tests included, under ASan+UBSan.
test-sanitized: deps
	@cmake -S . -B build-asan -DTILTWIN_WERROR=ON -DTILTWIN_SANITIZE=ON $(CMAKE_ARGS) >/dev/null
	@cmake --build build-asan -j $(JOBS)
	@cd build-asan && ctest --output-on-failure -j $(JOBS) --timeout 300

test-asan: test-sanitized

# The libFuzzer targets (tests/fuzz/, docs/fuzzing.md), built with clang in
# build-fuzz/, warnings fatal as in the gcc builds.
fuzz-build: deps
	@CC=clang cmake -S . -B build-fuzz -DTILTWIN_WERROR=ON -DTILTWIN_FUZZ=ON $(CMAKE_ARGS) >/dev/null
	@cmake --build build-fuzz -j $(JOBS) --target tiltwin_fuzz

# Each target for 3 s from its seed corpus: a crash, leak or sanitizer report fails.
test-fuzz: fuzz-build
	@cd build-fuzz && FUZZ_SECONDS=3 ctest --output-on-failure -j $(JOBS) -L fuzz --timeout 120

# Each target for FUZZ_SECONDS; findings in build-fuzz/tests/fuzz/NAME/.
fuzz: fuzz-build
	@cd build-fuzz && FUZZ_SECONDS=$(FUZZ_SECONDS) ctest --output-on-failure -j $(JOBS) -L fuzz \
	  --timeout $$(($(FUZZ_SECONDS) + 300)); status=$$?; cat tests/fuzz/*/summary.txt; exit $$status

# The twin with two worker threads end to end under ThreadSanitizer: only
# the programs that system test runs are built (in build-tsan/).
TSAN_PROGRAMS := tiltwin-plant tiltwin-twin tiltwin-monitor sys_rec sys_garbage sys_check mon_alertdump
test-tsan: deps
	@cmake -S . -B build-tsan -DTILTWIN_WERROR=ON -DTILTWIN_TSAN=ON $(CMAKE_ARGS) >/dev/null
	@cmake --build build-tsan -j $(JOBS) --target $(TSAN_PROGRAMS)
	@cd build-tsan && TSAN_OPTIONS="suppressions=$(CURDIR)/tests/tsan-suppressions.txt $${TSAN_OPTIONS:-}" \
	  ctest --output-on-failure --timeout 300 -R '^system_fleet_threads$$'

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
	@rm -rf build build-asan build-fuzz build-tsan
