# The registry of the shared corpus' files (corpus_registry.h), one static
# library that tests/ and bench/ both link; included by each, defined once.
# Project test infrastructure: not installed, no Catch2.
include_guard(GLOBAL)
add_library(scm_corpus_registry STATIC ${CMAKE_CURRENT_LIST_DIR}/corpus_registry.cpp)
target_compile_features(scm_corpus_registry PUBLIC cxx_std_17)
# #include "support/corpus_registry.h" from tests/ and bench/ alike.
target_include_directories(scm_corpus_registry PUBLIC ${CMAKE_CURRENT_LIST_DIR}/..)
target_compile_definitions(scm_corpus_registry PRIVATE SCM_SHARED_CORPUS="${SCM_SHARED_CORPUS}")
