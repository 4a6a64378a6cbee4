#include "fiber/parameters.h"

#include "cell/named_values.h"
#include "io/input_error.h"
#include "io/number_format.h"

namespace musculus::fiber
{
  CableProperties FibreParameters::cable_of(const std::string &type) const
  {
    CableProperties c = cable;
    if (type == "fast")
      c.C_m = C_m_fast;
    else if (type == "slow")
      c.C_m = C_m_slow;
    else
      throw InputError("unknown fibre type '" + type + "' (expected fast or slow)");
    return c;
  }

  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::Selection;
    using io::entry_text;

    const cell::NamedValues<TimeMethod> time_methods           = {{"fast", TimeMethod::fast},
                                                                  {"reference", TimeMethod::reference}};
    const cell::NamedValues<Splitting> splittings              = {{"strang", Splitting::strang},
                                                                  {"godunov", Splitting::godunov}};
    const cell::NamedValues<DiffusionScheme> diffusion_schemes = {
      {"crank-nicolson", DiffusionScheme::crank_nicolson},
      {"backward-euler", DiffusionScheme::backward_euler}};
    const cell::NamedValues<MassMatrix> mass_matrices = {{"consistent", MassMatrix::consistent},
                                                         {"lumped", MassMatrix::lumped}};

    /// The cable constants, the cell models and the grid; defaults from @p defaults.
    void declare_cable_entries(dealii::ParameterHandler &prm, const FibreParameters &defaults)
    {
      prm.declare_entry("Intracellular conductivity",
                        entry_text(defaults.cable.sigma_i),
                        Double(0),
                        "sigma_i (mS/mm) of the 1D bidomain equations; the monodomain cable uses "
                        "sigma_i sigma_e / (sigma_i + sigma_e). doc/model.md section 5.");
      prm.declare_entry("Extracellular conductivity",
                        entry_text(defaults.cable.sigma_e),
                        Double(0),
                        "sigma_e (mS/mm). doc/model.md section 5.");
      prm.declare_entry(
        "Surface to volume ratio",
        entry_text(defaults.cable.A_m),
        Double(0),
        "A_m (1/mm), membrane area per volume (fibre diameter 80 um). doc/model.md section 5.");
      prm.declare_entry(
        "Cell model fast",
        entry_text(defaults.cell_model_fast),
        Anything(),
        "Cell model of fast-twitch fibres: shorten-fast, shorten-slow, "
        "hodgkin-huxley, or a CellML 1.0/1.1 file (name ending in .cellml, relative "
        "to the parameter file's folder), evaluated by the interpreter (slower than the "
        "built-in models; explicit steps, so a smaller Cell time step may be "
        "needed). Coupled runs need the crossbridge states A_1 and A_2. doc/model.md "
        "section 4.");
      prm.declare_entry(
        "Cell model slow",
        entry_text(defaults.cell_model_slow),
        Anything(),
        "Cell model of slow-twitch fibres, as Cell model fast. doc/model.md section 4.");
      prm.declare_entry("Membrane capacitance fast",
                        entry_text(defaults.C_m_fast),
                        Double(0),
                        "C_m (uF/mm^2) of fast-twitch fibres; replaces the cell model's own C_m "
                        "(converted to uF/cm^2). doc/model.md section 5.");
      prm.declare_entry("Membrane capacitance slow",
                        entry_text(defaults.C_m_slow),
                        Double(0),
                        "C_m (uF/mm^2) of slow-twitch fibres. doc/model.md section 5.");
      prm.declare_entry(
        "Points per mm",
        entry_text(defaults.points_per_mm),
        Double(1),
        "Grid resolution along the fibres (points per mm; h = 1/value). At least 1. "
        "doc/model.md sections 2 and 5.");
    }

