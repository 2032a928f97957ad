# SPDX-License-Identifier: GPL-3.0-or-later
# hevctl_test_support: what the tests of every module share (cf. Drake's
# systems/analysis/test_utilities): the source-tree paths and the reference-JSON loader, the
# golden-text comparison of the CLI tests, readable parameterized-test names, scratch
# directories and file reads, platform-independent random numbers, the JSON systems a command
# prints read back, reference decompositions (linear_algebra.h), the CLI tests' bad-input rows, and GoogleMock for its matchers (HasSubstr,
# ThrowsMessage). hevctl_add_test links it into every test; it is
# neither installed nor exported.
add_library(hevctl_test_support STATIC source_tree.cc golden.cc test_name.cc files.cc json_systems.cc
  linear_algebra.cc)
target_include_directories(hevctl_test_support PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevctl_test_support
  PUBLIC GTest::gmock GTest::gtest nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE hevctl_warnings)
# The fallback of source_dir() when HEVCTL_SOURCE_DIR is unset (a test binary run by hand).
target_compile_definitions(hevctl_test_support PRIVATE
  HEVCTL_TEST_SUPPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(hevctl_test_support PRIVATE ${HEVCTL_TEST_OPTIMIZATION})
# The reference decompositions are the tests' heaviest templates: optimized whatever
# HEVCTL_TEST_OPTIMIZATION says (a source's options come after its target's).
set_source_files_properties(linear_algebra.cc PROPERTIES COMPILE_OPTIONS -O1)

hevctl_add_test(NAME test_support_test SOURCES test/test_support_test.cc)
