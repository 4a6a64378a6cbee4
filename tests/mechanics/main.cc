// The mechanics tests run the PETSc/MUMPS solver, which needs MPI (and PETSc) initialized: this
// main replaces gtest_main for them.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
