musculus_add_test(test_coupling
  SOURCES a2_max_test.cc activation_transfer_test.cc distribution_test.cc homogenization_test.cc parameters_test.cc representative_fibres_test.cc smoothness_test.cc
  LIBS musculus::coupling
  LABELS unit quick)
# The short coupled run of scenarios/quick.prm (about 15 s per run; the binary runs it twice).
musculus_add_test(test_coupled_run
  SOURCES coupled_run_test.cc
  LIBS musculus::coupling nlohmann_json::nlohmann_json
  LABELS verification quick
  PROGRAM)
# Every fibre of an MU against its representative: about 12 s.
musculus_add_test(test_representative_vs_every_fibre
  SOURCES representative_vs_every_fibre_test.cc
  LIBS musculus::coupling
  LABELS verification quick
  SIMD MPI)
musculus_add_test(test_coupled_run_ta_mesh
  SOURCES ta_mesh_run_test.cc
  LIBS musculus::io nlohmann_json::nlohmann_json
  LABELS verification long
  PROGRAM)
# The coupled run on 1, 2 and 3 processes (mpirun), each with 1 and 2 threads: the one-process
# outputs bit for bit, checkpoints per process count, errors on one process (about 80 s).
add_test(NAME test_mpi_run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_run_test.sh $<TARGET_FILE:musculus>
    ${PROJECT_SOURCE_DIR}/scenarios/quick.prm ${CMAKE_CURRENT_BINARY_DIR}/mpi_run)
set_tests_properties(test_mpi_run PROPERTIES LABELS "verification;quick" TIMEOUT 900)
