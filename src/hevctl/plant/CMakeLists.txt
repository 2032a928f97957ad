# SPDX-License-Identifier: GPL-3.0-or-later

# data/paper.toml is compiled into the library (a byte array in a generated source), so that
# hevctl is relocatable; the source is regenerated whenever the TOML file or the script changes.
set(HEVCTL_PAPER_TOML "${PROJECT_SOURCE_DIR}/data/paper.toml")
set(hevctl_paper_toml_cc "${CMAKE_CURRENT_BINARY_DIR}/paper_toml_embedded.cc")
add_custom_command(
  OUTPUT "${hevctl_paper_toml_cc}"
  COMMAND "${CMAKE_COMMAND}"
          "-DINPUT=${HEVCTL_PAPER_TOML}"
          "-DOUTPUT=${hevctl_paper_toml_cc}"
          "-DNAMESPACE=hevctl::plant::internal"
          "-DFUNCTION=embedded_paper_toml"
          -P "${PROJECT_SOURCE_DIR}/cmake/embed_data.cmake"
  DEPENDS "${HEVCTL_PAPER_TOML}" "${PROJECT_SOURCE_DIR}/cmake/embed_data.cmake"
  COMMENT "Embedding data/paper.toml"
  VERBATIM)

add_library(hevctl_plant
  paper_data.cc
  parameters.cc
  parameter_sets.cc
  paper_models.cc
  throttle_model.cc
  vehicle_model.cc
  hev_model.cc
  trim.cc
  linearize.cc
  "${hevctl_paper_toml_cc}")
add_library(hevctl::plant ALIAS hevctl_plant)
target_include_directories(hevctl_plant PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hevctl_plant
  PUBLIC hevctl::lti
  PRIVATE tomlplusplus::tomlplusplus hevctl_warnings)

hevctl_add_test(NAME plant_paper_data_test SOURCES test/paper_data_test.cc LIBS hevctl::plant)
hevctl_add_test(NAME plant_parameters_test SOURCES test/parameters_test.cc LIBS hevctl::plant)
hevctl_add_test(NAME plant_paper_models_test SOURCES test/paper_models_test.cc LIBS hevctl::plant)
hevctl_add_test(NAME plant_throttle_model_test SOURCES test/throttle_model_test.cc LIBS hevctl::plant)
hevctl_add_test(NAME plant_vehicle_model_test SOURCES test/vehicle_model_test.cc LIBS hevctl::plant)
hevctl_add_test(NAME plant_trim_test SOURCES test/trim_test.cc LIBS hevctl::plant)
hevctl_add_test(NAME plant_linearize_test SOURCES test/linearize_test.cc LIBS hevctl::plant)
hevctl_add_test(NAME plant_parameter_sets_test SOURCES test/parameter_sets_test.cc LIBS hevctl::plant)
hevctl_add_test(NAME plant_name_tables_test SOURCES test/name_tables_test.cc LIBS hevctl::plant)
