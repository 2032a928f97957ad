# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(hevctl VERSION 0.1.0 LANGUAGES C CXX Fortran
        DESCRIPTION "Robust and adaptive speed control of a hybrid electric vehicle")

option(HEVCTL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HEVCTL_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(HEVCTL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(HEVCTL_TEST_OPTIMIZATION "" CACHE STRING
    "Extra compile options of the test executables only, after CMAKE_CXX_FLAGS (e.g. -O0)")
option(HEVCTL_UNITY_BUILD
       "Compile each library's sources in unity batches (ON in the asan and tidy presets)" OFF)
set(HEVCTL_UNITY_BUILD_BATCH_SIZE 0 CACHE STRING
    "Sources per unity batch with HEVCTL_UNITY_BUILD (0: one batch per library)")
option(HEVCTL_TEST_INSTALL
       "Add a test that installs hevctl into a temporary prefix and builds tests/consumer against it" ON)

# The Python module `hevctl` (src/hevctl/python/, docs/python.md) needs pybind11 and the
# interpreter it is for: Debian's /usr/bin/python3 by default (its python3-numpy and
# python3-pytest), not whatever python3 comes first on PATH. HEVCTL_BUILD_PYTHON is ON by
# default when both are found.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the hevctl module")
endif()
find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND)
  set(hevctl_python_default ON)
else()
  set(hevctl_python_default OFF)
endif()
option(HEVCTL_BUILD_PYTHON "Build the Python module hevctl (pybind11)" ${hevctl_python_default})
if(HEVCTL_BUILD_PYTHON AND NOT (Python_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "HEVCTL_BUILD_PYTHON is ON but Python 3 (Interpreter, Development.Module) "
                      "or pybind11 was not found (Debian: python3-dev pybind11-dev)")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable (hevctl, the tests, the benchmarks) lands in build/bin/.
if(NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endif()
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(LAPACK REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_library(HEVCTL_SLICOT_LIBRARY NAMES slicot REQUIRED)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
# Boost's header-only parts (Debian libboost-dev, libboost-math-dev): Odeint's Runge-Kutta pairs
# in sim/ode/erk.cc, and Boost.Math's TOMS 748 root finder and Brent minimizer behind
# core/scalar_search.h (lti, control and sim link Boost::headers privately).
find_package(Boost 1.74 REQUIRED)
# fuzzylite (Debian libfuzzylite-dev) ships a pkg-config module, no CMake package.
find_package(PkgConfig REQUIRED)
pkg_check_modules(fuzzylite REQUIRED IMPORTED_TARGET fuzzylite)

# The linker: LLVM's lld where the compiler driver accepts it (Debian lld, which
# tools/setup-deps.sh installs), else the system's default (GNU ld). A clean build links about
# 120 executables with static libraries and line tables; lld takes a third of GNU ld's time for
# the g++ test executables (0.24 s against 0.80 s for cli_simulate_test) and a quarter for the
# clang ASan ones (0.55 s against 1.9 s, 47 MB each). HEVCTL_LINKER=default keeps the driver's.
set(HEVCTL_LINKER "auto" CACHE STRING "Linker for every target: auto (lld if usable) | lld | default")
set_property(CACHE HEVCTL_LINKER PROPERTY STRINGS auto lld default)
if(HEVCTL_LINKER STREQUAL "auto" OR HEVCTL_LINKER STREQUAL "lld")
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=lld" HEVCTL_HAVE_LLD)
  if(HEVCTL_HAVE_LLD)
    add_link_options("-fuse-ld=lld")
  elseif(HEVCTL_LINKER STREQUAL "lld")
    message(FATAL_ERROR "HEVCTL_LINKER=lld but ${CMAKE_CXX_COMPILER} does not link with "
                        "-fuse-ld=lld (Debian: lld)")
  endif()
elseif(NOT HEVCTL_LINKER STREQUAL "default")
  message(FATAL_ERROR "HEVCTL_LINKER is '${HEVCTL_LINKER}'; it is auto, lld or default")
endif()

add_library(hevctl_warnings INTERFACE)
target_compile_options(hevctl_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<BOOL:${HEVCTL_WARNINGS_AS_ERRORS}>>:-Werror>)

if(HEVCTL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One precompiled header for every test executable (REUSE_FROM in hevctl_add_test): the
  # heavy headers nearly every test parses, GoogleTest and Eigen (through the lti headers),
  # and nlohmann/json. It saves about 3 s of compilation per test file with g++ and 2.5 s with
  # clang++. -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON builds without it (then each test must
  # still include what it uses, which the tests do: the PCH only adds, never replaces, them).
  add_library(hevctl_test_pch OBJECT "${PROJECT_SOURCE_DIR}/cmake/test_pch.cc")
  target_link_libraries(hevctl_test_pch PRIVATE GTest::gmock GTest::gtest Eigen3::Eigen
                        nlohmann_json::nlohmann_json hevctl_warnings)
  target_compile_options(hevctl_test_pch PRIVATE ${HEVCTL_TEST_OPTIMIZATION})
  target_precompile_headers(hevctl_test_pch PRIVATE
    <gmock/gmock.h> <gtest/gtest.h> <Eigen/Dense> <nlohmann/json.hpp>
    <algorithm> <cmath> <complex> <limits> <sstream> <stdexcept> <string> <vector>)
endif()

# hevctl_add_test(NAME name SOURCES a.cc ... LIBS target ...)
# ONE_PROCESS: one ctest entry for the whole executable instead of one per test (for suites
# whose tests share an expensive fixture computed once per process, e.g. a full reproduce run).
# LABEL label FILTER pattern: the tests that the GoogleTest filter pattern (e.g. Suite.Name*)
# selects get the ctest label, which `ctest -L label` runs and `ctest -LE label` leaves out.
function(hevctl_add_test)
  cmake_parse_arguments(T "ONE_PROCESS" "NAME;LABEL;FILTER" "SOURCES;LIBS" ${ARGN})
  if(NOT HEVCTL_BUILD_TESTS)
    return()
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} hevctl_test_support GTest::gtest_main
                        hevctl_warnings)
  # The same options as hevctl_test_pch: a PCH is only valid for the flags it was built with.
  target_compile_options(${T_NAME} PRIVATE ${HEVCTL_TEST_OPTIMIZATION})
  target_precompile_headers(${T_NAME} REUSE_FROM hevctl_test_pch)
  if(T_ONE_PROCESS)
    add_test(NAME ${T_NAME} COMMAND ${T_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "HEVCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  elseif(T_LABEL)
    gtest_discover_tests(${T_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         TEST_FILTER "-${T_FILTER}"
                         PROPERTIES ENVIRONMENT "HEVCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    # COST: the labelled tests are the suite's longest; ctest -j starts the costliest first,
    # so they do not run alone at the end.
    gtest_discover_tests(${T_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         TEST_FILTER "${T_FILTER}"
                         PROPERTIES ENVIRONMENT "HEVCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                                    LABELS ${T_LABEL} COST 1000)
  else()
    gtest_discover_tests(${T_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         PROPERTIES ENVIRONMENT "HEVCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

# hevctl_add_module(MODULE [DIRS dir...] [SOURCES file...]): the library hevctl_MODULE (alias
# hevctl::MODULE) of every .cc in DIRS (relative to the calling CMakeLists.txt; default the
# directory itself) and SOURCES, its headers found as "hevctl/MODULE/..." from the build tree and
# the install prefix.
function(hevctl_add_module module)
  cmake_parse_arguments(M "" "" "DIRS;SOURCES" ${ARGN})
  if(NOT M_DIRS)
    set(M_DIRS .)
  endif()
  set(patterns "")
  foreach(dir ${M_DIRS})
    if(dir STREQUAL ".")
      list(APPEND patterns "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
    else()
      list(APPEND patterns "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc")
    endif()
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${patterns})
  add_library(hevctl_${module} ${sources} ${M_SOURCES})
  add_library(hevctl::${module} ALIAS hevctl_${module})
  target_include_directories(hevctl_${module} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
endfunction()

# hevctl_add_module_tests(MODULE [DIRS dir...] LIBS lib...): every DIR/<unit>_test.cc (DIRS
# relative to the calling CMakeLists.txt; default test) is the test MODULE_<unit>_test.
function(hevctl_add_module_tests module)
  cmake_parse_arguments(M "" "" "DIRS;LIBS" ${ARGN})
  if(NOT M_DIRS)
    set(M_DIRS test)
  endif()
  set(patterns "")
  foreach(dir ${M_DIRS})
    list(APPEND patterns "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc")
  endforeach()
  file(GLOB tests CONFIGURE_DEPENDS ${patterns})
  foreach(test_source ${tests})
    get_filename_component(unit ${test_source} NAME_WE)
    hevctl_add_test(NAME ${module}_${unit} SOURCES ${test_source} LIBS ${M_LIBS})
  endforeach()
endfunction()

# What the tests share (source-tree paths, the reference-JSON loader, golden text, test names,
# gmock), linked into every test by hevctl_add_test.
if(HEVCTL_BUILD_TESTS)
  add_subdirectory(src/hevctl/test_support)
endif()
add_subdirectory(src/hevctl/core)
add_subdirectory(src/hevctl/lti)
add_subdirectory(src/hevctl/robust)
add_subdirectory(src/hevctl/plant)
add_subdirectory(src/hevctl/control)
add_subdirectory(src/hevctl/sim)
add_subdirectory(src/hevctl/study)
add_subdirectory(src/hevctl/codegen)
add_subdirectory(src/hevctl/report)
add_subdirectory(src/hevctl/cli)
if(HEVCTL_BUILD_PYTHON)
  add_subdirectory(src/hevctl/python)
endif()

if(HEVCTL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# ---- Install and export -------------------------------------------------------------------
# find_package(hevctl) gives one imported library per module (hevctl::core, hevctl::lti,
# hevctl::plant, ..., every module below that this tree defines; core is header-only) and the
# executable hevctl::hevctl. The libraries are static archives unless BUILD_SHARED_LIBS is ON;
# a static archive's private dependencies (SLICOT, LAPACK, toml++, SUNDIALS, fuzzylite) become
# link dependencies of the consumer, which cmake/hevctlConfig.cmake.in finds again.
set(HEVCTL_EXPORTED_MODULES "")
foreach(module core lti robust plant control sim study codegen report)
  if(TARGET hevctl_${module})
    set_target_properties(hevctl_${module} PROPERTIES EXPORT_NAME ${module})
    list(APPEND HEVCTL_EXPORTED_MODULES ${module})
  endif()
endforeach()
list(TRANSFORM HEVCTL_EXPORTED_MODULES PREPEND hevctl_ OUTPUT_VARIABLE hevctl_exported_libraries)
# hevctl_warnings carries only build-time compile options; a static archive still names it as
# a link-only dependency, so it must be in the export set (it adds nothing to a consumer).
set_target_properties(hevctl_warnings PROPERTIES EXPORT_NAME internal_warnings)
install(TARGETS ${hevctl_exported_libraries} hevctl_warnings hevctl
  EXPORT hevctlTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Public headers of the library modules; tests, the CLI's own headers and the internal SLICOT
# declarations are not installed.
install(DIRECTORY src/hevctl/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hevctl
  FILES_MATCHING PATTERN "*.h"
  PATTERN "test" EXCLUDE
  PATTERN "test_support" EXCLUDE
  PATTERN "cli" EXCLUDE
  PATTERN "slicot.h" EXCLUDE
  PATTERN "scalar_search.h" EXCLUDE
  PATTERN "dense_quadrature.h" EXCLUDE)
set(HEVCTL_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/hevctl)
install(EXPORT hevctlTargets NAMESPACE hevctl:: DESTINATION ${HEVCTL_INSTALL_CMAKEDIR})
include(CMakePackageConfigHelpers)
if(BUILD_SHARED_LIBS)
  set(HEVCTL_LIBRARY_KIND shared)
  set(BUILD_SHARED_LIBS_BOOL TRUE)
else()
  set(HEVCTL_LIBRARY_KIND static)
  set(BUILD_SHARED_LIBS_BOOL FALSE)
endif()
configure_package_config_file(cmake/hevctlConfig.cmake.in
  "${PROJECT_BINARY_DIR}/hevctlConfig.cmake"
  INSTALL_DESTINATION ${HEVCTL_INSTALL_CMAKEDIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/hevctlConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/hevctlConfig.cmake" "${PROJECT_BINARY_DIR}/hevctlConfigVersion.cmake"
  DESTINATION ${HEVCTL_INSTALL_CMAKEDIR})
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The consumer test: install into a prefix inside the build tree, then configure, build and
# run tests/consumer against it with find_package(hevctl), as a user would; then run the
# installed program from a copy outside the tree, with the source tree hidden (HIDE_DIR).
if(HEVCTL_BUILD_TESTS AND HEVCTL_TEST_INSTALL)
  add_test(NAME install_consumer_test
    COMMAND "${CMAKE_COMMAND}"
            "-DHEVCTL_BINARY_DIR=${PROJECT_BINARY_DIR}"
            "-DCONSUMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/consumer"
            "-DWORK_DIR=${PROJECT_BINARY_DIR}/install-test"
            "-DCONFIG=$<CONFIG>"
            "-DGENERATOR=${CMAKE_GENERATOR}"
            "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
            "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
            "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
            "-DHIDE_DIR=${PROJECT_SOURCE_DIR}"
            -P "${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer_test.cmake")
  set_tests_properties(install_consumer_test PROPERTIES LABELS install TIMEOUT 600)
endif()

# ---- Unity builds (HEVCTL_UNITY_BUILD) ----------------------------------------------------
# Each library (test_support too) compiles as one translation unit, or as batches of
# HEVCTL_UNITY_BUILD_BATCH_SIZE sources, so the Eigen, CLI11 and nlohmann/json code its sources
# share is parsed, instantiated and optimised once instead of once per source: half the CPU time
# of the libraries, or less, with clang -O1 (ASan) and with g++ -O2. ON in the asan preset, and
# in the tidy preset, whose batches tools/run-clang-tidy.sh -u checks one translation unit each.
# OFF in the default preset, which so still compiles every source on its own (each must include
# what it uses), rebuilds only the file edited and lists the real sources in its
# compile_commands.json. The tests and the executables stay one source per translation unit.
# In one library, helpers in the sources' anonymous namespaces must have distinct names.
# Generated sources (embedded data) stay out of the batches: the tidy preset is never built.
set(hevctl_unity_targets ${hevctl_exported_libraries} hevctl_cli_lib)
if(TARGET hevctl_test_support)
  list(APPEND hevctl_unity_targets hevctl_test_support)
endif()
foreach(target IN LISTS hevctl_unity_targets)
  get_target_property(target_type ${target} TYPE)
  if(target_type STREQUAL "INTERFACE_LIBRARY")
    continue()
  endif()
  # The Python extension (HEVCTL_BUILD_PYTHON) is a shared object: the static libraries it
  # links are compiled position-independent (the executables keep the compiler's default).
  if(HEVCTL_BUILD_PYTHON)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  set_target_properties(${target} PROPERTIES
    UNITY_BUILD ${HEVCTL_UNITY_BUILD}
    UNITY_BUILD_BATCH_SIZE ${HEVCTL_UNITY_BUILD_BATCH_SIZE}
    # The batch file includes the .cc files on purpose.
    UNITY_BUILD_CODE_BEFORE_INCLUDE "// NOLINTNEXTLINE(bugprone-suspicious-include)")
  get_target_property(target_sources ${target} SOURCES)
  foreach(source IN LISTS target_sources)
    get_source_file_property(generated "${source}" TARGET_DIRECTORY ${target} GENERATED)
    if(generated)
      set_source_files_properties("${source}" TARGET_DIRECTORY ${target}
                                  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    endif()
  endforeach()
endforeach()
