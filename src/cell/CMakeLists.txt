add_library(musculus_cell STATIC
  cell_model.cc
  cell_model_factory.cc
  fast_scheme.cc
  hodgkin_huxley_1952.cc
  integrators.cc
  rest_state.cc
  shorten_2007.cc
  shorten_2007_model.cc
  tetanic_trains.cc
)
add_library(musculus::cell ALIAS musculus_cell)
musculus_setup_target(musculus_cell SIMD)
target_link_libraries(musculus_cell musculus::io
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
  SUNDIALS::sunlinsoldense_shared)

# The CellML reader and interpreter (its own target, musculus::cellml).
add_subdirectory(cellml)
