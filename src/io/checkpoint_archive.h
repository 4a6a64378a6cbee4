#pragma once

#include <cstdint>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace musculus::io
{
  /**
   * 64-bit FNV-1a hash of @p bytes (offset basis 14695981039346656037, prime 1099511628211): a
   * fixed function of the bytes alone, the same on every run, build and platform (unlike
   * std::hash).
   */
  std::uint64_t fnv1a_64(const std::string &bytes);

  /// What a checkpoint says it holds: checked on reading before anything of the payload is used.
  struct CheckpointHeader
  {
    std::string format;               ///< what the payload is, e.g. "musculus coupled run"
    std::uint32_t version        = 0; ///< the payload's layout; raised on every change of it
    std::uint64_t parameter_hash = 0; ///< fnv1a_64 of the parameters the state was computed with
  };

  /**
   * A versioned binary checkpoint. The file is
   *
   *     "musculus-checkpoint"  format  version  parameter_hash  payload_size  payload  checksum
   *
   * (strings as a uint64 length and the bytes; numbers in the machine's byte order; checksum =
   * fnv1a_64 of the payload). The payload is collected in memory and written by commit() through
   * an AtomicFile: a checkpoint on disk is complete or absent, never half-written.
   */
  class CheckpointWriter
  {
  public:
    CheckpointWriter(std::string filename, CheckpointHeader header);

    /// Appends a trivially copyable value (its bytes).
    template <typename T>
    void put(const T &x)
    {
      static_assert(std::is_trivially_copyable_v<T>, "put() writes the bytes of the value");
      payload.write(reinterpret_cast<const char *>(&x), sizeof(T));
    }
    void put_vector(const std::vector<double> &v);
    void put_string(const std::string &s);
    /// The payload stream, for objects that save themselves (e.g. fiber::FibreGroup::save).
    std::ostream &stream() { return payload; }

    /// Writes header, payload and checksum to the file (atomically).
    void commit();

  private:
    std::string filename;
    CheckpointHeader header;
    std::ostringstream payload;
  };

  /**
   * Reads a checkpoint written by CheckpointWriter. The constructor refuses (InputError naming the
   * file, what was expected and what was found) a file that is missing, not a checkpoint, of
   * another format or version, written with other parameters (another parameter hash), truncated or
   * damaged (checksum); the get functions refuse reading past the payload's end.
   */
  class CheckpointReader
  {
  public:
    CheckpointReader(const std::string &filename, const CheckpointHeader &expected);

    /// Only the header of @p filename (InputError if it is not a readable checkpoint header).
    static CheckpointHeader read_header(const std::string &filename);

    template <typename T>
    void get(T &x)
    {
      static_assert(std::is_trivially_copyable_v<T>, "get() reads the bytes of the value");
      read_bytes(reinterpret_cast<char *>(&x), sizeof(T));
    }
    template <typename T>
    T get()
    {
      T x{};
      get(x);
      return x;
    }
    std::vector<double> get_vector();
    std::string get_string();
    /// The payload stream, for objects that load themselves (e.g. fiber::FibreGroup::load).
    std::istream &stream() { return payload; }

    /// InputError unless the payload was read exactly to its end.
    void finish();

    const std::string &file() const { return filename; }

  private:
    void read_bytes(char *data, std::size_t n);
    std::size_t remaining();

    std::string filename;
    std::istringstream payload;
    std::size_t size = 0;
  };
} // namespace musculus::io
