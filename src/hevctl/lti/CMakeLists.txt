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

hevctl_add_test(NAME lti_polynomial_test SOURCES test/polynomial_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_transfer_function_test SOURCES test/transfer_function_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_tf_parser_test SOURCES test/tf_parser_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_state_space_test SOURCES test/state_space_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_norms_test SOURCES test/norms_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_time_response_test SOURCES test/time_response_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_step_info_test SOURCES test/step_info_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_frequency_test SOURCES test/frequency_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_loop_analysis_test SOURCES test/loop_analysis_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_reduction_test SOURCES test/reduction_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_octave_reference_test SOURCES test/octave_reference_test.cc
                LIBS hevctl::lti nlohmann_json::nlohmann_json)
hevctl_add_test(NAME lti_discretize_test SOURCES test/discretize_test.cc
                LIBS hevctl::lti nlohmann_json::nlohmann_json)
hevctl_add_test(NAME lti_disk_margin_test SOURCES test/disk_margin_test.cc LIBS hevctl::lti)
hevctl_add_test(NAME lti_name_tables_test SOURCES test/name_tables_test.cc LIBS hevctl::lti)
