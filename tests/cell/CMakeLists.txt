# CellML reader and interpreter (helper "cellml").
musculus_add_test(test_cellml
  SOURCES cellml_reader_test.cc cellml_errors_test.cc cellml_hh_test.cc cellml_import_test.cc
  LIBS musculus::cellml
  LABELS verification quick
  SIMD)

# The built-in cell models against the CellML files (issue 2, verification).
musculus_add_test(test_shorten_vs_cellml
  SOURCES shorten_vs_cellml_test.cc
  LIBS musculus::cellml musculus::cell
  LABELS verification quick
  SIMD)

# The built-in cell models, their integrators and the cell command (helper "cell").
musculus_add_test(test_cell_model
  SOURCES cell_model_test.cc
  LIBS musculus::cell
  LABELS unit quick
  SIMD)
musculus_add_test(test_cell_verification
  SOURCES shorten_twitch_test.cc fast_scheme_test.cc hodgkin_huxley_test.cc steady_state_test.cc
  LIBS musculus::cell
  LABELS verification quick
  SIMD)
musculus_add_test(test_cell_command
  SOURCES cell_command_test.cc
  LIBS musculus::io
  LABELS unit quick
  PROGRAM)

# The fast scheme for any CellML model: affine states, linearization, partition (issue 16).
musculus_add_test(test_cellml_fast
  SOURCES cellml_linearization_test.cc
  LIBS musculus::cellml musculus::cell
  LABELS verification quick
  SIMD)

# Compiled CellML models (issue 16, helper "codegen"): the compiled rhs against the built-in models
# and the interpreter, the cache, the compiler's errors. Compiles each model once per machine (a
# cache in the temporary folder).
musculus_add_test(test_cellml_codegen
  SOURCES cellml_codegen_test.cc
  LIBS musculus::cellml musculus::cell
  LABELS verification quick
  SIMD)

# Repeated tetanic trains on one cell (issue 18, helper "fatigue"): the protocol, its checks, a short
# run's summary; and the check against Shorten et al. 2007 (force decline over repeated trains,
# faster in the fast type, the fast scheme against CVODE over the whole protocol), long.
musculus_add_test(test_cell_trains
  SOURCES tetanic_trains_test.cc
  LIBS musculus::cell
  LABELS unit quick
  SIMD)
musculus_add_test(test_cell_fatigue_long
  SOURCES fatigue_long_test.cc
  LIBS musculus::cell
  LABELS verification long
  SIMD)
