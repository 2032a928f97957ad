# SPDX-License-Identifier: GPL-3.0-or-later
# The vocabulary every module shares, header-only and below lti: one name table per enum
# (name_table.h), one number formatter for human-readable text (format.h), and the internal
# scalar root and maximum searches of lti, control and sim (scalar_search.h, over Boost.Math:
# not installed, and each user links Boost::headers privately).
add_library(hevctl_core INTERFACE)
add_library(hevctl::core ALIAS hevctl_core)
target_include_directories(hevctl_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_compile_features(hevctl_core INTERFACE cxx_std_20)

hevctl_add_test(NAME core_name_table_test SOURCES test/name_table_test.cc LIBS hevctl::core)
hevctl_add_test(NAME core_format_test SOURCES test/format_test.cc LIBS hevctl::core)
hevctl_add_test(NAME core_scalar_search_test SOURCES test/scalar_search_test.cc
                LIBS hevctl::core Boost::headers)
