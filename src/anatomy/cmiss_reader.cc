// The CMISS reader of mesh_readers.h: nodes from X.ipnode, tri-quadratic elements from X.ipelem.
#include "anatomy/mesh_readers.h"
#include "anatomy/mesh_text.h"
#include "io/input_error.h"

#include <cctype>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace musculus::anatomy
{
  namespace
  {
    using internal::parse_double;
    using internal::parse_integer;
    using internal::starts_with;
    using internal::trim;

    /// The lines of a text file, or an InputError if it cannot be read.
    std::vector<std::string> read_lines(const std::string &filename, const std::string &what)
    {
      std::ifstream in(filename);
      if (!in)
        throw InputError("cannot open " + what + " '" + filename + "'");
      std::vector<std::string> lines;
      std::string line;
      while (std::getline(in, line))
        lines.push_back(line);
      return lines;
    }

    std::string where(const std::string &filename, const std::size_t line_index)
    {
      return filename + ":" + std::to_string(line_index + 1);
    }

    /// The answer of a CMISS prompt line "text [default]: answer" (or "? answer").
    std::string cmiss_answer(const std::string &line)
    {
      const auto colon = line.find_last_of(":?");
      return colon == std::string::npos ? std::string() : trim(line.substr(colon + 1));
    }

    /// True for the lines both CMISS files may hold anywhere and that say nothing.
    bool is_ignored(const std::string &line)
    {
      return line.empty() || starts_with(line, "CMISS Version") || starts_with(line, "Heading");
    }

    /// Checks a header prompt of an ipnode file (coordinates, versions, derivatives) that
    /// musculus requires to have one answer; InputError at @p location otherwise. False if
    /// @p line is none of them.
    bool check_ipnode_header(const std::string &line, const std::string &location)
    {
      if (starts_with(line, "Number of coordinates"))
        {
          if (parse_integer(cmiss_answer(line), location, "the number of coordinates") != 3)
            throw InputError(location + ": musculus reads 3D meshes: expected 3 coordinates");
        }
      else if (starts_with(line, "Do you want prompting for different versions"))
        {
          if (cmiss_answer(line) != "N" && cmiss_answer(line) != "n")
            throw InputError(location +
                             ": nodes with several versions are not supported (expected N)");
        }
      else if (starts_with(line, "The number of derivatives for coordinate"))
        {
          if (parse_integer(cmiss_answer(line), location, "the number of derivatives") != 0)
            throw InputError(location +
                             ": nodal derivatives (Hermite bases) are not supported; expected 0 "
                             "(tri-quadratic Lagrange elements)");
        }
      else
        return false;
      return true;
    }

    /// The nodes of a CMISS ipnode file by node number.
    std::map<unsigned int, dealii::Point<3>> read_cmiss_nodes(const std::string &ipnode_file)
    {
      std::map<unsigned int, dealii::Point<3>> nodes;
      const auto lines           = read_lines(ipnode_file, "CMISS node file");
      long n_declared            = -1;
      long current               = -1;
      unsigned int n_coords_read = 3;
      std::size_t current_line   = 0;
      const auto finish_node     = [&](const std::size_t line_index) {
        if (current >= 0 && n_coords_read != 3)
          throw InputError(where(ipnode_file, line_index) + ": node " + std::to_string(current) +
                           " has " + std::to_string(n_coords_read) +
                           " coordinates; expected 3 (truncated file?)");
      };
      for (std::size_t l = 0; l < lines.size(); ++l)
        {
          const std::string line = trim(lines[l]);
          if (is_ignored(line))
            continue;
          const std::string location = where(ipnode_file, l);
          if (starts_with(line, "The number of nodes is"))
            n_declared = parse_integer(cmiss_answer(line), location, "the number of nodes");
          else if (check_ipnode_header(line, location))
            continue;
          else if (starts_with(line, "Node number"))
            {
              finish_node(l);
              current = parse_integer(cmiss_answer(line), location, "a node number");
              if (current < 0)
                throw InputError(location + ": negative node number");
              if (nodes.count(current))
                throw InputError(location + ": node " + std::to_string(current) +
                                 " is defined twice");
              nodes[current] = dealii::Point<3>();
              n_coords_read  = 0;
              current_line   = l;
            }
          else if (starts_with(line, "The Xj("))
            {
              if (current < 0)
                throw InputError(location + ": a coordinate before the first 'Node number' line");
              const unsigned int c = line.size() > 7 ? line[7] - '1' : 3;
              if (c > 2 || c != n_coords_read)
                throw InputError(location + ": expected the Xj(" +
                                 std::to_string(n_coords_read + 1) + ") coordinate of node " +
                                 std::to_string(current));
              nodes[current][c] = parse_double(cmiss_answer(line), location, "a coordinate");
              ++n_coords_read;
            }
          else
            throw InputError(
              location + ": unexpected line '" + line +
              "' (expected a CMISS ipnode prompt: 'Node number', 'The Xj(i) coordinate', ...)");
        }
      finish_node(current_line);
      if (n_declared < 0)
        throw InputError(ipnode_file +
                         ": no 'The number of nodes is' line: not a CMISS ipnode file?");
      if (static_cast<long>(nodes.size()) != n_declared)
        throw InputError(ipnode_file + ": declares " + std::to_string(n_declared) +
                         " nodes but defines " + std::to_string(nodes.size()) +
                         " (truncated file?)");
      return nodes;
    }

    /**
     * Reads the elements of a CMISS ipelem file line by line into a mesh, their nodes looked up
     * in the nodes of the ipnode file. Owns nothing but its state; @p nodes must outlive it.
     */
    class IpelemReader
    {
    public:
      IpelemReader(const std::string &ipelem_file,
                   const std::string &ipnode_file,
                   const std::map<unsigned int, dealii::Point<3>> &nodes)
          : ipelem_file(ipelem_file)
          , ipnode_file(ipnode_file)
          , nodes(nodes)
      {
        mesh.source            = ipelem_file;
        mesh.compartment_names = {"muscle"};
      }

      MuscleMesh read()
      {
        const auto lines = read_lines(ipelem_file, "CMISS element file");
        for (std::size_t l = 0; l < lines.size(); ++l)
          {
            const std::string line = trim(lines[l]);
            if (!is_ignored(line))
              read_line(line, l);
          }
        finish_element(lines.empty() ? 0 : lines.size() - 1);
        if (n_declared < 0)
          throw InputError(ipelem_file +
                           ": no 'The number of elements is' line: not a CMISS ipelem file?");
        if (static_cast<long>(mesh.elements.size()) != n_declared)
          throw InputError(ipelem_file + ": declares " + std::to_string(n_declared) +
                           " elements but defines " + std::to_string(mesh.elements.size()) +
                           " (truncated file?)");
        return std::move(mesh);
      }

    private:
      void read_line(const std::string &line, const std::size_t l)
      {
        const std::string location = where(ipelem_file, l);
        if (reading_numbers && numbers.size() < 27 &&
            (std::isdigit(static_cast<unsigned char>(line[0]))))
          {
            append_node_numbers(line, location);
            if (numbers.size() > 27)
              throw InputError(location + ": element " + std::to_string(current->number) +
                               " lists more than 27 node numbers");
            return;
          }
        reading_numbers = false;
        if (starts_with(line, "The number of elements is"))
          n_declared = parse_integer(cmiss_answer(line), location, "the number of elements");
        else if (starts_with(line, "Element number"))
          begin_element(line, location, l);
        else if (starts_with(line, "The number of geometric Xj-coordinates"))
          {
            if (parse_integer(cmiss_answer(line), location, "the number of coordinates") != 3)
              throw InputError(location + ": expected 3 geometric coordinates");
          }
        else if (starts_with(line, "The basis function type for geometric variable"))
          parse_integer(cmiss_answer(line), location, "a basis number");
        else if (starts_with(line, "Enter the"))
          begin_node_numbers(line, location);
        else
          throw InputError(
            location + ": unexpected line '" + line +
            "' (expected a CMISS ipelem prompt: 'Element number', 'Enter the 27 global "
            "numbers', ...)");
      }

      /// The node numbers of @p text (whitespace-separated) appended to the current element's.
      void append_node_numbers(const std::string &text, const std::string &location)
      {
        std::istringstream in(text);
        std::string token;
        while (in >> token)
          numbers.push_back(parse_integer(token, location, "a node number"));
      }

      /// An "Element number" line, at line index @p l.
      void begin_element(const std::string &line, const std::string &location, const std::size_t l)
      {
        finish_element(l);
        const long number = parse_integer(cmiss_answer(line), location, "an element number");
        if (number < 0)
          throw InputError(location + ": negative element number");
        if (element_lines.count(number))
          throw InputError(location + ": element " + std::to_string(number) +
                           " is defined twice (first at line " +
                           std::to_string(element_lines[number] + 1) + ")");
        element_lines[number] = l;
        mesh.elements.emplace_back();
        current         = &mesh.elements.back();
        current->number = number;
        current_line    = l;
        numbers.clear();
      }

      /// An "Enter the 27 global numbers for basis 1: ..." line; more numbers may follow.
      void begin_node_numbers(const std::string &line, const std::string &location)
      {
        if (current == nullptr)
          throw InputError(location + ": node numbers before the first 'Element number' line");
        std::istringstream prompt(line.substr(9));
        unsigned int n_expected = 0;
        prompt >> n_expected;
        if (n_expected != 27)
          throw InputError(location + ": element " + std::to_string(current->number) + " has " +
                           std::to_string(n_expected) +
                           " nodes; musculus reads tri-quadratic elements with 27 nodes");
        if (!numbers.empty())
          throw InputError(location + ": element " + std::to_string(current->number) +
                           " lists its node numbers twice");
        const auto colon = line.find(':');
        append_node_numbers(colon == std::string::npos ? std::string() : line.substr(colon + 1),
                            location);
        reading_numbers = true;
      }

      /// Checks the current element's 27 node numbers and sets its nodes (at line index
      /// @p line_index, where the next element or the file begins).
      void finish_element(const std::size_t line_index)
      {
        if (current == nullptr)
          return;
        if (numbers.size() != 27)
          throw InputError(where(ipelem_file, line_index) + ": element " +
                           std::to_string(current->number) + " has " +
                           std::to_string(numbers.size()) +
                           " node numbers; expected 27 (truncated file?)");
        for (unsigned int n = 0; n < 27; ++n)
          {
            const auto it = nodes.find(numbers[n]);
            if (it == nodes.end())
              throw InputError(where(ipelem_file, current_line) + ": element " +
                               std::to_string(current->number) + " uses node " +
                               std::to_string(numbers[n]) + ", which " + ipnode_file +
                               " does not define");
            current->node_numbers[n] = numbers[n];
            current->nodes[n]        = it->second;
          }
      }

      const std::string &ipelem_file;
      const std::string &ipnode_file;
      const std::map<unsigned int, dealii::Point<3>> &nodes;
      MuscleMesh mesh;
      long n_declared          = -1;
      Element *current         = nullptr;
      std::size_t current_line = 0;
      std::vector<unsigned int> numbers;
      bool reading_numbers = false;
      std::map<unsigned int, std::size_t> element_lines;
    };
  } // namespace

  MuscleMesh read_cmiss(const std::string &ipnode_file, const std::string &ipelem_file)
  {
    const std::map<unsigned int, dealii::Point<3>> nodes = read_cmiss_nodes(ipnode_file);
    return IpelemReader(ipelem_file, ipnode_file, nodes).read();
  }
} // namespace musculus::anatomy
