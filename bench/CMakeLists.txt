# Google Benchmark programs (Release build); bench/run.sh runs them all and prints the ratios.
find_package(benchmark REQUIRED)

# musculus_add_benchmark(<name> SOURCES ... LIBS ... [SIMD])
function(musculus_add_benchmark name)
  cmake_parse_arguments(ARG "SIMD" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if(ARG_SIMD)
    musculus_setup_target(${name} SIMD)
  else()
    musculus_setup_target(${name})
  endif()
  target_link_libraries(${name} ${ARG_LIBS} benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

musculus_add_benchmark(bench_mechanics SOURCES bench_mechanics.cc LIBS musculus::mechanics musculus::anatomy)
musculus_add_benchmark(bench_cell SOURCES bench_cell.cc LIBS musculus::cell SIMD)
# The cell kernels against the core's peak (issue 15): counted flops, measured peak.
musculus_add_benchmark(bench_cell_roofline SOURCES bench_cell_roofline.cc LIBS musculus::cell SIMD)
musculus_add_benchmark(bench_fiber SOURCES bench_fiber.cc LIBS musculus::fiber SIMD)
# CellML models (issue 16): built-in vs compiled vs interpreted Shorten, read from the shared data.
musculus_add_benchmark(bench_cellml SOURCES bench_cellml.cc LIBS musculus::cellml musculus::cell SIMD)
target_compile_definitions(bench_cellml PRIVATE MUSCULUS_SHARED_DATA="${MUSCULUS_SHARED_DATA}")
