# SPDX-License-Identifier: GPL-3.0-or-later
# Every .cc here is part of the library; every test/<unit>_test.cc is the test lti_<unit>_test.
hevctl_add_module(lti)
target_link_libraries(hevctl_lti
  PUBLIC hevctl::core Eigen3::Eigen
  PRIVATE ${HEVCTL_SLICOT_LIBRARY} LAPACK::LAPACK Boost::headers hevctl_warnings)

hevctl_add_module_tests(lti LIBS hevctl::lti)
