# CellML reader and interpreter (helper "cellml").
musculus_add_test(test_cellml
  SOURCES cellml_reader_test.cc cellml_hh_test.cc
  LIBS musculus::cellml
  LABELS verification quick
  SIMD)

# The built-in cell models against the CellML files (issue 2, verification).
musculus_add_test(test_shorten_vs_cellml
  SOURCES shorten_vs_cellml_test.cc
  LIBS musculus::cellml musculus::cell
  LABELS verification quick
  SIMD)
