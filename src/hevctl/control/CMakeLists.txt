# SPDX-License-Identifier: GPL-3.0-or-later
# Control laws: PI/PID, the self-tuning fuzzy PID (fuzzylite, behind one adapter, linked
# privately: no public header includes a fuzzylite header), the sliding-mode MRAS, tuning
# (Boost.Math's TOMS 748 through lti/scalar_search.h, also private).
# Every .cc here is part of the library; every test/<unit>_test.cc is the test control_<unit>_test.
file(GLOB HEVCTL_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hevctl_control ${HEVCTL_CONTROL_SOURCES})
add_library(hevctl::control ALIAS hevctl_control)
target_include_directories(hevctl_control PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
# plant: tune_throttle_pi() takes plant::Parameters (eq 16) and paper_pid_gains() reads
# data/paper.toml; DESIGN.md's layering has control above plant.
target_link_libraries(hevctl_control
  PUBLIC hevctl::lti hevctl::plant
  PRIVATE PkgConfig::fuzzylite Boost::headers hevctl_warnings)
# The fuzzy rule bases shipped in data/fuzzy/ (their build-tree location; tests and the CLI
# may also read them through HEVCTL_SOURCE_DIR).
target_compile_definitions(hevctl_control PRIVATE
  HEVCTL_FUZZY_DATA_DIR="${PROJECT_SOURCE_DIR}/data/fuzzy")

file(GLOB HEVCTL_CONTROL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cc)
foreach(test_source ${HEVCTL_CONTROL_TESTS})
  get_filename_component(unit ${test_source} NAME_WE)
  hevctl_add_test(NAME control_${unit} SOURCES ${test_source} LIBS hevctl::control hevctl::plant)
endforeach()
