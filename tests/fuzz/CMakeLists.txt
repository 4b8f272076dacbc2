# The libFuzzer targets: the .scm decoder, the mesh readers (with
# validation) and the remesher on small meshes. scripts/fuzz.sh configures,
# builds and runs them (cmake -DSCM_BUILD_FUZZ=ON with CXX=clang++).
#
# libscm itself is compiled with the fuzzer's coverage instrumentation and
# with ASan + UBSan: the library is what is fuzzed and checked, not only the
# harnesses.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SCM_BUILD_FUZZ needs clang (libFuzzer comes with it): "
                      "configure with CXX=clang++, or run scripts/fuzz.sh")
endif()

set(SCM_FUZZ_SANITIZERS address,undefined)
# UBSan's default is to print and go on, which libFuzzer would not count as
# a failure: every report must abort. Frame pointers give whole stack traces.
set(SCM_FUZZ_FLAGS -fno-sanitize-recover=all -fno-omit-frame-pointer)

foreach(library scm_core scm_codec)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link,${SCM_FUZZ_SANITIZERS} ${SCM_FUZZ_FLAGS})
  # Anything that links the instrumented library needs the sanitizer runtimes.
  target_link_options(${library} INTERFACE -fsanitize=${SCM_FUZZ_SANITIZERS})
endforeach()

foreach(target scm_decoder_fuzz mesh_reader_fuzz pipeline_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE scm_internal)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,${SCM_FUZZ_SANITIZERS} ${SCM_FUZZ_FLAGS}
                         -Wall -Wextra -Wpedantic)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,${SCM_FUZZ_SANITIZERS})
endforeach()
# zlib: the decoder harness's mutator inflates and deflates chunks.
target_link_libraries(scm_decoder_fuzz PRIVATE ZLIB::ZLIB)
