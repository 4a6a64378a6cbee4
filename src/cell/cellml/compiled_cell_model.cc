#include "cell/cellml/compiled_cell_model.h"

#include "cell/cellml/reader.h"
#include "io/atomic_file.h"
#include "io/checkpoint_archive.h"
#include "io/input_error.h"
#include "io/resources.h"
#include "io/shell.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

extern char **environ;

// Recorded at configure time (src/cell/cellml/CMakeLists.txt); the defaults serve a build without.
#ifndef MUSCULUS_KERNEL_COMPILER
#  define MUSCULUS_KERNEL_COMPILER "c++"
#endif
#ifndef MUSCULUS_KERNEL_FLAGS
#  define MUSCULUS_KERNEL_FLAGS "-O2"
#endif
#ifndef MUSCULUS_KERNEL_INCLUDE
#  define MUSCULUS_KERNEL_INCLUDE "."
#endif
#ifndef MUSCULUS_KERNEL_XSIMD_INCLUDE
#  define MUSCULUS_KERNEL_XSIMD_INCLUDE ""
#endif

namespace musculus::cell::cellml
{
  namespace fs = std::filesystem;

  struct CompiledCellModel::Library
  {
    void *handle = nullptr;
    ~Library()
    {
      if (handle != nullptr)
        ::dlclose(handle);
    }
  };

  namespace
  {
    /// An error of compilation (no compiler, a rejected source, a library that does not load): the
    /// automatic backend falls back to the interpreter on it, and on it only.
    class CompileError : public InputError
    {
    public:
      using InputError::InputError;
    };

    std::atomic<int> default_backend{-1};

    std::vector<std::string> split(const std::string &text)
    {
      std::istringstream in(text);
      std::vector<std::string> words;
      for (std::string word; in >> word;)
        words.push_back(word);
      return words;
    }

    std::string join(const std::vector<std::string> &words)
    {
      std::string text;
      for (const auto &word : words)
        text += (text.empty() ? "" : " ") + word;
      return text;
    }

