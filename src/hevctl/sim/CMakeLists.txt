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

add_library(hevctl_sim
  cycles.cc
  ${hevctl_cycle_sources}
  ode/ode.cc
  ode/cvode.cc
  ode/rk4.cc
  ode/ode_support.cc
  ode/erk.cc
  exponential_step.cc
  profiles.cc
  trajectory.cc
  metrics.cc
  closed_loop.cc
  loop_support.cc
  sampled_loop.cc
  continuous_loop.cc
  drive_quality.cc)
add_library(hevctl::sim ALIAS hevctl_sim)
target_include_directories(hevctl_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hevctl_sim
  PUBLIC hevctl::plant hevctl::control
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense
          SUNDIALS::sunmatrixdense Boost::headers hevctl_warnings)

hevctl_add_test(NAME sim_ode_test SOURCES ode/test/ode_test.cc LIBS hevctl::sim hevctl::lti)
hevctl_add_test(NAME sim_erk_test SOURCES ode/test/erk_test.cc LIBS hevctl::sim hevctl::lti)
hevctl_add_test(NAME sim_exponential_step_test SOURCES test/exponential_step_test.cc LIBS hevctl::sim)
hevctl_add_test(NAME sim_ode_alloc_test SOURCES test/ode_alloc_test.cc LIBS hevctl::sim)
hevctl_add_test(NAME sim_profiles_test SOURCES test/profiles_test.cc LIBS hevctl::sim)
hevctl_add_test(NAME sim_cycles_test SOURCES test/cycles_test.cc LIBS hevctl::sim)
hevctl_add_test(NAME sim_trajectory_test SOURCES test/trajectory_test.cc LIBS hevctl::sim)
hevctl_add_test(NAME sim_metrics_test SOURCES test/metrics_test.cc LIBS hevctl::sim hevctl::lti)
# The internal dense_quadrature.h directly (it includes Boost.Math through core/scalar_search.h).
hevctl_add_test(NAME sim_dense_quadrature_test SOURCES test/dense_quadrature_test.cc
                LIBS hevctl::sim Boost::headers)
hevctl_add_test(NAME sim_closed_loop_test SOURCES test/closed_loop_test.cc LIBS hevctl::sim)
hevctl_add_test(NAME sim_loop_convergence_test SOURCES test/loop_convergence_test.cc LIBS hevctl::sim)
hevctl_add_test(NAME sim_scipy_reference_test SOURCES test/scipy_reference_test.cc LIBS hevctl::sim nlohmann_json::nlohmann_json)
hevctl_add_test(NAME sim_name_tables_test SOURCES test/name_tables_test.cc LIBS hevctl::sim)
hevctl_add_test(NAME sim_drive_quality_test SOURCES test/drive_quality_test.cc LIBS hevctl::sim)

# The loops and the integrator at -O3: 3-8 % faster runs than at the preset's -O2 (measured
# with `hevctl simulate --repeat 21`, docs/simulator.md); Odeint's stage algebra itself stays
# scalar (the instruction counts do not change).
set_source_files_properties(ode/erk.cc sampled_loop.cc continuous_loop.cc PROPERTIES COMPILE_OPTIONS "-O3")
