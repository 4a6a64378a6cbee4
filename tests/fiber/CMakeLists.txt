musculus_add_test(test_fiber_cable
  SOURCES cable_test.cc
  LIBS musculus::fiber
  LABELS verification quick
  SIMD)
musculus_add_test(test_fiber
  SOURCES fibre_test.cc
  LIBS musculus::fiber
  LABELS unit quick
  SIMD)
