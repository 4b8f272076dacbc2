cmake_minimum_required(VERSION 3.20)
project(libscm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # The remesher is numeric code: an unoptimised build is 10-50x slower.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SCM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SCM_BUILD_TOOLS "Build the command-line tools" ON)
option(SCM_BUILD_BENCH "Build the benchmarks" ON)
option(SCM_BUILD_FUZZ "Build the libFuzzer target (needs clang)" OFF)

# Every dependency comes from a Debian package (see README: scripts/setup.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(ZLIB REQUIRED)
find_package(draco CONFIG REQUIRED)  # libdraco-dev: the optional Draco coding of the base mesh
# libdeflate-dev (no CMake config in Debian's 1.14: pkg-config): inflates the
# chunks two to three times as fast as zlib; zlib still writes them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)

# Where the shared, externally sourced corpus lives (never copied into the tree).
set(SCM_SHARED_CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/../shared/corpus" CACHE PATH
    "Directory of the shared real-mesh corpus; tests that need it skip when it is absent")

add_subdirectory(libscm)
add_subdirectory(corpus)
if(SCM_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(SCM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SCM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SCM_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)  # scripts/fuzz.sh: clang, libFuzzer, ASan, UBSan
endif()
