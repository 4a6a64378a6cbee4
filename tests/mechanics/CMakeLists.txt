musculus_add_test(test_mechanics
  SOURCES material_test.cc material_ad_test.cc parameters_test.cc solver_test.cc
    force_transmission_test.cc
  LIBS musculus::mechanics
  LABELS verification quick
  MPI)
# No MPI in this test program (gtest_main): an MPI singleton's environment would break the nested mpirun.
musculus_add_test(test_mechanics_command
  SOURCES command_test.cc
  LIBS musculus::mechanics
  LABELS regression quick
  PROGRAM)
# About 10 s since the load steps grow again after easy ones (was 10 min).
musculus_add_test(test_mechanics_convergence
  SOURCES convergence_test.cc
  LIBS musculus::mechanics
  LABELS verification quick
  MPI)
# The tendon force of the template and the shipped TA at full activation (about 40 s).
musculus_add_test(test_mechanics_muscle_force
  SOURCES muscle_force_test.cc
  LIBS musculus::mechanics musculus::anatomy
  LABELS verification quick
  MPI)
