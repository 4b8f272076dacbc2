find_package(Catch2 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # to read the tools' --stats
include(Catch)

# One test binary; a test file per library module, mirroring libscm/src/.
file(GLOB_RECURSE SCM_TEST_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.cpp")
include(${CMAKE_CURRENT_SOURCE_DIR}/support/corpus_registry.cmake)  # scm_corpus_registry, shared with bench/
add_executable(scm_tests support/main.cpp support/test_meshes.cpp support/scm_checks.cpp
                         support/corpus_registry_test.cpp ${SCM_TEST_SOURCES})
target_include_directories(scm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# draco: format/draco_base_test.cpp writes Draco streams of its own.
target_link_libraries(scm_tests PRIVATE scm::scm scm_corpus_registry Catch2::Catch2 nlohmann_json::nlohmann_json
                                        ZLIB::ZLIB draco::draco)
target_compile_definitions(scm_tests PRIVATE
  SCM_PROJECT_CORPUS="${PROJECT_SOURCE_DIR}/corpus"
  SCM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SCM_TOOLS_DIR="$<TARGET_FILE_DIR:scm_tests>/../tools")
catch_discover_tests(scm_tests)
# The CLI tests run the built tools: build them first.
if(SCM_BUILD_TOOLS)
  add_dependencies(scm_tests scm-remesh scm-metrics scm-info scm-extract-lod)
endif()

# The decoder written from format-spec/README.md alone (scripts/decode_scm.py)
# must decode the reference file to its expected meshes: the spec is enough.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME "format-spec: an independent Python decoder reproduces the reference file's levels"
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_independent_decoder.py
                   ${PROJECT_SOURCE_DIR}/scripts/decode_scm.py ${CMAKE_CURRENT_SOURCE_DIR}/data/scm
                   ${CMAKE_CURRENT_BINARY_DIR}/independent_decoder)
else()
  message(STATUS "python3 not found: the independent-decoder test of format-spec/ is skipped")
endif()
