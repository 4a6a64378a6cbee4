# CellML reader and interpreter (helper "cellml").
musculus_add_test(test_cellml
  SOURCES cellml_reader_test.cc cellml_hh_test.cc
  LIBS musculus::cellml
  LABELS verification quick
  SIMD)
