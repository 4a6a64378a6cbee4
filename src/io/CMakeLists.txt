add_library(musculus_io STATIC
  atomic_file.cc
  checkpoint_archive.cc
  csv.cc
  number_format.cc
  parameter_file.cc
  progress.cc
  vtk_polydata.cc
)
add_library(musculus::io ALIAS musculus_io)
musculus_setup_target(musculus_io)