    std::string read_text(const fs::path &path)
    {
      std::ifstream in(path, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      return text.str();
    }

    /// FNV-1a, 64 bits, as 16 hex digits: a name for the cache, not a cryptographic hash.
    std::string hash(const std::string &text)
    {
      char buffer[17];
      std::snprintf(buffer,
                    sizeof buffer,
                    "%016llx",
                    static_cast<unsigned long long>(io::fnv1a_64(text)));
      return buffer;
    }

    /// The folder holding cell/scalar_math.h for the generated source: the installed copy
    /// (share/musculus/include), else the source tree's src/.
    std::string kernel_include_directory()
    {
      const fs::path installed = io::resource_directory("include");
      std::error_code error;
      if (fs::is_regular_file(installed / "cell" / "scalar_math.h", error))
        return installed.string();
      return MUSCULUS_KERNEL_INCLUDE;
    }

    std::string resolve_compiler(const CompileOptions &compile)
    {
      if (!compile.compiler.empty())
        return compile.compiler;
      if (const char *given = std::getenv("MUSCULUS_CXX"); given != nullptr && *given != '\0')
        return given;
      if (io::is_executable(MUSCULUS_KERNEL_COMPILER))
        return MUSCULUS_KERNEL_COMPILER;
      return "c++";
    }

    /// Runs @p argv with stdout and stderr to @p log; its exit status, or -1 if it cannot run.
    int run(const std::vector<std::string> &argv, const std::string &log, std::string &why)
    {
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
      posix_spawn_file_actions_addopen(
        &actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
      std::vector<char *> arguments;
      for (const auto &argument : argv)
        arguments.push_back(const_cast<char *>(argument.c_str()));
      arguments.push_back(nullptr);
      pid_t pid = 0;
      const int error =
        ::posix_spawnp(&pid, arguments[0], &actions, nullptr, arguments.data(), environ);
      posix_spawn_file_actions_destroy(&actions);
      if (error != 0)
        {
          why = std::strerror(error);
          return -1;
        }
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
          {
            why = std::strerror(errno);
            return -1;
          }
      if (WIFEXITED(status))
        return WEXITSTATUS(status);
      why = "killed by signal " + std::to_string(WTERMSIG(status));
      return -1;
    }

    /**
     * The compiler's first error, as lines to quote, and where in the model it is: the origin of
     * the line of @p source the first "error:" names.
     */
    std::string first_errors(const std::string &log_text,
                             const std::string &source,
                             const GeneratedKernel &kernel,
                             SourceOrigin &origin)
    {
      std::istringstream in(log_text);
      std::vector<std::string> lines;
      for (std::string line; std::getline(in, line);)
        lines.push_back(line);
      std::size_t first = 0;
      while (first < lines.size() && lines[first].find("error") == std::string::npos)
        ++first;
      if (first == lines.size())
        first = 0;
      // The first line of the source the error names: in the error itself, or in the notes that
      // follow it ("in expansion of ...", "required from ...").
      const std::string prefix = source + ":";
      for (std::size_t k = first; k < lines.size() && k < first + 8 && origin.what.empty(); ++k)
        {
          const std::size_t at = lines[k].find(prefix);
          if (at == std::string::npos)
            continue;
          const unsigned long n = std::strtoul(lines[k].c_str() + at + prefix.size(), nullptr, 10);
          if (n >= 1 && n <= kernel.origins.size())
            origin = kernel.origins[n - 1];
        }
      std::string quoted;
      for (std::size_t k = first; k < lines.size() && k < first + 6; ++k)
        quoted += "\n    " + lines[k];
      return quoted;
    }

    /// The processor's feature flags (the first "flags" line of /proc/cpuinfo), empty if unknown.
    std::string cpu_flags()
    {
      std::ifstream in("/proc/cpuinfo");
      for (std::string line; std::getline(in, line);)
        if (line.rfind("flags", 0) == 0)
          return line;
      return "";
    }

    /// One compilation at a time in a process (threads that build the same model wait for the
    /// first and then find its library in the cache).
    std::mutex compile_mutex;

  } // namespace

  CellmlBackend parse_cellml_backend(const std::string &name, const std::string &what)
  {
    if (name == "auto" || name == "automatic")
      return CellmlBackend::automatic;
    if (name == "compiled")
      return CellmlBackend::compiled;
    if (name == "interpreter")
      return CellmlBackend::interpreter;
    throw InputError(what + ": unknown CellML backend '" + name +
                     "' (valid: auto, compiled, interpreter)");
  }

  CellmlBackend default_cellml_backend()
  {
    const int set = default_backend.load();
    if (set >= 0)
      return static_cast<CellmlBackend>(set);
    if (const char *given = std::getenv("MUSCULUS_CELLML_BACKEND");
        given != nullptr && *given != '\0')
      return parse_cellml_backend(given, "MUSCULUS_CELLML_BACKEND");
    return CellmlBackend::automatic;
  }

  void set_default_cellml_backend(const CellmlBackend backend)
  {
    default_backend.store(static_cast<int>(backend));
  }

  std::string cellml_cache_directory()
  {
    if (const char *given = std::getenv("MUSCULUS_CACHE_DIR"); given != nullptr && *given != '\0')
      return given;
    if (const char *xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
      return (fs::path(xdg) / "musculus").string();
    const char *home = std::getenv("HOME");
    return (fs::path(home != nullptr && *home != '\0' ? home : "/tmp") / ".cache" / "musculus")
      .string();
  }

  CompiledCellModel::CompiledCellModel(const std::string &filename,
                                       const CellmlCellModelOptions &options,
                                       const CompileOptions &compile)
      : CompiledCellModel(read_cellml(filename), options, compile)
  {
  }

  CompiledCellModel::CompiledCellModel(ModelDescription description,
                                       const CellmlCellModelOptions &options,
                                       const CompileOptions &compile)
      : CellmlCellModel(std::move(description), options)
      , single_stimulus_end(options.single_stimulus_end)
  {
    load(compile);
  }

  void CompiledCellModel::load(const CompileOptions &compile)
  {
    const ModelDescription &model = get_interpreter().description();
    const std::string where = "the CellML model '" + model.name + "' (" + model.filename + ")";
    KernelInterface interface;
    interface.membrane_potential = membrane_potential_index();
    interface.stimulus           = stimulus_variable();
    const GeneratedKernel kernel = generate_kernel(model, linearization(), interface);

    const std::string compiler = resolve_compiler(compile);
    std::vector<std::string> flags =
      compile.flags.empty() ? split(MUSCULUS_KERNEL_FLAGS) : compile.flags;
    // The kernel's own copies of xsimd's functions stay its own (no interposition by the
    // program's, no calls through the PLT); the entry points are marked visible in the source.
    flags.push_back("-fvisibility=hidden");
    flags.insert(flags.end(), compile.extra_flags.begin(), compile.extra_flags.end());
    const std::string include = kernel_include_directory();
    flags.push_back("-I" + include);
    if (const std::string xsimd = MUSCULUS_KERNEL_XSIMD_INCLUDE; !xsimd.empty())
      flags.push_back("-isystem" + xsimd);

    // The cache key: everything the library depends on.
    std::string key = kernel.source + '\0' + compiler + '\0' + join(flags) + '\0' +
                      std::to_string(XSIMD_VERSION_MAJOR) + "." +
                      std::to_string(XSIMD_VERSION_MINOR) + "." +
                      std::to_string(XSIMD_VERSION_PATCH) + '\0';
    for (const char *header : {"scalar_math.h", "cell_model.h", "simd_intrinsics.h"})
      key += read_text(fs::path(include) / "cell" / header) + '\0';
    // -march=native means this processor: a cache folder shared by machines (a home folder on a
    // cluster) keeps one library per instruction set.
    key += cpu_flags();
    const fs::path folder = fs::path(compile.cache_directory.empty() ? cellml_cache_directory()
                                                                     : compile.cache_directory) /
                            "cellml";
    const std::string base = (folder / (cpp_identifier(model.name) + "-" + hash(key))).string();
    source_file            = base + ".cc";
    library_file           = base + ".so";

    const auto open = [&](std::string &why) {
      auto loaded    = std::make_shared<Library>();
      loaded->handle = ::dlopen(library_file.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (loaded->handle == nullptr)
        {
          const char *message = ::dlerror();
          why                 = message != nullptr ? message : "dlopen failed";
          return false;
        }
      const auto info =
        reinterpret_cast<kernel_abi::Info>(::dlsym(loaded->handle, kernel_abi::info_symbol));
      rhs_function =
        reinterpret_cast<kernel_abi::Rhs>(::dlsym(loaded->handle, kernel_abi::rhs_symbol));
      rhs_batch_function = reinterpret_cast<kernel_abi::RhsBatch>(
        ::dlsym(loaded->handle, kernel_abi::rhs_batch_symbol));
      constants_function = reinterpret_cast<kernel_abi::Constants>(
        ::dlsym(loaded->handle, kernel_abi::constants_symbol));
      int batch_size = 0, n_constants = 0;
      if (info == nullptr || rhs_function == nullptr || rhs_batch_function == nullptr ||
          constants_function == nullptr)
        why = "it lacks the kernel's entry points";
      else if (info(&batch_size, &n_constants) != kernel_abi::version)
        why = "its kernel interface is of another version";
      else if (batch_size != static_cast<int>(Batch::size))
        why = "its SIMD batch holds " + std::to_string(batch_size) + " doubles, musculus' " +
              std::to_string(Batch::size) + " (other -march flags)";
      else
        {
          library = std::move(loaded);
          constants.assign(static_cast<std::size_t>(n_constants), 0.0);
          constants_function(get_interpreter().parameter_values().data(), constants.data());
          return true;
        }
      rhs_function       = nullptr;
      rhs_batch_function = nullptr;
      constants_function = nullptr;
      return false;
    };

    const std::lock_guard<std::mutex> lock(compile_mutex);
    std::error_code error;
    std::string why;
    if (fs::is_regular_file(library_file, error) && open(why))
      return;

    fs::create_directories(folder, error);
    if (!fs::is_directory(folder, error))
      throw CompileError(where + " cannot be compiled: the cache folder " + folder.string() +
                         " cannot be created (set MUSCULUS_CACHE_DIR to a writable folder)");
    // One compilation at a time in the cache folder, too (the ranks of an MPI run start together):
    // who waits finds the library of the first.
    const int lock_file = ::open((folder / "compile.lock").c_str(), O_RDWR | O_CREAT, 0644);
    if (lock_file >= 0)
      while (::flock(lock_file, LOCK_EX) != 0 && errno == EINTR)
        ;
    struct Unlock
    {
      int fd;
      ~Unlock()
      {
        if (fd >= 0)
          ::close(fd);
      }
    } unlock{lock_file};
    if (fs::is_regular_file(library_file, error) && open(why))
      return;
    if (!io::is_executable(compiler))
      throw CompileError(where + " cannot be compiled: no C++ compiler found (tried '" + compiler +
                         "'; set MUSCULUS_CXX to one)");
    try
      {
        io::AtomicFile out(source_file);
        out.stream() << kernel.source;
        out.commit();
      }
    catch (const InputError &e)
      {
        throw CompileError(where + " cannot be compiled: " + e.what() +
                           " (set MUSCULUS_CACHE_DIR to a writable folder)");
      }

    static std::atomic<unsigned long> counter{0};
    const std::string suffix =
      ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    const std::string temporary = library_file + suffix, log = base + ".log" + suffix;
    std::vector<std::string> argv = {compiler};
    argv.insert(argv.end(), flags.begin(), flags.end());
    argv.insert(argv.end(), {"-o", temporary, source_file});

    std::clog << "musculus: compiling " << where << " (once; the library is cached in "
              << folder.string() << ")" << std::endl;
    const auto start = std::chrono::steady_clock::now();
    const int status = run(argv, log, why);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (status != 0)
      {
        const std::string log_text = read_text(log);
        fs::remove(temporary, error);
        fs::rename(log, base + ".log", error);
        if (status < 0)
          throw CompileError(where + " cannot be compiled: the compiler '" + compiler +
                             "' does not run (" + why + ")");
        SourceOrigin origin;
        const std::string quoted = first_errors(log_text, source_file, kernel, origin);
        throw CompileError(
          where + " cannot be compiled: the compiler '" + compiler + "' rejects the code" +
          (origin.what.empty()
             ? std::string()
             : " of " + origin.what +
                 (origin.line != 0 ? ", line " + std::to_string(origin.line) + " of " +
                                       (origin.file.empty() ? model.filename : origin.file)
                                   : std::string())) +
          ":" + quoted + "\n  (the generated source is " + source_file +
          ", the compiler's whole output " + base + ".log)");
      }
    fs::remove(log, error);
    fs::rename(temporary, library_file, error);
    if (error)
      throw CompileError(where + ": the compiled library cannot be moved to " + library_file +
                         " (" + error.message() + ")");
    if (!open(why))
      throw CompileError(where + ": the compiled library " + library_file +
                         " does not load: " + why);
    compiled = true;
    std::clog << "musculus: compiled in " << seconds << " s" << std::endl;
  }

  void CompiledCellModel::set_parameter(const std::string &name, const double value)
  {
    CellmlCellModel::set_parameter(name, value);
    constants_function(get_interpreter().parameter_values().data(), constants.data());
  }

  int CompiledCellModel::stimulus_on(const double t) const
  {
    return stimulus_variable() != invalid_index &&
           (own_stimulus == OwnStimulus::periodic ||
            (own_stimulus == OwnStimulus::single && t < single_stimulus_end));
  }

  void
  CompiledCellModel::rhs(const double t, const double *y, const double i_app, double *dydt) const
  {
    rhs_function(t,
                 y,
                 get_interpreter().parameter_values().data(),
                 constants.data(),
                 i_app / membrane_capacitance(),
                 stimulus_on(t),
                 dydt,
                 nullptr);
  }

  void CompiledCellModel::rhs_batch(const double t,
                                    const Batch *y,
                                    const Batch &i_app,
                                    Batch *dydt,
                                    Batch *a) const
  {
    const Batch i_app_over_c_m = i_app / membrane_capacitance();
    rhs_batch_function(t,
                       y,
                       get_interpreter().parameter_values().data(),
                       constants.data(),
                       &i_app_over_c_m,
                       stimulus_on(t),
                       dydt,
                       a);
  }

  std::unique_ptr<CellModel> make_cellml_cell_model(const std::string &filename,
                                                    const CellmlBackend backend,
                                                    const CellmlCellModelOptions &options,
                                                    const CompileOptions &compile)
  {
    if (backend == CellmlBackend::interpreter)
      return std::make_unique<CellmlCellModel>(filename, options);
    ModelDescription description = read_cellml(filename);
    if (backend == CellmlBackend::compiled)
      return std::make_unique<CompiledCellModel>(std::move(description), options, compile);
    try
      {
        return std::make_unique<CompiledCellModel>(description, options, compile);
      }
    catch (const CompileError &error)
      {
        std::cerr << "musculus: warning: " << error.what()
                  << "\nmusculus: warning: the model runs through the CellML interpreter instead "
                     "(the same results, many times slower; --cellml-backend compiled or "
                     "MUSCULUS_CELLML_BACKEND=compiled make this an error)"
                  << std::endl;
      }
    return std::make_unique<CellmlCellModel>(std::move(description), options);
  }
} // namespace musculus::cell::cellml
