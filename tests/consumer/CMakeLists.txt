# SPDX-License-Identifier: GPL-3.0-or-later
# A tiny project that uses an installed hevctl exactly as a user would. Built and run by the
# install_consumer_test of the top-level CMakeLists.txt (run_consumer_test.cmake).
cmake_minimum_required(VERSION 3.25)
project(hevctl_consumer LANGUAGES CXX)

find_package(hevctl 0.1 REQUIRED COMPONENTS core lti plant cli)

add_executable(consumer main.cc)
target_compile_features(consumer PRIVATE cxx_std_20)
target_link_libraries(consumer PRIVATE hevctl::lti hevctl::plant)

enable_testing()
add_test(NAME consumer_margins COMMAND consumer)
add_test(NAME consumer_cli_version COMMAND $<TARGET_FILE:hevctl::hevctl> --version)
set_tests_properties(consumer_cli_version PROPERTIES PASS_REGULAR_EXPRESSION "hevctl ${hevctl_VERSION}")
