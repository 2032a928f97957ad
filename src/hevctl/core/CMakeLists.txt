# SPDX-License-Identifier: GPL-3.0-or-later
# The vocabulary every module shares, header-only and below lti: one name table per enum
# (name_table.h) and one number formatter for human-readable text (format.h).
add_library(hevctl_core INTERFACE)
add_library(hevctl::core ALIAS hevctl_core)
target_include_directories(hevctl_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_compile_features(hevctl_core INTERFACE cxx_std_20)

hevctl_add_test(NAME core_name_table_test SOURCES test/name_table_test.cc LIBS hevctl::core)
hevctl_add_test(NAME core_format_test SOURCES test/format_test.cc LIBS hevctl::core)
