musculus_add_test(test_fiber_cable
  SOURCES cable_test.cc
  LIBS musculus::fiber
  LABELS verification quick
  SIMD)
musculus_add_test(test_fiber
  SOURCES fibre_test.cc rest_state_cache_test.cc
  LIBS musculus::fiber
  LABELS unit quick
  SIMD)
musculus_add_test(test_fiber_shorten
  SOURCES shorten_fibre_test.cc
  LIBS musculus::fiber
  LABELS verification quick
  SIMD)
# The reference path on 513 x 56 unknowns takes several minutes (half an hour on a loaded machine).
musculus_add_test(test_fiber_shorten_long
  SOURCES shorten_fibre_long_test.cc
  LIBS musculus::fiber
  LABELS verification long
  TIMEOUT 3600
  SIMD)
musculus_add_test(test_fiber_cellml
  SOURCES cellml_fibre_test.cc
  LIBS musculus::fiber
  LABELS verification quick
  SIMD)
