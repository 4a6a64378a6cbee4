musculus_add_test(test_motor_units
  SOURCES motor_units_pool_test.cc
  LIBS musculus::anatomy
  LABELS unit quick)
