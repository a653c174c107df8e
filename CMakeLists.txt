# tiltwin: a DDS-based digital twin that keeps wheel-legged harvesters from tipping over.
cmake_minimum_required(VERSION 3.18)
project(tiltwin VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TILTWIN_WERROR "Treat warnings as errors (CI)" OFF)
option(TILTWIN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TILTWIN_FUZZ "Build the libFuzzer targets of tests/fuzz/ (clang; everything with ASan and UBSan)" OFF)
option(TILTWIN_TSAN "Build with ThreadSanitizer" OFF)

# POSIX.1-2008 for clock_gettime, sigaction, realpath in strict C11 mode.
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
# Where the processes find the shipped configuration when none is given.
add_compile_definitions(TILTWIN_SOURCE_CONFIG="${PROJECT_SOURCE_DIR}/config")
add_compile_options(-Wall -Wextra -Wpedantic -Wmissing-prototypes -Wstrict-prototypes
                    -Wshadow -Wformat=2 -Wundef -Wpointer-arith -Wvla)
if(TILTWIN_WERROR)
  add_compile_options(-Werror)
endif()
if(TILTWIN_SANITIZE OR TILTWIN_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TILTWIN_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TILTWIN_FUZZ needs clang and its libFuzzer (CC=clang; Debian: clang libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(TILTWIN_TSAN)
  if(TILTWIN_SANITIZE OR TILTWIN_FUZZ)
    message(FATAL_ERROR "TILTWIN_TSAN does not combine with TILTWIN_SANITIZE or TILTWIN_FUZZ")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# The optimised builds at -O3, and optimised across files and libraries at
# link time where the compiler can: the model's and the engine's small
# fixed-size loops (3x3 and 4x4 products, the Dormand-Prince stages) unrolled
# and vectorised, still without reassociation or contraction (no
# -ffast-math, no -march: the results are the same to the bit,
# scripts/fingerprint.sh), about a fifth less per sample (bench/system/README.md).
# The sanitizer builds keep their own flags.
add_compile_options($<$<CONFIG:RelWithDebInfo,Release>:-O3>)
if(NOT (TILTWIN_SANITIZE OR TILTWIN_FUZZ OR TILTWIN_TSAN))
  include(CheckIPOSupported)
  check_ipo_supported(RESULT TILTWIN_IPO LANGUAGES C)
  if(TILTWIN_IPO)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO ON)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
  endif()
endif()

find_package(CycloneDDS REQUIRED)
find_package(SUNDIALS REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

include(GNUInstallDirs)
enable_testing()

# Floors, bottom up; a folder links only what stands below it.
#   base:      math and units, the error space, the quantity reader, the command line
#   http:      the read-only HTTP server (libmicrohttpd), snapshots, the Prometheus exposition
#   ground:    idl (the wire contract), model (the machine model: pure C, no DDS, no ODE)
#   processes: plant_ode (ODE plant), twin (estimates and predictions), monitor (alerts)
#   on top:    tools (tiltwin-calc), reproduce (the paper's situations), bench, tests
# Data flows plant -> ChassisState -> twin -> TwinEstimate -> monitor -> Alert.
add_subdirectory(base)
add_subdirectory(http)
add_subdirectory(idl)
add_subdirectory(model)
add_subdirectory(plant_ode)
add_subdirectory(twin)
add_subdirectory(monitor)
add_subdirectory(tools)
add_subdirectory(reproduce)
add_subdirectory(bench)
add_subdirectory(tests)

# The installation: programs in PREFIX/bin, the data they ship in
# PREFIX/share/tiltwin (the same layout as config/, so scenarios still find
# their chassis by their relative paths). Programs look for it beside
# themselves, at <their folder>/../share/tiltwin (base/twb_data.c), so the
# installed tree can be moved; TILTWIN_DATA_DIR points elsewhere. The
# shipped campaigns name their scenarios as ../scenarios/..., so they run from
# there too (tiltwin-campaign PREFIX/share/tiltwin/campaigns/smoke.json).
install(DIRECTORY config/chassis config/scenarios config/dds config/web config/campaigns DESTINATION share/tiltwin)
install(PROGRAMS scripts/pki.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME tiltwin-pki)
install(FILES docs/multihost.md docs/security.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The systemd units (PREFIX/lib/systemd/system) and their example environment file.
add_subdirectory(config/systemd)
