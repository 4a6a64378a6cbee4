add_library(musculus_cell STATIC
  cell_model.cc
)
add_library(musculus::cell ALIAS musculus_cell)
musculus_setup_target(musculus_cell SIMD)
target_link_libraries(musculus_cell musculus::io)

# The CellML reader and interpreter (its own target, musculus::cellml).
add_subdirectory(cellml)
