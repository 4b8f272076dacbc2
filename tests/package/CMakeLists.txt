# A project of a libscm user: it finds the installed package and nothing
# else of the source tree. tests/package/run_package_test.cmake installs
# libscm into a temporary prefix, configures this project against it, builds
# it and runs its programs.
cmake_minimum_required(VERSION 3.20)
project(scm_consumer LANGUAGES CXX)

find_package(scm CONFIG REQUIRED)

# A remesh of a generated disk, written and streamed back, levels checked.
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE scm::scm)

# The C++ example of README.md, kept identical to it.
add_executable(quickstart quickstart.cpp)
target_link_libraries(quickstart PRIVATE scm::scm)

# The decoder alone: scm::codec, without the facade.
add_executable(codec_only codec_only.cpp)
target_link_libraries(codec_only PRIVATE scm::codec)
