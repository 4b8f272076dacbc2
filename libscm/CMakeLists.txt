# libscm: one folder per pipeline stage, include/ mirrors src/ one to one.
# Three targets follow the dependency graph:
#   scm::core   the remesher and the hierarchy (OpenMesh vectors, Eigen)
#   scm::codec  .scm reading and writing (zlib, libdeflate; Draco optional)
#   scm::scm    both, plus remesh_to_scm: the file scm-remesh writes
# Internal headers live beside their sources (src/<module>/*.h) and are not
# installed; in-tree tests, benches and tools reach them through scm_internal.

function(scm_library_defaults target)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_17)
  # M_PI on MSVC; glibc defines it anyway. Not a definition users inherit.
  target_compile_definitions(${target} PRIVATE _USE_MATH_DEFINES)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # sqrt without errno: the library never reads errno, and it lets the
  # compiler inline and vectorize square roots (format/prediction.cpp). It
  # changes no result: IEEE square roots are correctly rounded either way.
  target_compile_options(${target} PRIVATE -fno-math-errno)
  # No fused multiply-adds: the .scm format fixes the order and rounding of
  # every operation of its predictions and frames (format-spec/README.md), so
  # that a build with -march=native decodes the same doubles as any other.
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# Draco where the build has it; SCM_WITH_DRACO tells the sources either way.
function(scm_link_draco target)
  if(SCM_WITH_DRACO)
    target_link_libraries(${target} PRIVATE draco::draco)
  endif()
  target_compile_definitions(${target} PRIVATE SCM_WITH_DRACO=$<BOOL:${SCM_WITH_DRACO}>)
endfunction()

set(SCM_CORE_MODULES core io topology param chart base refine atlas lift texture metrics fit)
set(SCM_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/remesh.cpp)
foreach(module ${SCM_CORE_MODULES})
  file(GLOB module_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/*.cpp")
  list(APPEND SCM_CORE_SOURCES ${module_sources})
endforeach()
add_library(scm_core ${SCM_CORE_SOURCES})
add_library(scm::core ALIAS scm_core)
set_target_properties(scm_core PROPERTIES EXPORT_NAME core OUTPUT_NAME scm_core)
scm_library_defaults(scm_core)
# OpenMesh: Vec3 is its vector type. Eigen: only in the solvers' sources.
target_link_libraries(scm_core PUBLIC OpenMeshCore PRIVATE Eigen3::Eigen TinyGLTF::TinyGLTF PkgConfig::STB)
# Header-only, used by the sources alone: nothing for an installed package to find.
target_link_libraries(scm_core PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# Draco: KHR_draco_mesh_compression and .drc in and out (io/gltf_*).
scm_link_draco(scm_core)

file(GLOB SCM_CODEC_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/format/*.cpp")
if(NOT SCM_WITH_DRACO)
  list(FILTER SCM_CODEC_SOURCES EXCLUDE REGEX "/draco_[^/]*\\.cpp$")
endif()
add_library(scm_codec ${SCM_CODEC_SOURCES})
add_library(scm::codec ALIAS scm_codec)
set_target_properties(scm_codec PROPERTIES EXPORT_NAME codec OUTPUT_NAME scm_codec)
scm_library_defaults(scm_codec)
target_link_libraries(scm_codec PUBLIC scm_core PRIVATE ZLIB::ZLIB PkgConfig::LIBDEFLATE
                                           $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
scm_link_draco(scm_codec)

add_library(scm ${CMAKE_CURRENT_SOURCE_DIR}/src/remesh_to_scm.cpp)
add_library(scm::scm ALIAS scm)
set_target_properties(scm PROPERTIES EXPORT_NAME scm)
scm_library_defaults(scm)
target_link_libraries(scm PUBLIC scm_core scm_codec)

add_library(scm_internal INTERFACE)
target_include_directories(scm_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(scm_internal INTERFACE scm)
target_compile_definitions(scm_internal INTERFACE SCM_WITH_DRACO=$<BOOL:${SCM_WITH_DRACO}>)

if(NOT SCM_INSTALL)
  return()
endif()
# The scm CMake package: find_package(scm CONFIG REQUIRED), then link scm::scm
# (or scm::core / scm::codec alone).
include(CMakePackageConfigHelpers)
set(SCM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/scm)
install(TARGETS scm_core scm_codec scm EXPORT scmTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/scm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT scmTargets NAMESPACE scm:: DESTINATION ${SCM_CMAKE_DIR})
configure_package_config_file(cmake/scmConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/scmConfig.cmake
                              INSTALL_DESTINATION ${SCM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/scmConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/scmConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/scmConfigVersion.cmake
        DESTINATION ${SCM_CMAKE_DIR})
