#pragma once

#include <fstream>
#include <string>

namespace musculus::io
{
  /**
   * An output file that is never left half-written: the content goes to a temporary file beside the
   * target, and commit() renames it over the target (an atomic operation on POSIX file systems). If
   * the object is destroyed without commit() (an exception, Ctrl-C), the temporary file is removed
   * and the target keeps its previous content.
   */
  class AtomicFile
  {
  public:
    /// Opens the temporary file; throws InputError if the directory is not writable.
    explicit AtomicFile(const std::string &filename);
    ~AtomicFile();
    AtomicFile(const AtomicFile &)            = delete;
    AtomicFile &operator=(const AtomicFile &) = delete;

    /// The stream to write to (owned by this object).
    std::ofstream &stream() { return out; }

    /// Flushes, closes and renames the temporary file onto the target.
    void commit();

    const std::string &target() const { return filename; }

  private:
    std::string filename;
    std::string temporary;
    std::ofstream out;
    bool committed = false;
  };

  /// Creates the directory (and parents) if missing; throws InputError naming it if that fails.
  void create_directories(const std::string &directory);

  /// Throws InputError if the file cannot be opened for reading; @p what says what the file is for.
  void check_readable(const std::string &filename, const std::string &what);
} // namespace musculus::io
