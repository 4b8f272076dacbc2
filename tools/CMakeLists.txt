# Thin command-line front ends: parse into a settings struct, call the
# library, map each failing stage to its own exit code (cli_common.h).
find_package(nlohmann_json 3 REQUIRED)
file(GLOB SCM_TOOL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/scm-*.cpp")
foreach(src ${SCM_TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE scm_internal nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endforeach()
