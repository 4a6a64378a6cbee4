# The command line as a user meets it: exit status of every subcommand, the signals that stop a run.
musculus_add_test(test_command_line
  SOURCES command_line_test.cc
  LIBS musculus::io nlohmann_json::nlohmann_json
  LABELS unit quick
  PROGRAM)
