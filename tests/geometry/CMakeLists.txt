musculus_add_test(test_geometry
  SOURCES triquadratic_test.cc
  LIBS musculus::geometry
  LABELS unit quick)
