# Seeds and random streams (SPEC.md section 3: one seed fixes every random choice): header-only,
# linked by every scale that draws random numbers (anatomy, recruitment).
add_library(musculus_random INTERFACE)
add_library(musculus::random ALIAS musculus_random)
target_include_directories(musculus_random INTERFACE ${CMAKE_SOURCE_DIR}/src)
