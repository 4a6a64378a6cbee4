# The CellML 1.0/1.1 reader (libxml2), its model description and interpreter, and the CellModel adapter.
add_library(musculus_cellml STATIC
  cellml_cell_model.cc
  codegen.cc
  compiled_cell_model.cc
  fast_partition.cc
  interpreter.cc
  linearization.cc
  model_description.cc
  reader.cc
  reader_math.cc
  units.cc
)
add_library(musculus::cellml ALIAS musculus_cellml)
musculus_setup_target(musculus_cellml SIMD)
target_link_libraries(musculus_cellml musculus::cell musculus::io LibXml2::LibXml2)

# Compiled CellML models (compiled_cell_model.cc): the compiler and flags the cell kernels are built
# with, recorded here for the run-time compilation, and the headers the generated source includes
# (installed under share/musculus/include, where io::resource_directory("include") finds them).
string(TOUPPER "${CMAKE_BUILD_TYPE}" musculus_kernel_build_type)
separate_arguments(musculus_kernel_deal_flags UNIX_COMMAND "${DEAL_II_CXX_FLAGS_${musculus_kernel_build_type}}")
set(musculus_kernel_flags -std=c++17 -fPIC -shared -w)
foreach(flag ${musculus_kernel_deal_flags})
  if(flag MATCHES "^-O" OR (flag MATCHES "^-f" AND NOT flag MATCHES "prefix-map"))
    list(APPEND musculus_kernel_flags ${flag})
  endif()
endforeach()
if(MUSCULUS_NATIVE)
  list(APPEND musculus_kernel_flags -march=native)
endif()
if(NOT musculus_kernel_build_type STREQUAL "DEBUG")
  list(APPEND musculus_kernel_flags -DNDEBUG)
endif()
list(JOIN musculus_kernel_flags " " musculus_kernel_flags)
find_path(MUSCULUS_XSIMD_INCLUDE xsimd/xsimd.hpp)
set(musculus_kernel_xsimd "")
if(MUSCULUS_XSIMD_INCLUDE AND NOT MUSCULUS_XSIMD_INCLUDE MATCHES "^/usr(/local)?/include/?$")
  set(musculus_kernel_xsimd "${MUSCULUS_XSIMD_INCLUDE}")
  install(DIRECTORY ${MUSCULUS_XSIMD_INCLUDE}/xsimd DESTINATION share/musculus/include)
endif()
set_property(SOURCE compiled_cell_model.cc APPEND PROPERTY COMPILE_DEFINITIONS
  "MUSCULUS_KERNEL_COMPILER=\"${CMAKE_CXX_COMPILER}\""
  "MUSCULUS_KERNEL_FLAGS=\"${musculus_kernel_flags}\""
  "MUSCULUS_KERNEL_INCLUDE=\"${CMAKE_SOURCE_DIR}/src\""
  "MUSCULUS_KERNEL_XSIMD_INCLUDE=\"${musculus_kernel_xsimd}\"")
target_link_libraries(musculus_cellml ${CMAKE_DL_LIBS})
install(FILES ${CMAKE_SOURCE_DIR}/src/cell/scalar_math.h ${CMAKE_SOURCE_DIR}/src/cell/cell_model.h
  ${CMAKE_SOURCE_DIR}/src/cell/simd_intrinsics.h DESTINATION share/musculus/include/cell)
