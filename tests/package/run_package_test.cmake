# cmake -DSCM_BUILD_DIR=... -DSCM_SOURCE_DIR=... -DWORK_DIR=... -DSCM_INSTALL_LIBDIR=lib
#       -DSCM_GENERATOR=Ninja -P run_package_test.cmake
# Installs the built libscm into WORK_DIR/prefix, builds tests/package
# against it with find_package(scm CONFIG REQUIRED) and runs its programs.
foreach(var SCM_BUILD_DIR SCM_SOURCE_DIR WORK_DIR SCM_INSTALL_LIBDIR SCM_GENERATOR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_package_test.cmake: -D${var}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "package test: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "package test: ${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("install into ${prefix}" ${CMAKE_COMMAND} --install "${SCM_BUILD_DIR}" --prefix "${prefix}")
set(config_dir "${prefix}/${SCM_INSTALL_LIBDIR}/cmake/scm")
if(NOT EXISTS "${config_dir}/scmConfig.cmake" OR NOT EXISTS "${config_dir}/scmConfigVersion.cmake")
  message(FATAL_ERROR "package test: the install has no ${config_dir}/scmConfig.cmake and scmConfigVersion.cmake")
endif()
# The installed headers are exactly the public ones: libscm/include, nothing of libscm/src.
file(GLOB_RECURSE installed RELATIVE "${prefix}/include" "${prefix}/include/*")
file(GLOB_RECURSE public RELATIVE "${SCM_SOURCE_DIR}/libscm/include" "${SCM_SOURCE_DIR}/libscm/include/*.h")
list(SORT installed)
list(SORT public)
if(NOT installed STREQUAL public)
  message(FATAL_ERROR "package test: installed headers differ from libscm/include:\n${installed}\n${public}")
endif()
run("configure the consumer project" ${CMAKE_COMMAND} -S "${SCM_SOURCE_DIR}/tests/package" -B "${WORK_DIR}/build"
    -G "${SCM_GENERATOR}" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}")
run("build the consumer project" ${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("remesh, write, stream back" "${WORK_DIR}/build/consumer" "${WORK_DIR}/consumer.scm")
message(STATUS "${last_output}")
run("read with scm::codec alone" "${WORK_DIR}/build/codec_only" "${WORK_DIR}/consumer.scm")
if(NOT last_output MATCHES "level 3: ")
  message(FATAL_ERROR "package test: codec_only did not list level 3:\n${last_output}")
endif()

# README.md's C++ example is tests/package/quickstart.cpp, character for character.
file(READ "${SCM_SOURCE_DIR}/README.md" readme)
file(READ "${SCM_SOURCE_DIR}/tests/package/quickstart.cpp" quickstart)
string(FIND "${readme}" "```cpp\n${quickstart}```" at)
if(at EQUAL -1)
  message(FATAL_ERROR "package test: README.md has no ```cpp block equal to tests/package/quickstart.cpp")
endif()
run("README's example on corpus/tiny_square.obj" "${WORK_DIR}/build/quickstart"
    "${SCM_SOURCE_DIR}/corpus/tiny_square.obj" "${WORK_DIR}/quickstart.scm")
if(NOT last_output MATCHES "bytes: level 5\n$")
  message(FATAL_ERROR "package test: README's example did not end at level 5:\n${last_output}")
endif()
