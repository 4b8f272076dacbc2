# Thin command-line front ends: parse into a settings struct, call the
# library, map each failing stage to its own exit code (tools/cli_common.h).
file(GLOB SCM_TOOL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/scm-*.cpp")
foreach(src ${SCM_TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE scm::scm)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
