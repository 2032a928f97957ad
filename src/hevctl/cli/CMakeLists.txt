# SPDX-License-Identifier: GPL-3.0-or-later
add_library(hevctl_cli_lib STATIC exit_codes.cc scenario_options.cc figure_options.cc
  common_options.cc analyze.cc
  simulate.cc linearize.cc
  cycles.cc
  kharitonov.cc montecarlo.cc montecarlo_run.cc montecarlo_worst_case.cc merge.cc campaign.cc
  reduce.cc hinf.cc discretize.cc codegen.cc reproduce.cc
  drive_quality.cc)
target_include_directories(hevctl_cli_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevctl_cli_lib
  PUBLIC hevctl::lti hevctl::robust hevctl::study hevctl::codegen hevctl::plant hevctl::control hevctl::sim hevctl::report CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus hevctl_warnings)

# The version for results.json and --version alike.
target_compile_definitions(hevctl_cli_lib PRIVATE HEVCTL_VERSION="${PROJECT_VERSION}")

add_executable(hevctl main.cc)
target_compile_definitions(hevctl PRIVATE HEVCTL_VERSION="${PROJECT_VERSION}")
target_link_libraries(hevctl PRIVATE hevctl_cli_lib hevctl_warnings)

# Every test/<name>_test.cc is the test cli_<name>_test, run against the built binary.
file(GLOB HEVCTL_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cc)
foreach(test_source ${HEVCTL_CLI_TESTS})
  get_filename_component(cli_test ${test_source} NAME_WE)
  string(REGEX REPLACE "_test$" "" cli_test ${cli_test})
  # The full `hevctl reproduce`, run twice and rendered in headless Chromium, has the label
  # full_reproduce: the asan stage of .ci/run leaves it out (.ci/run says why).
  # The campaign engines (GNU parallel, a single-node Slurm; 26 s, mostly the scheduler's
  # waits) have the label engines, which the asan stage leaves out too: under ASan the same
  # shard and merge code runs in the Campaign.* tests.
  set(label "")
  if(cli_test STREQUAL "reproduce")
    set(label LABEL full_reproduce FILTER "CliReproduce.FullRun*")
  elseif(cli_test STREQUAL "campaign")
    set(label LABEL engines FILTER "CampaignEngine.*")
  elseif(cli_test STREQUAL "figures")
    # Every drawing command's figures through gnuplot and headless Chromium (label figures):
    # rendering, not memory; under ASan report_command_figures_test builds the same figures.
    set(label LABEL figures FILTER "CliFigures.*")
  endif()
  hevctl_add_test(NAME cli_${cli_test}_test SOURCES test/${cli_test}_test.cc LIBS hevctl_cli_lib
                  ${label})
  if(HEVCTL_BUILD_TESTS)
    target_compile_definitions(cli_${cli_test}_test PRIVATE HEVCTL_BINARY="$<TARGET_FILE:hevctl>")
    add_dependencies(cli_${cli_test}_test hevctl)
  endif()
endforeach()

# A library for LD_PRELOAD whose constructor starts a thread before main with signals
# unblocked, as OpenBLAS does: the interrupt tests run hevctl with it
# (test/early_thread_preload.cc).
if(HEVCTL_BUILD_TESTS)
  find_package(Threads REQUIRED)
  add_library(hevctl_early_thread_preload MODULE test/early_thread_preload.cc)
  target_link_libraries(hevctl_early_thread_preload PRIVATE Threads::Threads)
  # Uninstrumented under the asan preset too: preloaded into any hevctl, it needs no runtime.
  target_compile_options(hevctl_early_thread_preload PRIVATE -fno-sanitize=all)
  target_compile_definitions(cli_interrupt_test PRIVATE
    HEVCTL_EARLY_THREAD_PRELOAD="$<TARGET_FILE:hevctl_early_thread_preload>")
  add_dependencies(cli_interrupt_test hevctl_early_thread_preload)
endif()
