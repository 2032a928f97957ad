# SPDX-License-Identifier: GPL-3.0-or-later
# python_installed_prefix_test: installs the build tree into PREFIX, then runs README's
# done-when command with PYTHONPATH at the installed package only (PREFIX/SITE_DIR), from a
# directory outside the build and source trees.
#   cmake -DBINARY_DIR=... -DPREFIX=... -DPYTHON=... -DSITE_DIR=... -P run_installed_test.cmake
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BINARY_DIR}" --prefix "${PREFIX}"
                OUTPUT_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
set(site "${PREFIX}/${SITE_DIR}")
if(NOT EXISTS "${site}/hevctl/__init__.py")
  message(FATAL_ERROR "no hevctl package under ${site}")
endif()
set(code "import hevctl, sys; assert hevctl.__file__.startswith(sys.argv[1]), hevctl.__file__; print(hevctl.lti.stability_margins(hevctl.lti.TransferFunction('5e7/(s^5+691.7s^4+1.95e4s^3+6.17e4s^2+5.08e4s+25.4)') * 1e-4))")
file(MAKE_DIRECTORY "${PREFIX}/run")
execute_process(COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${site}"
                        "${PYTHON}" -c "${code}" "${site}"
                WORKING_DIRECTORY "${PREFIX}/run"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
message(STATUS "${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "StabilityMargins\\(gain_margin=")
  message(FATAL_ERROR "the installed module failed (${rc}): ${err}")
endif()
file(REMOVE_RECURSE "${PREFIX}")
