# SPDX-License-Identifier: GPL-3.0-or-later
# Robust stability and synthesis: interval polynomials, Kharitonov, the paper's λ-margin,
# parameter boxes, sampling and box searches (generic: a callable maps a parameter vector to a
# system), H-inf synthesis. Links only lti (and SLICOT through it): no plant, no ODE solver.
# Every .cc here is part of the library; every test/<unit>_test.cc is the test robust_<unit>_test.
hevctl_add_module(robust)
find_package(Threads REQUIRED)
# Random123 (Debian librandom123-dev), header-only: Philox4x64-10 for the Monte Carlo samples
# (sampling.cc; no public header includes it).
find_path(HEVCTL_RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
target_include_directories(hevctl_robust SYSTEM PRIVATE ${HEVCTL_RANDOM123_INCLUDE_DIR})
target_link_libraries(hevctl_robust PUBLIC hevctl::lti Threads::Threads
                      PRIVATE ${HEVCTL_SLICOT_LIBRARY} hevctl_warnings)

hevctl_add_module_tests(robust LIBS hevctl::robust hevctl::lti nlohmann_json::nlohmann_json)
