# SPDX-License-Identifier: GPL-3.0-or-later
# Control laws: PI/PID, the self-tuning fuzzy PID (fuzzylite, behind one adapter, linked
# privately: no public header includes a fuzzylite header), the sliding-mode MRAS, tuning
# (Boost.Math's TOMS 748 through core/scalar_search.h, also private).
# Every .cc here is part of the library; every test/<unit>_test.cc is the test control_<unit>_test.
# The shipped rule base data/fuzzy/stf_pid.fll is compiled into the library, as data/paper.toml
# is into plant, so that an installed hevctl needs no source tree.
set(HEVCTL_FUZZY_RULES "${PROJECT_SOURCE_DIR}/data/fuzzy/stf_pid.fll")
set(hevctl_fuzzy_rules_cc "${CMAKE_CURRENT_BINARY_DIR}/stf_pid_fll_embedded.cc")
add_custom_command(
  OUTPUT "${hevctl_fuzzy_rules_cc}"
  COMMAND "${CMAKE_COMMAND}"
          "-DINPUT=${HEVCTL_FUZZY_RULES}"
          "-DOUTPUT=${hevctl_fuzzy_rules_cc}"
          "-DNAMESPACE=hevctl::control::internal"
          "-DFUNCTION=embedded_stf_pid_fll"
          -P "${PROJECT_SOURCE_DIR}/cmake/embed_data.cmake"
  DEPENDS "${HEVCTL_FUZZY_RULES}" "${PROJECT_SOURCE_DIR}/cmake/embed_data.cmake"
  COMMENT "Embedding data/fuzzy/stf_pid.fll"
  VERBATIM)
hevctl_add_module(control SOURCES "${hevctl_fuzzy_rules_cc}")
# plant: tune_throttle_pi() takes plant::Parameters (eq 16) and paper_pid_gains() reads
# data/paper.toml; DESIGN.md's layering has control above plant.
target_link_libraries(hevctl_control
  PUBLIC hevctl::lti hevctl::plant
  PRIVATE PkgConfig::fuzzylite Boost::headers hevctl_warnings)

hevctl_add_module_tests(control LIBS hevctl::control hevctl::plant)
