#include "io/checkpoint_archive.h"

#include "io/atomic_file.h"
#include "io/input_error.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

namespace musculus::io
{
  namespace
  {
    constexpr const char *magic = "musculus-checkpoint";

    std::string hex(const std::uint64_t x)
    {
      char text[32];
      std::snprintf(text, sizeof(text), "0x%016llx", static_cast<unsigned long long>(x));
      return text;
    }

    template <typename T>
    void put_bytes(std::ostream &out, const T &x)
    {
      out.write(reinterpret_cast<const char *>(&x), sizeof(T));
    }

    void put_text(std::ostream &out, const std::string &s)
    {
      put_bytes(out, static_cast<std::uint64_t>(s.size()));
      out.write(s.data(), s.size());
    }

    /// Reads the fields of a file held in memory; InputError naming the file past its end.
    class Cursor
    {
    public:
      Cursor(const std::string &filename, const std::string &bytes)
          : filename(filename)
          , bytes(bytes)
      {
      }

      template <typename T>
      T get(const char *what)
      {
        T x{};
        if (bytes.size() - position < sizeof(T))
          throw InputError("checkpoint '" + filename + "' is truncated: it ends inside its " +
                           what);
        std::memcpy(&x, bytes.data() + position, sizeof(T));
        position += sizeof(T);
        return x;
      }

      std::string get_text(const char *what, const std::uint64_t max_size)
      {
        const auto n = get<std::uint64_t>(what);
        if (n > max_size || bytes.size() - position < n)
          throw InputError("checkpoint '" + filename + "' is truncated or damaged: its " + what +
                           " of " + std::to_string(n) + " bytes does not fit the file");
        std::string s = bytes.substr(position, n);
        position += n;
        return s;
      }

      std::size_t position = 0;

    private:
      const std::string &filename;
      const std::string &bytes;
    };

    std::string read_file(const std::string &filename)
    {
      std::ifstream in(filename, std::ios::binary);
      if (!in)
        throw InputError("checkpoint '" + filename + "' cannot be read (missing or not readable)");
      return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }

    CheckpointHeader
    parse_header(const std::string &filename, const std::string &bytes, Cursor &cursor)
    {
      const std::string expected = magic;
      std::uint64_t length       = 0;
      if (bytes.size() >= sizeof(length))
        std::memcpy(&length, bytes.data(), sizeof(length));
      // The checkpoints before this archive began with "musculus-coupled-checkpoint-N".
      if (length > 0 && length <= 64 && bytes.size() >= sizeof(length) + length &&
          bytes.compare(sizeof(length), 9, "musculus-") == 0 &&
          bytes.compare(sizeof(length), length, expected) != 0)
        throw InputError("checkpoint '" + filename + "' is of an older format ('" +
                         bytes.substr(sizeof(length), length) + "', before '" + magic +
                         "'): it cannot be continued by this program");
      if (length != expected.size() || bytes.size() < sizeof(length) + expected.size() ||
          bytes.compare(sizeof(length), expected.size(), expected) != 0)
        throw InputError("'" + filename +
                         "' is not a musculus checkpoint (it does not start with '" + magic + "')");
      cursor.position = sizeof(length) + expected.size();
      CheckpointHeader header;
      header.format         = cursor.get_text("format name", 4096);
      header.version        = cursor.get<std::uint32_t>("format version");
      header.parameter_hash = cursor.get<std::uint64_t>("parameter hash");
      return header;
    }
  } // namespace

  std::uint64_t fnv1a_64(const std::string &bytes)
  {
    std::uint64_t hash = 14695981039346656037ull;
    for (const char c : bytes)
      {
        hash ^= static_cast<unsigned char>(c);
        hash *= 1099511628211ull;
      }
    return hash;
  }

  CheckpointWriter::CheckpointWriter(std::string filename, CheckpointHeader header)
      : filename(std::move(filename))
      , header(std::move(header))
  {
  }

  void CheckpointWriter::put_vector(const std::vector<double> &v)
  {
    put(static_cast<std::uint64_t>(v.size()));
    payload.write(reinterpret_cast<const char *>(v.data()), v.size() * sizeof(double));
  }

