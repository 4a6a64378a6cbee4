musculus_add_test(test_regression_quick_run
  SOURCES quick_run_test.cc
  LIBS musculus::io
  LABELS regression quick)
