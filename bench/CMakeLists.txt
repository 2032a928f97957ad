# SPDX-License-Identifier: GPL-3.0-or-later
# Google Benchmark programs. Benchmarks are not tests: run them by hand, e.g.
#   cmake --preset release && cmake --build --preset release -j2 --target hevctl_lti_bench
#   build-release/bin/hevctl_lti_bench
# hevctl_add_bench(NAME LIBS ... [SOURCES ...]): bin/hevctl_NAME_bench from NAME_bench.cc (and
# SOURCES), linked with LIBS and Google Benchmark's main.
# The benchmarks are not part of `all` (CI's test stage does not spend ~35 s of compilation on
# programs it never runs; clang-tidy still checks their sources from compile_commands.json):
# build one by its target, or all of them with `--target benchmarks`.
if(NOT TARGET benchmarks)
  add_custom_target(benchmarks)
endif()
function(hevctl_add_bench name)
  cmake_parse_arguments(B "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(hevctl_${name}_bench EXCLUDE_FROM_ALL ${name}_bench.cc ${B_SOURCES})
  add_dependencies(benchmarks hevctl_${name}_bench)
  target_link_libraries(hevctl_${name}_bench
    PRIVATE ${B_LIBS} benchmark::benchmark_main hevctl_warnings)
endfunction()

hevctl_add_bench(lti LIBS hevctl::lti)

# The sim core's integrators (CVODE BDF, RK4, Dormand-Prince and Bogacki-Shampine) on a
# 5-state stiff test system, 20 s at 1 ms, and the same pairs from SUNDIALS ARKODE (measured to
# choose between Boost.Odeint and ARKODE; docs/simulator.md).
if(TARGET hevctl_sim)
  find_package(SUNDIALS 6 QUIET COMPONENTS arkode nvecserial)
  hevctl_add_bench(sim LIBS hevctl::sim hevctl::lti SUNDIALS::arkode SUNDIALS::nvecserial)
endif()

# The nonlinear closed loop of the paper's scenario (issue 3's performance figure).
if(TARGET hevctl_sim)
  hevctl_add_bench(closed_loop LIBS hevctl::sim)
endif()

# The LTI Monte Carlo of the P loop: 10,000 samples of Table 1's box, margins + step info each
# (the Monte Carlo issue's performance figure; docs/montecarlo.md).
if(TARGET hevctl_study)
  hevctl_add_bench(montecarlo LIBS hevctl::study)
endif()

# Kharitonov analysis, the λ-margin, the robust gain and the 16-plant test (robust module).
hevctl_add_bench(robust LIBS hevctl::robust)

# The paper's H-infinity synthesis (hinfopt, tol 0.01; mixsyn bisection, tol 1e-3 and 1e-4) and
# its certificate, against Octave's mixsyn (92 ms; docs/hinf.md).
hevctl_add_bench(hinf LIBS hevctl::robust hevctl::plant)

# The self-tuning fuzzy PID: a 20-s paper run against the PID's (issue 6: at most 4x), with the
# surface from the precomputed table and from fuzzylite's engine, and the per-sample costs of
# the fuzzy evaluation and of one controller update (docs/fuzzy_pid.md).
if(TARGET hevctl_sim)
  hevctl_add_bench(fuzzy LIBS hevctl::sim hevctl::control)
endif()

# The sliding-mode MRAS: a 20-s paper run (RM-1, RM-2) beside the PID's, and one controller
# update (docs/sm_mras.md).
if(TARGET hevctl_study)
  hevctl_add_bench(mras LIBS hevctl::study)
endif()

# One sample of the eq (56) controller at 1 kHz: control::LtiController::update (Eigen) against
# the generated C itself, written at build time by `hevctl codegen` (double and float, the
# state space it chooses and the modal form) and compiled here as C99.
if(TARGET hevctl_codegen)
  set(hevctl_bench_generated "${CMAKE_CURRENT_BINARY_DIR}/generated")
  set(hevctl_bench_generated_sources "")
  foreach(variant "hinf_double;double;state-space" "hinf_float;float;state-space"
                  "hinf_modal_float;float;modal")
    list(GET variant 0 name)
    list(GET variant 1 precision)
    list(GET variant 2 realization)
    add_custom_command(
      OUTPUT "${hevctl_bench_generated}/bench_${name}.c" "${hevctl_bench_generated}/bench_${name}.h"
      COMMAND "${CMAKE_COMMAND}" -E rm -rf "${hevctl_bench_generated}/${name}"
      COMMAND hevctl codegen --controller paper:C_hinf --sample-period 1e-3
              --precision ${precision} --realization ${realization} --name bench_${name}
              --out "${hevctl_bench_generated}/${name}"
      COMMAND "${CMAKE_COMMAND}" -E copy "${hevctl_bench_generated}/${name}/bench_${name}.c"
              "${hevctl_bench_generated}/${name}/bench_${name}.h" "${hevctl_bench_generated}"
      DEPENDS hevctl
      COMMENT "hevctl codegen: bench_${name}"
      VERBATIM)
    list(APPEND hevctl_bench_generated_sources "${hevctl_bench_generated}/bench_${name}.c")
  endforeach()
  # The generated C is part of `all` though the benchmark is not: clang-tidy checks
  # codegen_bench.cc against the header it includes (three codegen runs, well under a second).
  set(hevctl_bench_generated_headers ${hevctl_bench_generated_sources})
  list(TRANSFORM hevctl_bench_generated_headers REPLACE "\\.c$" ".h")
  add_custom_target(hevctl_bench_generated_c ALL
                    DEPENDS ${hevctl_bench_generated_sources} ${hevctl_bench_generated_headers})
  hevctl_add_bench(codegen LIBS hevctl::control hevctl::plant
                   SOURCES ${hevctl_bench_generated_sources})
  set_source_files_properties(${hevctl_bench_generated_sources} PROPERTIES
    COMPILE_OPTIONS "-std=c99;-O2")
  target_include_directories(hevctl_codegen_bench PRIVATE "${hevctl_bench_generated}")
endif()

# The C++ side of the Python module's cost: stability_margins on G_N * 1e-4 and an in-process
# simulate of the paper's scenario, which tools/python_bench.py times through the binding.
if(TARGET hevctl_report)
  hevctl_add_bench(python LIBS hevctl::report hevctl::study)
endif()
