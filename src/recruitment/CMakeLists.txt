add_library(musculus_recruitment STATIC
  drive.cc
  firing_times.cc
  fuglevand.cc
  parameters.cc
  statistics.cc
)
add_library(musculus::recruitment ALIAS musculus_recruitment)
musculus_setup_target(musculus_recruitment)
target_link_libraries(musculus_recruitment musculus::io musculus::random OpenMP::OpenMP_CXX)
