#include "io/atomic_file.h"

#include "io/input_error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>

namespace musculus::io
{
  AtomicFile::AtomicFile(const std::string &filename_)
      : filename(filename_)
      , temporary(filename_ + ".tmp." + std::to_string(::getpid()))
  {
    out.open(temporary, std::ios::out | std::ios::trunc);
    if (!out)
      throw InputError("cannot write output file '" + filename + "': " + std::strerror(errno) +
                       " (is the directory there and writable?)");
    out.precision(10);
  }

  AtomicFile::~AtomicFile()
  {
    if (!committed)
      {
        out.close();
        std::remove(temporary.c_str());
      }
  }

  void AtomicFile::commit()
  {
    out.flush();
    const bool ok = static_cast<bool>(out);
    out.close();
    if (!ok || std::rename(temporary.c_str(), filename.c_str()) != 0)
      {
        std::remove(temporary.c_str());
        throw InputError("cannot write output file '" + filename + "': " + std::strerror(errno));
      }
    committed = true;
  }

  void create_directories(const std::string &directory)
  {
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error || !std::filesystem::is_directory(directory))
      throw InputError("cannot create output directory '" + directory + "': " +
                       (error ? error.message() : std::string("a file of that name exists")));
  }

  void check_readable(const std::string &filename, const std::string &what)
  {
    std::ifstream in(filename);
    if (!in)
      throw InputError("cannot read " + what + " '" + filename + "': " + std::strerror(errno));
  }
} // namespace musculus::io
