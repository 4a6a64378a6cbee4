musculus_add_test(test_recruitment
  SOURCES drive_test.cc fuglevand_test.cc reproducibility_test.cc firing_times_test.cc parameters_test.cc
  LIBS musculus::recruitment
  LABELS unit quick)

musculus_add_test(test_recruitment_statistics
  SOURCES statistics_test.cc
  LIBS musculus::recruitment OpenMP::OpenMP_CXX
  LABELS verification quick)

musculus_add_test(test_firings_command
  SOURCES firings_command_test.cc
  LIBS musculus::recruitment
  LABELS unit quick
  PROGRAM)
