# SPDX-License-Identifier: GPL-3.0-or-later
# C99 code generation for the designed controllers (hevctl codegen): realizations and their
# coefficient sensitivity, the C writer, the C++ kernels that mirror its arithmetic, and the
# test vectors from the paper's scenario. Above study (it runs the scenario).
# Every .cc here is part of the library; every test/<unit>_test.cc is the test codegen_<unit>_test.
file(GLOB HEVCTL_CODEGEN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hevctl_codegen ${HEVCTL_CODEGEN_SOURCES})
add_library(hevctl::codegen ALIAS hevctl_codegen)
target_include_directories(hevctl_codegen PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hevctl_codegen
  PUBLIC hevctl::study hevctl::control hevctl::lti
  PRIVATE nlohmann_json::nlohmann_json hevctl_warnings)

hevctl_add_module_tests(codegen LIBS hevctl::codegen ${CMAKE_DL_LIBS})