    /// The stimulus of one firing.
    void declare_stimulus_entries(dealii::ParameterHandler &prm, const FibreParameters &defaults)
    {
      prm.declare_entry(
        "Stimulus current",
        entry_text(defaults.stimulus.current),
        Double(0),
        "Stimulus current density per membrane area (uA/mm^2) at the innervation point "
        "while a firing is applied; the monodomain source is A_m times it. The default "
        "elicits exactly one action potential per firing at 2 to 128 points per mm "
        "(tests/fiber). doc/model.md section 5, Decision.");
      prm.declare_entry("Stimulus duration",
                        entry_text(defaults.stimulus.duration),
                        Double(0),
                        "Duration of the stimulus of one firing (ms). doc/model.md section 5.");
      prm.declare_entry(
        "Stimulated length",
        entry_text(defaults.stimulus.length),
        Double(0),
        "Length of fibre centred on its midpoint over which the stimulus is applied (mm); "
        "the nodal weights are the overlap of each hat function with it, so the injected "
        "charge does not depend on h. doc/model.md section 5, Decision.");
    }

    /// The time integration: method, splitting, steps, latent blocks, tolerances.
    void declare_numerics_entries(dealii::ParameterHandler &prm, const FibreParameters &defaults)
    {
      prm.declare_entry(
        "Time integration",
        cell::name_of(time_methods, defaults.numerics.method),
        Selection("fast|reference"),
        "fast: operator splitting with a vectorized cell step and an implicit tridiagonal "
        "diffusion step; reference: CVODE BDF on the whole semi-discrete system. "
        "doc/model.md section 5.");
      prm.declare_entry("Splitting",
                        cell::name_of(splittings, defaults.numerics.splitting),
                        Selection("strang|godunov"),
                        "Operator splitting of the fast path: godunov (cell step, then diffusion "
                        "step) or strang (half cell steps around the diffusion step). At the same "
                        "cost (one cell step per 0.005 ms) godunov is the more accurate here "
                        "(src/fiber/README.md). doc/model.md section 5.");
      prm.declare_entry(
        "Diffusion scheme",
        cell::name_of(diffusion_schemes, defaults.numerics.diffusion),
        Selection("crank-nicolson|backward-euler"),
        "Implicit scheme of the diffusion step of the fast path. doc/model.md section 5.");
      prm.declare_entry("Mass matrix",
                        cell::name_of(mass_matrices, defaults.numerics.mass),
                        Selection("consistent|lumped"),
                        "Mass matrix of the linear finite elements. doc/model.md section 5.");
      prm.declare_entry(
        "Time step",
        entry_text(defaults.numerics.time_step),
        Double(0),
        "Splitting time step of the fast path (ms); the reference path samples its "
        "solution at this step for the upstroke detection. doc/model.md section 5.");
      prm.declare_entry(
        "Cell time step",
        entry_text(defaults.numerics.cell_time_step),
        Double(0),
        "Largest step of the cell model's fast scheme (ms); a splitting sub-step takes as "
        "many equal cell steps as this requires. The default is one cell step per splitting "
        "step; Shorten's scheme is stable to about 0.02 ms (src/cell/README.md). doc/model.md "
        "sections 4 and 5.");
      prm.declare_entry(
        "Cell scheme",
        entry_text(defaults.numerics.cell_scheme),
        Selection("rush-larsen-heun|rush-larsen-euler"),
        "Fast scheme of the cell step (src/cell/integrators.h): second-order Heun or "
        "first-order Euler, exponential for the gating variables, linearly implicit "
        "for the stiff Ca2+ exchanges.");
      prm.declare_entry(
        "Cell precision",
        entry_text(defaults.numerics.cell_precision),
        Selection("auto|single|double"),
        "What the cell step computes in: single (floats, twice the SIMD lanes; the states and "
        "the diffusion stay double, and each step's increments are added in double; for the "
        "built-in Shorten and Hodgkin-Huxley models), double, or auto: single where the cell "
        "model has a single-precision kernel, double for a CellML model. Single follows double "
        "to 1e-7 of the A_2 peak along a fibre and is 1.9 times faster per cell step "
        "(src/cell/README.md, Single precision).");
      prm.declare_entry(
        "Rest time step",
        entry_text(defaults.numerics.rest_time_step),
        Double(0),
        "Cell step of the quiescent parts of a fibre (ms): blocks of 32 nodes whose max "
        "|dV/dt| is below Rest threshold and that carry no stimulus take their cell steps "
        "this long (the diffusion keeps Time step), and a wholly quiescent fibre takes "
        "splitting steps this long. Equal to Time step switches it off. The default keeps a "
        "fibre's mean A_2 within 1e-3 of its peak of the fibre without latent blocks; Shorten's "
        "scheme is stable at rest up to about 0.1 ms (src/fiber/README.md).");
      prm.declare_entry(
        "Rest threshold",
        entry_text(defaults.numerics.rest_threshold),
        Double(0),
        "max |dV/dt| (mV/ms) below which a block of a fibre (or the whole fibre) "
        "counts as quiescent: far below the upstroke (hundreds of mV/ms); at 5 mV/ms "
        "the latent blocks change A_2 by 1e-4 of its peak, less than the error of "
        "the splitting itself (src/fiber/README.md).");
      prm.declare_entry("Reference relative tolerance",
                        entry_text(defaults.numerics.reference_rtol),
                        Double(0),
                        "CVODE relative tolerance of the reference path.");
      prm.declare_entry("Reference absolute tolerance",
                        entry_text(defaults.numerics.reference_atol),
                        Double(0),
                        "CVODE absolute tolerance of the reference path (in each state's unit).");
      prm.declare_entry(
        "Upstroke threshold",
        entry_text(defaults.numerics.upstroke_threshold),
        Double(0),
        "dV/dt (mV/ms) above which a node is in an upstroke; the time of the maximum "
        "dV/dt of each upstroke is its activation time, from which the conduction "
        "velocity is measured. doc/model.md section 5.");
    }
  } // namespace

  void FibreParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    // The defaults are those of a default-constructed FibreParameters (its initializers).
    const FibreParameters defaults;
    prm.enter_subsection("Fibres");
    declare_cable_entries(prm, defaults);
    declare_stimulus_entries(prm, defaults);
    declare_numerics_entries(prm, defaults);
    prm.leave_subsection();
  }

  void FibreParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Fibres");
    cable.sigma_i     = prm.get_double("Intracellular conductivity");
    cable.sigma_e     = prm.get_double("Extracellular conductivity");
    cable.A_m         = prm.get_double("Surface to volume ratio");
    cell_model_fast   = prm.get("Cell model fast");
    cell_model_slow   = prm.get("Cell model slow");
    C_m_fast          = prm.get_double("Membrane capacitance fast");
    C_m_slow          = prm.get_double("Membrane capacitance slow");
    cable.C_m         = C_m_fast;
    points_per_mm     = prm.get_double("Points per mm");
    stimulus.current  = prm.get_double("Stimulus current");
    stimulus.duration = prm.get_double("Stimulus duration");
    stimulus.length   = prm.get_double("Stimulated length");
    numerics.method =
      cell::value_named(time_methods, prm.get("Time integration"), "time integration");
    numerics.splitting = cell::value_named(splittings, prm.get("Splitting"), "splitting");
    numerics.diffusion =
      cell::value_named(diffusion_schemes, prm.get("Diffusion scheme"), "diffusion scheme");
    numerics.mass      = cell::value_named(mass_matrices, prm.get("Mass matrix"), "mass matrix");
    numerics.time_step = prm.get_double("Time step");
    numerics.cell_time_step     = prm.get_double("Cell time step");
    numerics.cell_scheme        = prm.get("Cell scheme");
    numerics.cell_precision     = prm.get("Cell precision");
    numerics.rest_time_step     = prm.get_double("Rest time step");
    numerics.rest_threshold     = prm.get_double("Rest threshold");
    numerics.reference_rtol     = prm.get_double("Reference relative tolerance");
    numerics.reference_atol     = prm.get_double("Reference absolute tolerance");
    numerics.upstroke_threshold = prm.get_double("Upstroke threshold");
    prm.leave_subsection();
    if (!(numerics.time_step > 0) || !(numerics.cell_time_step > 0))
      throw InputError("Fibres/Time step and Fibres/Cell time step must be > 0 ms");
    if (numerics.rest_time_step < numerics.time_step)
      throw InputError("Fibres/Rest time step (" + std::to_string(numerics.rest_time_step) +
                       " ms) must be >= Fibres/Time step (" + std::to_string(numerics.time_step) +
                       " ms)");
  }
} // namespace musculus::fiber
