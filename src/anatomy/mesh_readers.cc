// read_mesh() of mesh_readers.h: the reader by the file's extension. The readers themselves are in
// cmiss_reader.cc and gmsh_reader.cc, their shared text handling in mesh_text.h.
#include "anatomy/mesh_readers.h"

#include "io/input_error.h"

namespace musculus::anatomy
{
  MuscleMesh read_mesh(const std::string &filename, FileAnatomy *anatomy)
  {
    if (anatomy != nullptr)
      *anatomy = FileAnatomy();
    const auto dot         = filename.find_last_of('.');
    const std::string ext  = dot == std::string::npos ? "" : filename.substr(dot);
    const std::string stem = dot == std::string::npos ? filename : filename.substr(0, dot);
    if (ext == ".ipnode" || ext == ".ipelem")
      return read_cmiss(stem + ".ipnode", stem + ".ipelem");
    if (ext == ".msh")
      return read_gmsh(filename, anatomy);
    throw InputError(
      "mesh file '" + filename +
      "': unknown format; expected a CMISS .ipnode/.ipelem pair or a Gmsh .msh file");
  }
} // namespace musculus::anatomy
