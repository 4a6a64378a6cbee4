add_library(musculus_coupling STATIC
  activation_transfer.cc
  cable_layout.cc
  collective.cc
  exact_sum.cc
  homogenization.cc
  representative_fibres.cc
  smoothness.cc
  parameters.cc
  a2_max.cc
  coupled_simulation.cc
  coupled_simulation_state.cc
  run_record.cc
  setup.cc
)
add_library(musculus::coupling ALIAS musculus_coupling)
musculus_setup_target(musculus_coupling SIMD)
target_link_libraries(musculus_coupling musculus::io Eigen3::Eigen OpenMP::OpenMP_CXX)
target_link_libraries(musculus_coupling musculus::anatomy musculus::fiber musculus::recruitment musculus::mechanics nlohmann_json::nlohmann_json)
