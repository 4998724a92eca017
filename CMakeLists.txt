cmake_minimum_required(VERSION 3.25)
project(hilrig VERSION 0.1.0 LANGUAGES C CXX)

# A hardware-in-the-loop rig for flying-robot autonomy: the `rig` world and
# device emulators, the onboard `autonomy`, and the `basestation`. See README.md.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(HILRIG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HILRIG_TSAN "Build with ThreadSanitizer (scripts/build --tsan)" OFF)
option(HILRIG_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HILRIG_BUILD_BENCHMARKS "Build the benchmark targets (not run by ctest)" ON)
option(HILRIG_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

# ccache, where installed (scripts/setup installs it): rebuilds on a fresh clone and in
# other worktrees reuse the objects compiled before.
find_program(HILRIG_CCACHE ccache)
if(HILRIG_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${HILRIG_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${HILRIG_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HilrigTargets)

# The fuzz build (scripts/fuzz) instruments every library for libFuzzer's
# coverage and runs it under ASan and UBSan; only the fuzz targets link libFuzzer.
if(HILRIG_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(HILRIG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HILRIG_TSAN)
  if(HILRIG_SANITIZE)
    message(FATAL_ERROR "HILRIG_TSAN and HILRIG_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Dependencies: all Debian packages, installed by scripts/setup.
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
if(HILRIG_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

enable_testing()

add_subdirectory(firmware_bridge)
add_subdirectory(autonomy)
add_subdirectory(rig)
add_subdirectory(basestation)
if(HILRIG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
