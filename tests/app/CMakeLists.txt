# The command line as a user meets it: exit status of every subcommand, the signals that stop a run.
musculus_add_test(test_command_line
  SOURCES command_line_test.cc
  LIBS musculus::io nlohmann_json::nlohmann_json
  LABELS unit quick
  PROGRAM)

# The one rule for relative paths, per subcommand run from another folder; bad input and its
# messages; the fibre.vts active scalar.
musculus_add_test(test_paths_and_bad_input
  SOURCES relative_paths_test.cc bad_input_test.cc cellml_bad_input_test.cc fibre_vts_test.cc
  LIBS musculus::app
  LABELS unit quick
  PROGRAM)

# `musculus --version` and the provenance that every summary.json records.
musculus_add_test(test_provenance
  SOURCES provenance_test.cc
  LIBS musculus::app nlohmann_json::nlohmann_json
  LABELS unit quick
  PROGRAM)

# cmake --install into a temporary prefix; the installed program runs scenarios/quick.prm from
# another folder and finds its scripts and data beside itself (~20 s).
add_test(NAME app.install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR})
set_tests_properties(app.install PROPERTIES LABELS "unit;quick" TIMEOUT 300)
