#pragma once

#include "cell/cellml/cellml_cell_model.h"
#include "cell/cellml/codegen.h"

#include <memory>
#include <string>
#include <vector>

/**
 * @file
 * A CellML model compiled to machine code at run time: codegen.h writes its right-hand side as
 * C++, the C++ compiler musculus was built with compiles it (with the same SIMD and optimization
 * flags) into a shared library, which is loaded with dlopen and kept in a cache folder, so that the
 * next run with the same model starts at once.
 */
namespace musculus::cell::cellml
{
  /// How a CellML model is evaluated.
  enum class CellmlBackend
  {
    automatic,  ///< compiled; if compilation is impossible, the interpreter with a warning
    compiled,   ///< compiled; an InputError if compilation is impossible
    interpreter ///< the interpreter (CellmlCellModel), no compiler involved
  };

  /// "auto", "compiled" or "interpreter"; InputError naming @p what otherwise.
  CellmlBackend parse_cellml_backend(const std::string &name, const std::string &what);

  /**
   * The backend make_cell_model_or_cellml() uses for CellML files: the last one given to
   * set_default_cellml_backend(), else $MUSCULUS_CELLML_BACKEND (auto, compiled, interpreter),
   * else automatic.
   */
  CellmlBackend default_cellml_backend();
  void set_default_cellml_backend(CellmlBackend backend);

  /// Where and how the kernel is compiled; empty strings take the defaults named.
  struct CompileOptions
  {
    /// The C++ compiler: default $MUSCULUS_CXX, else the compiler musculus was built with, else
    /// c++ from PATH.
    std::string compiler;
    /// The flags: default those musculus' cell kernels were built with (-O, -march), plus
    /// -std=c++17 -fPIC -shared.
    std::vector<std::string> flags;
    /// Appended to flags (for tests: flags the compiler rejects, a stricter warning level).
    std::vector<std::string> extra_flags;
    /// The cache folder: default cellml_cache_directory().
    std::string cache_directory;
  };

  /// $MUSCULUS_CACHE_DIR, else $XDG_CACHE_HOME/musculus, else ~/.cache/musculus (not created).
  std::string cellml_cache_directory();

  /**
   * A CellmlCellModel whose rhs() and rhs_batch() run compiled code (codegen.h). Names,
   * parameters, stimulus and its edges and the fast-scheme partition are those of CellmlCellModel;
   * set_parameter needs no recompilation (the parameters are the kernel's arguments).
   *
   * The constructor generates the source, and compiles it unless the cache folder has it already
   * (the file name carries a hash of the source, the compiler, its flags and the headers the
   * source includes; the library is written under a temporary name and renamed, so concurrent
   * runs never load half a file). It throws InputError if there is no compiler or the compiler
   * rejects the code, naming the model's file, the variable whose equation the first error is in
   * and its line, the compiler's first error lines, and where the generated source is kept.
   */
  class CompiledCellModel : public CellmlCellModel
  {
  public:
    explicit CompiledCellModel(const std::string &filename,
                               const CellmlCellModelOptions &options = {},
                               const CompileOptions &compile         = {});
    CompiledCellModel(ModelDescription description,
                      const CellmlCellModelOptions &options,
                      const CompileOptions &compile = {});

    /// As CellmlCellModel::set_parameter, and the kernel's constants computed anew.
    void set_parameter(const std::string &name, double value) override;

    void rhs(double t, const double *y, double i_app, double *dydt) const override;
    void rhs_batch(double t,
                   const Batch *y,
                   const Batch &i_app,
                   Batch *dydt,
                   Batch *a = nullptr) const override;

    std::unique_ptr<CellModel> clone() const override
    {
      return std::make_unique<CompiledCellModel>(*this);
    }

    /// Whether this construction ran the compiler (false: the library came from the cache).
    bool compiled_now() const { return compiled; }
    /// Wall time of the compilation in s (0 when it came from the cache).
    double compile_seconds() const { return seconds; }
    /// The loaded library and the generated source it was compiled from, in the cache folder.
    const std::string &library_path() const { return library_file; }
    const std::string &source_path() const { return source_file; }

  private:
    struct Library;
    std::shared_ptr<const Library> library;
    kernel_abi::Rhs rhs_function             = nullptr;
    kernel_abi::RhsBatch rhs_batch_function  = nullptr;
    kernel_abi::Constants constants_function = nullptr;
    /// The kernel's constants array for the current parameters.
    std::vector<double> constants;
    double single_stimulus_end;
    bool compiled  = false;
    double seconds = 0.0;
    std::string library_file, source_file;

    void load(const CompileOptions &compile);
    /// The kernel's stimulus_on at @p t (the semantics of CellmlCellModel::rhs).
    int stimulus_on(double t) const;
  };

  /**
   * The CellML file @p filename behind the CellModel interface with @p backend: CompiledCellModel
   * or CellmlCellModel; automatic falls back to the interpreter with a warning on stderr naming
   * the reason.
   */
  std::unique_ptr<CellModel> make_cellml_cell_model(const std::string &filename,
                                                    CellmlBackend backend,
                                                    const CellmlCellModelOptions &options = {},
                                                    const CompileOptions &compile         = {});
} // namespace musculus::cell::cellml
