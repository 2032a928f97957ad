# SPDX-License-Identifier: GPL-3.0-or-later
# The simulation core: the integrators in ode/ (Dormand-Prince from Boost.Odeint, hevctl's
# Bogacki-Shampine, CVODE BDF, fixed-step RK4; the layer of Drake's systems/analysis: it knows no
# loop or plant), and beside them the loops, reference and road-grade profiles, drive cycles,
# trajectories and metrics. Only this module links SUNDIALS; it links it and Boost privately: its
# headers include neither (ode/cvode.cc and ode/erk.cc are the adapters; Boost.Math's root finder also comes in through the
# internal core/scalar_search.h, in dense_quadrature.h).

# The standard drive cycles' 1-Hz tables (data/cycles/*.csv, see its README.md) are compiled
# into the library, as data/paper.toml is into plant, so that an installed hevctl needs no
# source tree: one generated source per table, std::string_view embedded_cycle_NAME().
set(hevctl_cycle_sources)
foreach(cycle ftp75 udds hwfet us06 wltc3b)
  set(cycle_csv "${PROJECT_SOURCE_DIR}/data/cycles/${cycle}.csv")
  set(cycle_cc "${CMAKE_CURRENT_BINARY_DIR}/cycle_${cycle}_embedded.cc")
  add_custom_command(
    OUTPUT "${cycle_cc}"
    COMMAND "${CMAKE_COMMAND}"
            "-DINPUT=${cycle_csv}"
            "-DOUTPUT=${cycle_cc}"
            "-DNAMESPACE=hevctl::sim::internal"
            "-DFUNCTION=embedded_cycle_${cycle}"
            -P "${PROJECT_SOURCE_DIR}/cmake/embed_data.cmake"
    DEPENDS "${cycle_csv}" "${PROJECT_SOURCE_DIR}/cmake/embed_data.cmake"
    COMMENT "Embedding data/cycles/${cycle}.csv"
    VERBATIM)
  list(APPEND hevctl_cycle_sources "${cycle_cc}")
endforeach()

# Every .cc here and in ode/ is part of the library; every test/<unit>_test.cc and
# ode/test/<unit>_test.cc is the test sim_<unit>_test.
hevctl_add_module(sim DIRS . ode SOURCES ${hevctl_cycle_sources})
target_link_libraries(hevctl_sim
  PUBLIC hevctl::plant hevctl::control
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense
          SUNDIALS::sunmatrixdense Boost::headers hevctl_warnings)

# The internal dense_quadrature.h includes Boost.Math (through core/scalar_search.h).
hevctl_add_module_tests(sim DIRS test ode/test LIBS hevctl::sim hevctl::lti Boost::headers)

# The loops and the integrator at -O3: 3-8 % faster runs than at the preset's -O2 (measured
# with `hevctl simulate --repeat 21`, docs/simulator.md); Odeint's stage algebra itself stays
# scalar (the instruction counts do not change).
set_source_files_properties(ode/erk.cc sampled_loop.cc continuous_loop.cc PROPERTIES COMPILE_OPTIONS "-O3")
