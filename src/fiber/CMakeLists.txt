add_library(musculus_fiber STATIC
  analysis.cc
  cable.cc
  fibre.cc
  fibre_group.cc
  fibre_type.cc
  latent_blocks.cc
  parameters.cc
  reference_integrator.cc
  upstroke.cc
)
add_library(musculus::fiber ALIAS musculus_fiber)
musculus_setup_target(musculus_fiber SIMD)
target_link_libraries(musculus_fiber musculus::cell musculus::cellml musculus::io OpenMP::OpenMP_CXX
  nlohmann_json::nlohmann_json
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixband_shared
  SUNDIALS::sunlinsolband_shared SUNDIALS::sunlinsolspgmr_shared)
