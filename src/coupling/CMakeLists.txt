add_library(musculus_coupling STATIC
  homogenization.cc
  representative_fibres.cc
  smoothness.cc
)
add_library(musculus::coupling ALIAS musculus_coupling)
musculus_setup_target(musculus_coupling)
target_link_libraries(musculus_coupling musculus::io Eigen3::Eigen)
