# The project's own test corpus: a generator that writes corpus/*.obj, the
# textured cap (.glb, .obj, .mtl, .png) and corpus/bad/* (committed), and
# checks them. Standard library only - it does not link libscm, so it builds
# even when the library does not.
#
#   cmake --build build --target scm-make-corpus
#   build/corpus/scm-make-corpus corpus/
add_executable(scm-make-corpus generator/make_corpus.cpp)
target_compile_features(scm-make-corpus PRIVATE cxx_std_17)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # No fused multiply-add contraction: the same source gives the same bits on
  # every target (with the same libm), so regenerated files stay identical.
  target_compile_options(scm-make-corpus PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off)
endif()
