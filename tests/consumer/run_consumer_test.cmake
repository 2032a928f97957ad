# SPDX-License-Identifier: GPL-3.0-or-later
# cmake -DHEVCTL_BINARY_DIR=... -DCONSUMER_SOURCE_DIR=... -DWORK_DIR=... [-DCONFIG=...]
#       [-DGENERATOR=...] [-DCXX_COMPILER=...] [-DCXX_FLAGS=...] [-DEXE_LINKER_FLAGS=...]
#       -P run_consumer_test.cmake
# Installs the hevctl build tree into WORK_DIR/prefix, then configures, builds and tests
# tests/consumer against that prefix only. With -DHIDE_DIR=<source tree>, it then copies the
# prefix outside that tree and runs the installed hevctl from there in a private mount
# namespace (unshare -m) where HIDE_DIR is an empty tmpfs: the program must find everything it
# needs (data/paper.toml, the fuzzy rule base) without the source tree. Any failing step fails
# the test.
foreach(var HEVCTL_BINARY_DIR CONSUMER_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_consumer_test.cmake: ${var} is not set")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG RelWithDebInfo)
endif()

function(run_step name)
  message(STATUS "consumer test: ${name}: ${ARGN}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer test: ${name} failed (${rc})")
  endif()
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run_step(install "${CMAKE_COMMAND}" --install "${HEVCTL_BINARY_DIR}" --prefix "${prefix}"
         --config "${CONFIG}")
foreach(f include/hevctl/lti/transfer_function.h include/hevctl/plant/paper_models.h)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "consumer test: ${f} was not installed")
  endif()
endforeach()

set(configure_args -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build"
    "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_BUILD_TYPE=${CONFIG}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(GENERATOR)
  list(APPEND configure_args -G "${GENERATOR}")
endif()
if(CXX_COMPILER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
# The same flags as the hevctl build (the asan preset's sanitizers must reach the link).
list(APPEND configure_args "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
     "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}")
run_step(configure "${CMAKE_COMMAND}" ${configure_args})
run_step(build "${CMAKE_COMMAND}" --build "${WORK_DIR}/build" --config "${CONFIG}")
run_step(test "${CMAKE_CTEST_COMMAND}" --test-dir "${WORK_DIR}/build" -C "${CONFIG}"
         --output-on-failure)

if(HIDE_DIR)
  string(RANDOM LENGTH 8 tag)
  set(outside "/tmp/hevctl-installed-${tag}")
  file(REMOVE_RECURSE "${outside}")
  file(COPY "${prefix}/" DESTINATION "${outside}")
  # The source tree and everything in it (the build tree too) is an empty directory here.
  set(script "set -e
mount -t tmpfs hevctl-hidden '${HIDE_DIR}'
test -z \"$(ls -A '${HIDE_DIR}')\"
cd '${outside}'
unset HEVCTL_SOURCE_DIR
./bin/hevctl simulate --controller stf-pid --t-final 2 --json > simulate.json
grep -q '\"status\": \"ok\"' simulate.json
grep -q 'stf_pid.fll (embedded)' simulate.json
./bin/hevctl reproduce --only table4 --no-figures --out out
test -s out/results.json")
  run_step(installed-outside-the-tree unshare --mount --propagation private sh -c "${script}")
  file(REMOVE_RECURSE "${outside}")
endif()
