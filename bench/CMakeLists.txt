# The shared corpus' files: the registry the tests use (no Catch2).
include(${PROJECT_SOURCE_DIR}/tests/support/corpus_registry.cmake)
file(GLOB SCM_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src ${SCM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE scm_internal scm_corpus_registry)
endforeach()

# scm_vs_draco and evaluate decode Draco files in-process when the Draco
# library is there (Debian: libdraco-dev); without it, they still run
# Draco's CLI. evaluate runs meshoptimizer's simplifier in-process as the
# LOD peer (Debian: libmeshoptimizer-dev); without it, it has no LOD peer.
find_package(draco CONFIG QUIET)
find_package(meshoptimizer CONFIG QUIET)
foreach(target scm_vs_draco evaluate)
  if(TARGET ${target} AND TARGET draco::draco)
    target_link_libraries(${target} PRIVATE draco::draco)
    target_compile_definitions(${target} PRIVATE SCM_DRACO_LIB=1)
  endif()
endforeach()
if(TARGET evaluate)
  target_compile_definitions(evaluate PRIVATE SCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET meshoptimizer::meshoptimizer)
    target_link_libraries(evaluate PRIVATE meshoptimizer::meshoptimizer)
    target_compile_definitions(evaluate PRIVATE SCM_MESHOPT=1)
  endif()
endif()

# The evaluation against meshoptimizer and Draco, in its quick form: every
# output produced, every section of the report there, and the figures
# plausible (scripts/evaluation_report.py: finer levels closer and larger,
# budgets kept, Draco's PSNR rising with its bits).
if(TARGET evaluate AND SCM_BUILD_TESTS)
  add_test(NAME "evaluation: the quick run writes every table and plot, with plausible figures"
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/evaluate.sh --quick --bench $<TARGET_FILE:evaluate>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/evaluate_quick)
  set_tests_properties("evaluation: the quick run writes every table and plot, with plausible figures"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

