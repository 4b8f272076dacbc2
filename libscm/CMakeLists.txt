# libscm: one folder per pipeline stage, include/ mirrors src/ one to one.
file(GLOB_RECURSE SCM_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(scm STATIC ${SCM_SOURCES})
add_library(scm::scm ALIAS scm)
target_include_directories(scm PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Internal headers live beside their sources (src/<module>/*.h) and are not
# installed; in-tree tests, benches and tools reach them through scm_internal.
target_include_directories(scm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
add_library(scm_internal INTERFACE)
target_include_directories(scm_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(scm_internal INTERFACE scm)
target_link_libraries(scm PUBLIC OpenMeshCore Eigen3::Eigen PRIVATE ZLIB::ZLIB PkgConfig::LIBDEFLATE draco::draco)
target_compile_definitions(scm PUBLIC _USE_MATH_DEFINES)
# 1: the Draco coding of base meshes (format/draco_base.cpp) is compiled in;
# 0: encode_scm writes plain bases and the decoder refuses Draco ones.
target_compile_definitions(scm PRIVATE SCM_WITH_DRACO=$<TARGET_EXISTS:draco::draco>)
target_compile_options(scm PRIVATE -Wall -Wextra -Wpedantic)
# sqrt without errno: the library never reads errno, and it lets the
# compiler inline and vectorize square roots (format/prediction.cpp). It
# changes no result: IEEE square roots are correctly rounded either way.
target_compile_options(scm PRIVATE -fno-math-errno)
# No fused multiply-adds: the .scm format fixes the order and rounding of
# every operation of its predictions and frames (format-spec/README.md), so
# that a build with -march=native decodes the same doubles as any other.
target_compile_options(scm PRIVATE -ffp-contract=off)
