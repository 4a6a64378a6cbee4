#pragma once

#include "cell/cell_model.h"
#include "cell/cellml/linearization.h"
#include "cell/cellml/model_description.h"

#include <string>
#include <vector>

/**
 * @file
 * C++ source for a CellML model's right-hand side (compiled_cell_model.h compiles and loads it):
 * one kernel template over the scalar type, instantiated for double and cell::Batch, as the
 * built-in models are written (cell/scalar_math.h supplies exp, log and abs, so a batch evaluates
 * lane by lane what a double does). The kernel evaluates the algebraic variables in the model's
 * order, the rates, + i_app / C_m on the membrane potential, and, when asked, the linearization
 * coefficients of CellModel::rhs_batch. Values that depend on the time and the parameters only
 * (rate constants, the stimulus) are doubles, computed once per call; the others are of the
 * kernel's type.
 */
namespace musculus::cell::cellml
{
  /// Where the kernel's inputs enter the model, beyond its own equations.
  struct KernelInterface
  {
    /// Position in ModelDescription::states of the membrane potential: its rate gets + i_app / C_m
    /// (the entry points take that quotient, so C_m may be any parameter or none).
    unsigned int membrane_potential = invalid_index;
    /// The stimulus variable (index into ModelDescription::variables, a parameter or an algebraic
    /// variable), replaced by 0 when the kernel is called with stimulus_on = 0; invalid_index if
    /// the model has none.
    unsigned int stimulus = invalid_index;
  };

  /// What a line of generated source computes, to name in a compiler's message.
  struct SourceOrigin
  {
    std::string what;      ///< e.g. "the equation of 'i_K' (component sarco_DR_channel)"
    unsigned int line = 0; ///< line in the CellML file, 0 if none
    std::string file;      ///< that file (empty: the model's own)
  };

  /// The generated source and, for each of its lines, what it computes.
  struct GeneratedKernel
  {
    std::string source;
    /// origins[k] for line k + 1 of source; empty what for lines that are no model equation.
    std::vector<SourceOrigin> origins;
  };

  /**
   * The extern "C" entry points of a generated kernel (their names and types). @p p holds the
   * parameter values in the order of ModelDescription::parameters (so setting one needs no new
   * compilation), @p c the constants array the constants entry point computes from them (every
   * value that depends on the parameters alone: computed once per parameter set, not per call);
   * @p i_app_over_c_m is added to the membrane potential's rate; @p stimulus_on = 0 replaces the
   * stimulus variable by 0; @p a, if not null, receives the Linearization's coefficients
   * (CellModel::rhs_batch's layout).
   */
  namespace kernel_abi
  {
    /// Bumped whenever a signature below or the meaning of an argument changes.
    constexpr int version = 2;

    constexpr const char *rhs_symbol       = "musculus_cellml_rhs";
    constexpr const char *rhs_batch_symbol = "musculus_cellml_rhs_batch";
    /// int f(int *batch_size, int *n_constants): returns version, stores Batch::size of the
    /// compiled kernel and the size of its constants array.
    constexpr const char *info_symbol = "musculus_cellml_kernel_info";
    /// void f(const double *p, double *c): the constants array for the parameters @p p.
    constexpr const char *constants_symbol = "musculus_cellml_constants";

    using Rhs       = void (*)(double t,
                         const double *y,
                         const double *p,
                         const double *c,
                         double i_app_over_c_m,
                         int stimulus_on,
                         double *dydt,
                         double *a);
    using RhsBatch  = void (*)(double t,
                              const Batch *y,
                              const double *p,
                              const double *c,
                              const Batch *i_app_over_c_m,
                              int stimulus_on,
                              Batch *dydt,
                              Batch *a);
    using Info      = int (*)(int *batch_size, int *n_constants);
    using Constants = void (*)(const double *p, double *c);
  } // namespace kernel_abi

  /**
   * The C++ source of @p model's kernel: it includes "cell/scalar_math.h" (and through it xsimd)
   * and defines the entry points of kernel_abi. Variables keep their CellML names, made C++
   * identifiers (cpp_identifier; the component is added where a name is not unique), each with a
   * comment naming the CellML variable and its line. Every Operator is emitted: relations and
   * logical operators as 1/0 values (lane by lane for a batch), piecewise as nested selects.
   */
  GeneratedKernel generate_kernel(const ModelDescription &model,
                                  const Linearization &linearization,
                                  const KernelInterface &interface);

  /// @p name as a C++ identifier: letters, digits and '_' kept, any other character '_'.
  std::string cpp_identifier(const std::string &name);
} // namespace musculus::cell::cellml
