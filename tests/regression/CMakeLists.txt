# Labelled long until it has been run to completion on a clean build (issue 7).
musculus_add_test(test_regression_quick_run
  SOURCES quick_run_test.cc
  LIBS musculus::io
  LABELS regression long
  PROGRAM)
