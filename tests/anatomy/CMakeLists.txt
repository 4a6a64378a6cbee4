musculus_add_test(test_motor_units
  SOURCES motor_units_pool_test.cc
  LIBS musculus::anatomy
  LABELS unit quick)
musculus_add_test(test_motor_units_command
  SOURCES motor_units_command_test.cc
  LIBS musculus::io nlohmann_json::nlohmann_json
  LABELS unit quick)
