# SPDX-License-Identifier: GPL-3.0-or-later
# C99 code generation for the designed controllers (hevctl codegen): realizations and their
# coefficient sensitivity, the C writer, the C++ kernels that mirror its arithmetic, and the
# test vectors from the paper's scenario. Above study (it runs the scenario).
# Every .cc here is part of the library; every test/<unit>_test.cc is the test codegen_<unit>_test.
hevctl_add_module(codegen)
target_link_libraries(hevctl_codegen
  PUBLIC hevctl::study hevctl::control hevctl::lti
  PRIVATE nlohmann_json::nlohmann_json hevctl_warnings)

hevctl_add_module_tests(codegen LIBS hevctl::codegen ${CMAKE_DL_LIBS})
