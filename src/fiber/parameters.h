#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace musculus::fiber
{
  /// Time integration of the semi-discrete cable (doc/model.md section 5).
  enum class TimeMethod
  {
    fast,     ///< operator splitting: vectorized cell step + implicit tridiagonal diffusion step
    reference ///< CVODE BDF on the whole semi-discrete system (all nodes, all states)
  };

  /// Operator splitting of the fast path.
  enum class Splitting
  {
    strang, ///< cell(dt/2), diffusion(dt), cell(dt/2): second order
    godunov ///< cell(dt), diffusion(dt): first order
  };

  /// Theta scheme of the diffusion step.
  enum class DiffusionScheme
  {
    crank_nicolson, ///< theta = 1/2, second order
    backward_euler  ///< theta = 1, first order, L-stable
  };

  /// Mass matrix of the linear finite elements.
  enum class MassMatrix
  {
    consistent, ///< what linear FE give: h/6 [2 1; 1 2] per element
    lumped      ///< row sums on the diagonal
  };

  /**
   * The cable's physical constants (doc/model.md section 5, Table 1 of the original), in musculus
   * units: mm, ms, mV, mS/mm, uF/mm^2, uA/mm^2.
   */
  struct CableProperties
  {
    double sigma_i = 0.893; ///< intracellular conductivity (mS/mm)
    double sigma_e = 0.67;  ///< extracellular conductivity (mS/mm)
    double A_m     = 50;    ///< surface-to-volume ratio (1/mm)
    double C_m     = 0.01;  ///< membrane capacitance (uF/mm^2)

    /// Monodomain conductivity \f$\sigma = \sigma_i \sigma_e / (\sigma_i + \sigma_e)\f$
    /// (doc/model.md section 5).
    double sigma() const { return sigma_i * sigma_e / (sigma_i + sigma_e); }
    /// Diffusion coefficient of \f$ \partial_t V = D \partial_{xx} V + \dots\f$: \f$ D = \sigma /
    /// (A_m C_m)\f$ (mm^2/ms).
    double diffusivity() const { return sigma() / (A_m * C_m); }
  };

  /**
   * The stimulus at the innervation point (doc/model.md section 5, Decision): on each firing, the
   * current density @p current (per membrane area) is applied for @p duration over the length @p
   * length centred on the fibre's midpoint. In the monodomain equation it is the volume current \f$
   * I_\mathrm{stim} = A_m \, \text{current} \f$.
   */
  struct StimulusProtocol
  {
    double current  = 50;  ///< uA/mm^2 of membrane (5000 uA/cm^2 in cell units)
    double duration = 0.1; ///< ms
    double length   = 0.5; ///< mm, centred on the midpoint (or on centre)
    /// Centre of the stimulated zone along the fibre (mm from its start); < 0: the midpoint. The
    /// coupled run sets it per fibre to spread the innervation zone (Coupling/Innervation zone
    /// spread).
    double centre = -1;
  };

  /// How the semi-discrete cable is integrated in time (doc/model.md section 5).
  struct NumericalSettings
  {
    TimeMethod method         = TimeMethod::fast;
    Splitting splitting       = Splitting::godunov;
    DiffusionScheme diffusion = DiffusionScheme::crank_nicolson;
    MassMatrix mass           = MassMatrix::consistent;
    double time_step = 0.005; ///< splitting step (ms); also the reference path's sampling step
    /// Largest step of the cell model's fast scheme (ms); each splitting sub-step takes as many as
    /// needed. The default is one cell step per (Godunov) splitting step.
    double cell_time_step = 0.005;
    /// The cell model's fast scheme (cell::fast_step): "rush-larsen-heun" or "rush-larsen-euler".
    std::string cell_scheme = "rush-larsen-heun";
    /// What the cell step computes in (cell::CellPrecision; the states stay double): "single",
    /// "double", or "auto" (single where the cell model has a single-precision kernel, the
    /// built-in models; double for CellML models). src/cell/README.md, "Single precision".
    std::string cell_precision = "auto";
    /// Cell step of quiescent blocks, splitting step of a quiescent fibre (ms); equal to time_step
    /// switches both off. 0.04: 1e-3 of the A_2 peak in a fibre, within the stability bound of the
    /// cell scheme at rest (0.12 ms) since the Ca2+ network is implicit (src/fiber/README.md).
    double rest_time_step = 0.04;
    /// A block or fibre is quiescent when no stimulus is near and max |dV/dt| is below this
    /// (mV/ms).
    double rest_threshold = 5;
    double reference_rtol = 1e-6; ///< CVODE relative tolerance
    double reference_atol = 1e-7; ///< CVODE absolute tolerance (state units)
    /// dV/dt above which a node is in an upstroke (mV/ms); its maximum marks the upstroke time.
    double upstroke_threshold = 20;
  };

  /**
   * The "Fibres" subsection of the parameter file (doc/model.md section 5): the cable constants per
   * fibre type, the stimulus, the grid and the time integration.
   */
  struct FibreParameters
  {
    CableProperties cable;    ///< C_m is the fast-twitch one here; see C_m_fast, C_m_slow
    double C_m_fast = 0.01;   ///< uF/mm^2
    double C_m_slow = 0.0058; ///< uF/mm^2
    /// Cell model of each type: a built-in name or a CellML file (.cellml).
    std::string cell_model_fast = "shorten-fast";
    std::string cell_model_slow = "shorten-slow";
    double points_per_mm        = 16;
    StimulusProtocol stimulus;
    NumericalSettings numerics;

    /// The cable constants of a fibre type ("fast" or "slow").
    CableProperties cable_of(const std::string &type) const;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace musculus::fiber
