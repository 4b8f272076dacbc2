# The libFuzzer target for the .scm decoder; scripts/fuzz.sh configures,
# builds and runs it (cmake -DSCM_BUILD_FUZZ=ON with CXX=clang++).
#
# libscm itself is compiled with the fuzzer's coverage instrumentation and
# with ASan + UBSan: the decoder is what is fuzzed and checked, not only the
# harness.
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

add_executable(scm_decoder_fuzz scm_decoder_fuzz.cpp)
# zlib: the harness's mutator inflates and deflates chunks.
target_link_libraries(scm_decoder_fuzz PRIVATE scm_internal ZLIB::ZLIB)
target_compile_options(scm_decoder_fuzz PRIVATE -fsanitize=fuzzer,${SCM_FUZZ_SANITIZERS} ${SCM_FUZZ_FLAGS}
                       -Wall -Wextra -Wpedantic)
target_link_options(scm_decoder_fuzz PRIVATE -fsanitize=fuzzer,${SCM_FUZZ_SANITIZERS})
