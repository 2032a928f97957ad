# SPDX-License-Identifier: GPL-3.0-or-later
# The Python package `hevctl` (docs/python.md): hevctl/__init__.py and the pybind11 extension
# hevctl/_core, a thin layer over lti, robust, plant, study and report. In the build tree the
# package is <build>/python/hevctl (PYTHONPATH=<build>/python); it installs under
# HEVCTL_PYTHON_INSTALL_DIR of the prefix.
pybind11_add_module(hevctl_python MODULE NO_EXTRAS
  module.cc lti_bindings.cc robust_bindings.cc plant_bindings.cc analysis_bindings.cc
  study_bindings.cc)
set(hevctl_python_package_dir "${PROJECT_BINARY_DIR}/python/hevctl")
set_target_properties(hevctl_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY "${hevctl_python_package_dir}"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(hevctl_python PRIVATE hevctl::lti hevctl::robust hevctl::plant
  hevctl::study hevctl::report nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
  hevctl_warnings)
target_compile_definitions(hevctl_python PRIVATE HEVCTL_VERSION="${PROJECT_VERSION}")
# The pure-Python part of the package, copied next to the extension (configure_file re-runs
# when it changes).
configure_file(hevctl/__init__.py "${hevctl_python_package_dir}/__init__.py" COPYONLY)

# Where the package installs, relative to the prefix: the interpreter's platlib path made
# relative to its own prefix when it lies under it (Debian's /usr/bin/python3:
# lib/python3/dist-packages), else lib/python3/dist-packages.
if(NOT DEFINED HEVCTL_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c
            "import sys, sysconfig; print(sys.prefix); print(sysconfig.get_path('platlib', vars={'base': sys.prefix, 'platbase': sys.prefix}))"
    OUTPUT_VARIABLE hevctl_python_paths OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REPLACE "\n" ";" hevctl_python_paths "${hevctl_python_paths}")
  list(GET hevctl_python_paths 0 hevctl_python_prefix)
  set(hevctl_python_dir lib/python3/dist-packages)
  if(Python_SITEARCH MATCHES "^${hevctl_python_prefix}/(.+)$")
    set(hevctl_python_dir "${CMAKE_MATCH_1}")
  endif()
  set(HEVCTL_PYTHON_INSTALL_DIR "${hevctl_python_dir}" CACHE STRING
      "Install directory of the Python package hevctl, relative to the prefix")
endif()
install(TARGETS hevctl_python LIBRARY DESTINATION "${HEVCTL_PYTHON_INSTALL_DIR}/hevctl")
install(FILES hevctl/__init__.py DESTINATION "${HEVCTL_PYTHON_INSTALL_DIR}/hevctl")

# The pytest suite (tests/python/, Debian's python3-pytest), one ctest per file, label python
# (the asan preset builds no Python module; an ASan-built extension would not load into an
# uninstrumented interpreter). The tests run the built hevctl program to compare its --json
# documents with the module's results.
if(HEVCTL_BUILD_TESTS)
  file(GLOB hevctl_python_tests CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/python/test_*.py")
  foreach(test_file IN LISTS hevctl_python_tests)
    get_filename_component(test_name "${test_file}" NAME_WE)
    add_test(NAME python_${test_name}
      COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${test_file}"
      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
    set_tests_properties(python_${test_name} PROPERTIES
      LABELS python
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;HEVCTL_BINARY=$<TARGET_FILE:hevctl>;HEVCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  endforeach()
  # The done-when command of docs/python.md from an installed prefix (cmake --install into
  # the build tree, then the interpreter with PYTHONPATH at the installed package only).
  add_test(NAME python_installed_prefix_test
    COMMAND "${CMAKE_COMMAND}" "-DBINARY_DIR=${PROJECT_BINARY_DIR}"
            "-DPREFIX=${PROJECT_BINARY_DIR}/python-install-test"
            "-DPYTHON=${Python_EXECUTABLE}" "-DSITE_DIR=${HEVCTL_PYTHON_INSTALL_DIR}"
            -P "${PROJECT_SOURCE_DIR}/tests/python/run_installed_test.cmake")
  set_tests_properties(python_installed_prefix_test PROPERTIES LABELS "python;install")
endif()
