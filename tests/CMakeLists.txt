# Tests mirror src/ (STYLE.md). Every test carries a tier label (unit, verification, regression) and a
# speed label (quick, long); `make test` runs everything but 'long', `make test-long` the long ones.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(musculus_test_support INTERFACE)
target_include_directories(musculus_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(musculus_test_support INTERFACE
  MUSCULUS_SHARED_DATA="${MUSCULUS_SHARED_DATA}"
  MUSCULUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  MUSCULUS_PROGRAM="$<TARGET_FILE:musculus>")

# musculus_add_test(<name> SOURCES ... LIBS ... LABELS ... [SIMD] [PROGRAM] [MPI]): a GoogleTest executable
# whose tests ctest discovers one by one, all with the given labels. PROGRAM: the tests run the musculus
# program, so it is built first (only those tests wait for it). MPI: main() initializes MPI and PETSc
# (tests/mpi_main.cc) for tests that call the mechanics solver in-process.
function(musculus_add_test name)
  cmake_parse_arguments(ARG "SIMD;PROGRAM;MPI" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(ARG_MPI)
    add_executable(${name} ${ARG_SOURCES} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/mpi_main.cc)
    set(test_main GTest::gtest)
  else()
    add_executable(${name} ${ARG_SOURCES})
    set(test_main GTest::gtest GTest::gtest_main)
  endif()
  if(ARG_SIMD)
    musculus_setup_target(${name} SIMD)
  else()
    musculus_setup_target(${name})
  endif()
  target_link_libraries(${name} ${ARG_LIBS} musculus_test_support ${test_main})
  if(ARG_PROGRAM)
    add_dependencies(${name} musculus)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  # gtest_discover_tests cannot pass a list of labels; set them on the discovered tests afterwards.
  set(script ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${script}
    "foreach(t IN LISTS ${name}_TESTS)\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${ARG_LABELS}\")\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
endfunction()

add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(anatomy)
add_subdirectory(app)
add_subdirectory(coupling)
add_subdirectory(cell)
add_subdirectory(fiber)
add_subdirectory(mechanics)
add_subdirectory(recruitment)
add_subdirectory(regression)

# tools/run_study.py over several seeds: its tables from a fake study, no simulation (plain Python).
if(Python3_Interpreter_FOUND)
  add_test(NAME tools.run_study COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_study_test.py)
  set_tests_properties(tools.run_study PROPERTIES LABELS "unit;quick" TIMEOUT 120)
endif()
# tools/musculus.py: its parts, and a 20 ms run of scenarios/quick.prm through it (~5 s). It needs numpy, which
# Debian's /usr/bin/python3 has where the first python3 in PATH may not; without numpy those tests skip.
set(musculus_numpy_python ${Python3_EXECUTABLE})
foreach(python IN ITEMS ${Python3_EXECUTABLE} /usr/bin/python3)
  execute_process(COMMAND ${python} -c "import numpy" RESULT_VARIABLE numpy_missing OUTPUT_QUIET ERROR_QUIET)
  if(numpy_missing EQUAL 0)
    set(musculus_numpy_python ${python})
    break()
  endif()
endforeach()
if(musculus_numpy_python)
  add_test(NAME tools.musculus COMMAND ${musculus_numpy_python} ${CMAKE_CURRENT_SOURCE_DIR}/tools/musculus_test.py)
  set_tests_properties(tools.musculus PROPERTIES LABELS "unit;quick" TIMEOUT 120
    ENVIRONMENT "MUSCULUS_BINARY=$<TARGET_FILE:musculus>")
  # tools/fatigue_summary.py: contractions of a drive, and its table and figure of a 65 ms intermittent run (~10 s).
  add_test(NAME tools.fatigue_summary
    COMMAND ${musculus_numpy_python} ${CMAKE_CURRENT_SOURCE_DIR}/tools/fatigue_summary_test.py)
  set_tests_properties(tools.fatigue_summary PROPERTIES LABELS "unit;quick" TIMEOUT 120
    ENVIRONMENT "MUSCULUS_BINARY=$<TARGET_FILE:musculus>")
endif()
