cmake_minimum_required(VERSION 3.20)
project(libscm VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # The remesher is numeric code: an unoptimised build is 10-50x slower.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_EXTENSIONS OFF)

# Tools, tests and benches are for libscm's own checkout; a project that adds
# libscm as a subdirectory gets the libraries only, unless it asks.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" SCM_IS_TOP_LEVEL)
option(SCM_BUILD_TOOLS "Build the command-line tools" ${SCM_IS_TOP_LEVEL})
option(SCM_BUILD_TESTS "Build the Catch2 test suite (needs the tools)" ${SCM_IS_TOP_LEVEL})
option(SCM_BUILD_BENCH "Build the benchmarks" ${SCM_IS_TOP_LEVEL})
option(SCM_BUILD_FUZZ "Build the libFuzzer target (needs clang)" OFF)
option(SCM_WITH_DRACO "Draco coding of the .scm base mesh (Debian: libdraco-dev)" ON)
option(SCM_INSTALL "Generate the install rules and the scm CMake package" ${SCM_IS_TOP_LEVEL})
# AddressSanitizer + UndefinedBehaviorSanitizer on everything built here
# (libraries, tools, tests, benches): scripts/test_sanitized.sh builds the
# suite so into build-asan/ and runs it. Every report aborts: a test cannot
# pass with one.
option(SCM_SANITIZE "Build with -fsanitize=address,undefined (every report fatal)" OFF)
if(SCM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# ThreadSanitizer on the library and the reentrancy test only (the test
# suite is cut to tests/integration/reentrancy_test.cpp): scripts/
# test_threads.sh builds it into build-tsan/ and runs it.
option(SCM_SANITIZE_THREAD "Build with -fsanitize=thread and only the reentrancy test" OFF)
if(SCM_SANITIZE_THREAD)
  if(SCM_SANITIZE)
    message(FATAL_ERROR "SCM_SANITIZE and SCM_SANITIZE_THREAD exclude each other (one build each)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

include(GNUInstallDirs)

# Every dependency comes from a Debian package (README: scripts/setup.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(ZLIB REQUIRED)
# libdeflate-dev (no CMake config in Debian's 1.14: pkg-config): inflates the
# chunks two to three times as fast as zlib; zlib still writes them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# tinygltf (libtinygltf-dev): glTF and GLB parsing and writing. stb
# (libstb-dev, pkg-config): PNG and JPEG coding, the same library tinygltf
# decodes images with.
find_package(TinyGLTF CONFIG REQUIRED)
# nlohmann-json (header only, which tinygltf itself parses with): the JSON of
# the .scm material chunk and of the glTF writer (which keeps every byte of
# the buffers and extensions in its own hands), and the reader edits a Draco
# asset's JSON before tinygltf sees it (src/io/gltf_draco_json.h).
find_package(nlohmann_json 3 CONFIG REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
if(SCM_WITH_DRACO)
  find_package(draco CONFIG QUIET)
  if(NOT TARGET draco::draco)
    message(FATAL_ERROR "SCM_WITH_DRACO is ON but Draco was not found: install libdraco-dev "
                        "(or configure with -DSCM_WITH_DRACO=OFF: .scm files with a Draco base mesh then "
                        "cannot be read or written)")
  endif()
endif()
if(SCM_BUILD_TESTS AND NOT SCM_BUILD_TOOLS AND NOT SCM_SANITIZE_THREAD)
  message(FATAL_ERROR "SCM_BUILD_TESTS needs SCM_BUILD_TOOLS: the command-line tests run the tools")
endif()

# Where the shared, externally sourced corpus lives (never copied into the tree).
set(SCM_SHARED_CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/../shared/corpus" CACHE PATH
    "Directory of the shared real-mesh corpus; tests that need it skip when it is absent")

add_subdirectory(libscm)
if(SCM_IS_TOP_LEVEL)
  add_subdirectory(corpus)
endif()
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

