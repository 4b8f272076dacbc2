# Thin command-line front ends: parse (CLI11) into a settings struct that
# embeds the library's option structs, call the library, map each failing
# stage to its own exit code (cli_common.h).
find_package(nlohmann_json 3 REQUIRED)
# CLI11 (header-only): each tool's options, their range checks and --help.
find_package(CLI11 CONFIG REQUIRED)
# What several tools share: reading meshes (glTF selection), the remesh
# options, and writing levels (chains, glTF and Draco forms).
add_library(scm_tool_support STATIC mesh_input.cpp remesh_options.cpp level_output.cpp stdout_output.cpp)
target_link_libraries(scm_tool_support PUBLIC scm_internal CLI11::CLI11)
target_include_directories(scm_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(scm_tool_support PRIVATE -Wall -Wextra)
file(GLOB SCM_TOOL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/scm-*.cpp")
foreach(src ${SCM_TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE scm_tool_support nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endforeach()
if(SCM_INSTALL)
  foreach(src ${SCM_TOOL_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endforeach()
endif()
