# SPDX-License-Identifier: GPL-3.0-or-later
# Files: atomic writes, figures (gnuplot -> SVG/PNG, CSV data), the HTML report, and every
# command's results as JSON/CSV documents (*_output.h), for the CLI and library users alike.
add_library(hevctl_report atomic_file.cc figures.cc command_figures.cc reproduce_report.cc
  loop_analysis_output.cc
  simulation_output.cc hinf_output.cc montecarlo_output.cc kharitonov_output.cc
  drive_quality_output.cc montecarlo_shard.cc reproduce_output.cc
  discretize_output.cc codegen_output.cc linearize_output.cc cycles_output.cc reduce_output.cc)
add_library(hevctl::report ALIAS hevctl_report)
target_include_directories(hevctl_report PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hevctl_report PUBLIC hevctl::study hevctl::codegen
  nlohmann_json::nlohmann_json
  PRIVATE hevctl_warnings)
hevctl_add_test(NAME report_atomic_file_test SOURCES test/atomic_file_test.cc LIBS hevctl::report)
hevctl_add_test(NAME report_figures_test SOURCES test/figures_test.cc LIBS hevctl::report)
hevctl_add_test(NAME report_command_figures_test SOURCES test/command_figures_test.cc
                LIBS hevctl::report)
hevctl_add_test(NAME report_reproduce_report_test SOURCES test/reproduce_report_test.cc LIBS hevctl::report)
