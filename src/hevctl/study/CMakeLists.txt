# SPDX-License-Identifier: GPL-3.0-or-later
# The paper's experiments and the studies beyond it: each a function returning data (rows with
# the paper's value and ours). A study never prints or writes files; report and cli do.
# Every .cc here is part of the library; every test/<unit>_test.cc is the test study_<unit>_test.
hevctl_add_module(study)
target_link_libraries(hevctl_study
  PUBLIC hevctl::robust hevctl::sim hevctl::control hevctl::plant hevctl::lti
  PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus hevctl_warnings)

file(GLOB HEVCTL_STUDY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cc)
foreach(test_source ${HEVCTL_STUDY_TESTS})
  get_filename_component(unit ${test_source} NAME_WE)
  # reproduce_test's tests share one full reproduce run (a static in the test file): run them
  # in one process, or each would compute it again (four runs; 45 s each under ASan).
  set(one_process "")
  if(unit STREQUAL "reproduce_test")
    set(one_process ONE_PROCESS)
  endif()
  hevctl_add_test(NAME study_${unit} SOURCES ${test_source} LIBS hevctl::study ${one_process})
endforeach()
