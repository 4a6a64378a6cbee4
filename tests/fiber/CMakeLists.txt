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
musculus_add_test(test_fiber_shorten
  SOURCES shorten_fibre_test.cc
  LIBS musculus::fiber
  LABELS verification quick
  SIMD)
musculus_add_test(test_fiber_shorten_long
  SOURCES shorten_fibre_long_test.cc
  LIBS musculus::fiber
  LABELS verification long
  SIMD)
