# The force curve of scenarios/quick.prm against tests/regression/quick_force.csv (about 15 s).
musculus_add_test(test_regression_quick_run
  SOURCES quick_run_test.cc
  LIBS musculus::io
  LABELS regression quick
  PROGRAM)