  void CheckpointWriter::put_string(const std::string &s)
  {
    put_text(payload, s);
  }

  void CheckpointWriter::commit()
  {
    const std::string bytes = payload.str();
    AtomicFile file(filename);
    std::ostream &out = file.stream();
    put_text(out, magic);
    put_text(out, header.format);
    put_bytes(out, header.version);
    put_bytes(out, header.parameter_hash);
    put_text(out, bytes);
    put_bytes(out, fnv1a_64(bytes));
    file.commit();
  }

  CheckpointHeader CheckpointReader::read_header(const std::string &filename)
  {
    const std::string bytes = read_file(filename);
    Cursor cursor(filename, bytes);
    return parse_header(filename, bytes, cursor);
  }

  CheckpointReader::CheckpointReader(const std::string &filename, const CheckpointHeader &expected)
      : filename(filename)
  {
    const std::string bytes = read_file(filename);
    Cursor cursor(filename, bytes);
    const CheckpointHeader found = parse_header(filename, bytes, cursor);
    if (found.format != expected.format)
      throw InputError("checkpoint '" + filename + "' holds a '" + found.format +
                       "', expected a '" + expected.format + "'");
    if (found.version != expected.version)
      throw InputError("checkpoint '" + filename + "' is of format version " +
                       std::to_string(found.version) + ", this program reads version " +
                       std::to_string(expected.version) + " of '" + expected.format +
                       "': it cannot be continued by this program");
    if (found.parameter_hash != expected.parameter_hash)
      throw InputError("checkpoint '" + filename +
                       "' was written with other parameters: its parameter hash is " +
                       hex(found.parameter_hash) + ", the parameters given hash to " +
                       hex(expected.parameter_hash) +
                       " (FNV-1a of the printed parameter set); resume with the parameters of "
                       "the stopped run");
    const auto n = cursor.get<std::uint64_t>("payload size");
    if (bytes.size() - cursor.position < n)
      throw InputError("checkpoint '" + filename + "' is truncated: its payload has " +
                       std::to_string(bytes.size() - cursor.position) + " bytes, expected " +
                       std::to_string(n));
    std::string data = bytes.substr(cursor.position, n);
    cursor.position += n;
    const auto checksum = cursor.get<std::uint64_t>("checksum");
    if (checksum != fnv1a_64(data))
      throw InputError("checkpoint '" + filename + "' is damaged: the payload's checksum is " +
                       hex(fnv1a_64(data)) + ", the file records " + hex(checksum));
    size = data.size();
    payload.str(std::move(data));
  }

  std::size_t CheckpointReader::remaining()
  {
    const auto position = payload.tellg();
    return position < 0 ? 0 : size - static_cast<std::size_t>(position);
  }

  void CheckpointReader::read_bytes(char *data, const std::size_t n)
  {
    if (remaining() < n)
      throw InputError("checkpoint '" + filename +
                       "' is damaged: its payload ends before the state it should hold");
    payload.read(data, n);
  }

  std::vector<double> CheckpointReader::get_vector()
  {
    const auto n = get<std::uint64_t>();
    if (n > remaining() / sizeof(double))
      throw InputError("checkpoint '" + filename + "' is damaged (a vector of " +
                       std::to_string(n) + " entries does not fit its payload)");
    std::vector<double> v(n);
    read_bytes(reinterpret_cast<char *>(v.data()), n * sizeof(double));
    return v;
  }

  std::string CheckpointReader::get_string()
  {
    const auto n = get<std::uint64_t>();
    if (n > remaining())
      throw InputError("checkpoint '" + filename + "' is damaged (a string of " +
                       std::to_string(n) + " bytes does not fit its payload)");
    std::string s(n, '\0');
    read_bytes(s.data(), n);
    return s;
  }

  void CheckpointReader::finish()
  {
    if (!payload || remaining() != 0)
      throw InputError("checkpoint '" + filename + "' is damaged: " +
                       (payload
                          ? std::to_string(remaining()) + " bytes of its payload were not read"
                          : std::string("its payload could not be read")));
  }
} // namespace musculus::io
