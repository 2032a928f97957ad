# SPDX-License-Identifier: GPL-3.0-or-later
add_library(hevctl_lti
  polynomial.cc
  transfer_function.cc
  tf_parser.cc
  state_space.cc
  slicot.cc
  norms.cc
  time_response.cc
  step_info.cc
  frequency.cc
  loop_analysis.cc
  reduction.cc
  discretize.cc
  disk_margin.cc)
add_library(hevctl::lti ALIAS hevctl_lti)
target_include_directories(hevctl_lti PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hevctl_lti
  PUBLIC hevctl::core Eigen3::Eigen
  PRIVATE ${HEVCTL_SLICOT_LIBRARY} LAPACK::LAPACK Boost::headers hevctl_warnings)

# Every test/<unit>_test.cc is the test lti_<unit>_test (nlohmann_json comes with test_support).
foreach(unit polynomial transfer_function tf_parser state_space norms time_response step_info
             frequency loop_analysis reduction octave_reference discretize disk_margin name_tables)
  hevctl_add_test(NAME lti_${unit}_test SOURCES test/${unit}_test.cc LIBS hevctl::lti)
endforeach()
