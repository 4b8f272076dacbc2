# The shared corpus' files: the registry the tests use (no Catch2).
include(${PROJECT_SOURCE_DIR}/tests/support/corpus_registry.cmake)
file(GLOB SCM_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src ${SCM_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE scm_internal scm_corpus_registry)
endforeach()

# scm_vs_draco decodes Draco files in-process when the Draco library is
# there (Debian: libdraco-dev); without it, it still runs Draco's CLI.
if(TARGET scm_vs_draco)
  find_package(draco CONFIG QUIET)
  if(TARGET draco::draco)
    target_link_libraries(scm_vs_draco PRIVATE draco::draco)
    target_compile_definitions(scm_vs_draco PRIVATE SCM_DRACO_LIB=1)
  endif()
endif()
