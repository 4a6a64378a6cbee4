// The main() of test programs that use MPI-based solvers (PETSc/MUMPS in the mechanics): MPI (and
// PETSc) initialized around the tests, in place of gtest_main. Selected by musculus_add_test(...
// MPI).
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
