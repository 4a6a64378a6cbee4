musculus_add_test(test_motor_units
  SOURCES motor_units_pool_test.cc
  LIBS musculus::anatomy
  LABELS unit quick)

musculus_add_test(test_anatomy_mesh
  SOURCES ta_mesh_test.cc
  LIBS musculus::anatomy
  LABELS verification quick)
musculus_add_test(test_motor_units_command
  SOURCES motor_units_command_test.cc
  LIBS musculus::io nlohmann_json::nlohmann_json
  LABELS unit quick
  PROGRAM)

musculus_add_test(test_anatomy_exgrid
  SOURCES exgrid_test.cc given_motor_units_test.cc
  LIBS musculus::anatomy
  LABELS verification quick)

musculus_add_test(test_anatomy_embedding
  SOURCES embedding_test.cc
  LIBS musculus::anatomy
  LABELS verification quick)

musculus_add_test(test_anatomy_embedding_long
  SOURCES embedding_long_test.cc
  LIBS musculus::anatomy
  LABELS verification long)

musculus_add_test(test_anatomy_unit
  SOURCES template_test.cc mesh_readers_test.cc anatomy_output_test.cc parameters_test.cc
  LIBS musculus::anatomy
  LABELS unit quick)

musculus_add_test(test_anatomy_force_path
  SOURCES force_path_test.cc
  LIBS musculus::anatomy
  LABELS verification quick)

musculus_add_test(test_anatomy_convert_mesh
  SOURCES convert_mesh_test.cc
  LIBS musculus::anatomy musculus::io
  LABELS verification quick
  PROGRAM)
