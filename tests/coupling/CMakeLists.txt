musculus_add_test(test_coupling
  SOURCES homogenization_test.cc representative_fibres_test.cc smoothness_test.cc
  LIBS musculus::coupling
  LABELS unit quick)
# The coupled-run tests were written at the end of the first session and not yet run to completion
# (known: a small force drift before the first firing, see issue 7): labelled long until verified.
musculus_add_test(test_coupled_run
  SOURCES coupled_run_test.cc
  LIBS musculus::coupling nlohmann_json::nlohmann_json
  LABELS verification long
  PROGRAM)
musculus_add_test(test_representative_vs_every_fibre
  SOURCES representative_vs_every_fibre_test.cc
  LIBS musculus::coupling
  LABELS verification long
  SIMD MPI)
musculus_add_test(test_coupled_run_ta_mesh
  SOURCES ta_mesh_run_test.cc
  LIBS musculus::io nlohmann_json::nlohmann_json
  LABELS verification long
  PROGRAM)
