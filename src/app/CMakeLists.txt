# The subcommands, one file each, as a library so that tests can call them in-process.
add_library(musculus_app STATIC
  all_parameters.cc
  parameter_file_options.cc
  print_parameters.cc
  fiber.cc
  fiber_cv.cc
  motor_units.cc
  cell.cc
  firings.cc
  mechanics.cc
  run.cc
  convert_mesh.cc
)
add_library(musculus::app ALIAS musculus_app)
musculus_setup_target(musculus_app SIMD)
target_link_libraries(musculus_app musculus::io musculus::cell musculus::cellml nlohmann_json::nlohmann_json)
target_link_libraries(musculus_app musculus::anatomy)
target_link_libraries(musculus_app musculus::recruitment)
target_link_libraries(musculus_app musculus::mechanics)
set_source_files_properties(mechanics.cc PROPERTIES COMPILE_DEFINITIONS MUSCULUS_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
set_source_files_properties(firings.cc PROPERTIES COMPILE_DEFINITIONS MUSCULUS_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
set_source_files_properties(fiber_cv.cc PROPERTIES COMPILE_DEFINITIONS MUSCULUS_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
target_link_libraries(musculus_app musculus::fiber)
target_link_libraries(musculus_app musculus::coupling)
set_source_files_properties(run.cc PROPERTIES COMPILE_DEFINITIONS MUSCULUS_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
target_link_libraries(musculus_app CLI11::CLI11)

add_executable(musculus main.cc)
musculus_setup_target(musculus)
target_link_libraries(musculus musculus::app)
set_target_properties(musculus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
set_source_files_properties(motor_units.cc PROPERTIES COMPILE_DEFINITIONS MUSCULUS_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
