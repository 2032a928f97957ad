# SPDX-License-Identifier: GPL-3.0-or-later
# Every .cc here is part of the library; every test/<unit>_test.cc is the test lti_<unit>_test.
file(GLOB HEVCTL_LTI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hevctl_lti ${HEVCTL_LTI_SOURCES})
add_library(hevctl::lti ALIAS hevctl_lti)
target_include_directories(hevctl_lti PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hevctl_lti
  PUBLIC hevctl::core Eigen3::Eigen
  PRIVATE ${HEVCTL_SLICOT_LIBRARY} LAPACK::LAPACK Boost::headers hevctl_warnings)

hevctl_add_module_tests(lti LIBS hevctl::lti)
