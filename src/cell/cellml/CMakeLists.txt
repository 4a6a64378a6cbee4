# The CellML 1.0/1.1 reader (libxml2), its model description and interpreter, and the CellModel adapter.
add_library(musculus_cellml STATIC
  cellml_cell_model.cc
  interpreter.cc
  model_description.cc
  reader.cc
  reader_math.cc
  units.cc
)
add_library(musculus::cellml ALIAS musculus_cellml)
musculus_setup_target(musculus_cellml SIMD)
target_link_libraries(musculus_cellml musculus::cell musculus::io LibXml2::LibXml2)
