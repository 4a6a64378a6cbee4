musculus_add_test(test_coupling
  SOURCES homogenization_test.cc representative_fibres_test.cc smoothness_test.cc
  LIBS musculus::coupling
  LABELS unit quick)
