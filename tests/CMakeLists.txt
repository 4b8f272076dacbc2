find_package(Catch2 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # to read the tools' --stats
include(Catch)

if(SCM_SANITIZE_THREAD)
  # The ThreadSanitizer build: the reentrancy test alone (scripts/test_threads.sh).
  include(${CMAKE_CURRENT_SOURCE_DIR}/support/corpus_registry.cmake)
  add_executable(scm_thread_tests support/main.cpp support/skip.cpp support/test_meshes.cpp
                                  integration/reentrancy_test.cpp)
  target_include_directories(scm_thread_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(scm_thread_tests PRIVATE scm_internal scm_corpus_registry Catch2::Catch2)
  target_compile_definitions(scm_thread_tests PRIVATE SCM_PROJECT_CORPUS="${PROJECT_SOURCE_DIR}/corpus")
  catch_discover_tests(scm_thread_tests PROPERTIES SKIP_RETURN_CODE 77)
  return()
endif()

# One test binary; a test file per library module, mirroring libscm/src/.
file(GLOB_RECURSE SCM_TEST_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.cpp")
if(NOT SCM_WITH_DRACO)
  list(FILTER SCM_TEST_SOURCES EXCLUDE REGEX "/draco_[^/]*_test\\.cpp$")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/support/corpus_registry.cmake)  # scm_corpus_registry, shared with bench/
add_executable(scm_tests support/main.cpp support/skip.cpp support/skip_selftest.cpp support/test_meshes.cpp
                         support/scm_checks.cpp support/certified_distance.cpp support/certified_distance_test.cpp
                         support/corpus_registry_test.cpp
                         ${SCM_TEST_SOURCES})
target_include_directories(scm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scm_tests PRIVATE scm_internal scm_corpus_registry Catch2::Catch2 nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF
                                        ZLIB::ZLIB)
# support/certified_distance.cpp: an error bound checked independently of
# libscm's metrics, with CGAL's AABB tree (Debian libcgal-dev, header-only).
find_package(CGAL REQUIRED)
target_link_libraries(scm_tests PRIVATE CGAL::CGAL)
# io/gltf_write_tinygltf_test.cpp reads the glTF writer's files with a second parser.
target_link_libraries(scm_tests PRIVATE TinyGLTF::TinyGLTF)
target_compile_definitions(scm_tests PRIVATE _USE_MATH_DEFINES)
if(SCM_WITH_DRACO)
  # format/draco_base_test.cpp writes Draco streams of its own.
  target_link_libraries(scm_tests PRIVATE draco::draco)
endif()
target_compile_definitions(scm_tests PRIVATE
  SCM_PROJECT_CORPUS="${PROJECT_SOURCE_DIR}/corpus"
  SCM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SCM_GLTF_VALIDATOR_DIR="${CMAKE_CURRENT_SOURCE_DIR}/gltf_validator"
  SCM_TOOLS_DIR="$<TARGET_FILE_DIR:scm_tests>/../tools"
  # support/robustness_record.h: the bad inputs tried, for docs/robustness.md.
  SCM_ROBUSTNESS_DIR="${CMAKE_BINARY_DIR}/robustness")
# A test case that could not check what it is about (the shared corpus is
# absent) exits with 77 (support/skip.h): CTest reports it as skipped.
catch_discover_tests(scm_tests PROPERTIES SKIP_RETURN_CODE 77)
# The CLI tests run the built tools: build them first.
if(SCM_BUILD_TOOLS)
  add_dependencies(scm_tests scm-remesh scm-metrics scm-info scm-extract-lod scm-convert)
endif()

# The decoder written from format-spec/README.md alone (scripts/decode_scm.py)
# must decode the reference file to its expected meshes: the spec is enough.
# Without python3 the test is still there, reported by CTest as skipped.
set(SCM_DECODER_TEST "format-spec: an independent Python decoder reproduces the reference file's levels")
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME "${SCM_DECODER_TEST}"
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_independent_decoder.py
                   ${PROJECT_SOURCE_DIR}/scripts/decode_scm.py ${CMAKE_CURRENT_SOURCE_DIR}/data/scm
                   ${CMAKE_CURRENT_BINARY_DIR}/independent_decoder)
  add_test(NAME "layers: libscm's include graph has no back-edge between modules and no cycle"
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/include_graph.py --check)
else()
  message(STATUS "python3 not found: the independent-decoder test of format-spec/ will be reported as skipped")
  add_test(NAME "${SCM_DECODER_TEST}"
           COMMAND sh -c "echo 'SKIPPED: python3 was not found when the build was configured'; exit 77")
endif()
set_tests_properties("${SCM_DECODER_TEST}" PROPERTIES SKIP_RETURN_CODE 77)

# The skip machinery itself (support/skip.h): scm_tests exits with 77 when
# every test case it ran skipped, with 0 when some did not, and with a
# failure when a test case that skipped also failed; a real corpus test with
# the corpus pointed elsewhere (SCM_SHARED_CORPUS in the environment) skips.
function(scm_expect_exit_code name expected)
  add_test(NAME "test support: ${name}"
           COMMAND ${CMAKE_COMMAND} -DEXPECTED=${expected} -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_exit_code.cmake
                   $<TARGET_FILE:scm_tests> ${ARGN})
  set_tests_properties("test support: ${name}" PROPERTIES ENVIRONMENT "SCM_SHARED_CORPUS=/nonexistent/shared/corpus")
endfunction()
scm_expect_exit_code("a test case that only skips exits with 77" 77 "skip self-test: skips")
scm_expect_exit_code("a test case that checks a part and skips another exits with 77" 77
                     "skip self-test: checks a part and skips another")
scm_expect_exit_code("a run where some test cases skip and some pass exits with 0" 0
                     "skip self-test: skips,skip self-test: passes")
scm_expect_exit_code("a test case that skips and fails exits with 1" 1 "skip self-test: skips and fails")
scm_expect_exit_code("a corpus test without the corpus exits with 77" 77
                     "camel_b.obj comes with 2032 per-vertex texture coordinates")

# A user's project: install into a temporary prefix, find_package(scm), build
# and run a consumer that remeshes, writes, streams back and checks levels.
if(SCM_INSTALL)
  add_test(NAME "package: an installed libscm builds and runs a find_package(scm) consumer project"
           COMMAND ${CMAKE_COMMAND} -DSCM_BUILD_DIR=${PROJECT_BINARY_DIR} -DSCM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
                   -DSCM_INSTALL_LIBDIR=${CMAKE_INSTALL_LIBDIR} "-DSCM_GENERATOR=${CMAKE_GENERATOR}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_test.cmake)
  set_tests_properties("package: an installed libscm builds and runs a find_package(scm) consumer project"
                       PROPERTIES TIMEOUT 600)
endif()
