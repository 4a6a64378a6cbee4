#include "fiber/parameters.h"

#include "io/input_error.h"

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

  void FibreParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Fibres");
    prm.declare_entry("Intracellular conductivity",
                      "0.893",
                      Patterns::Double(0),
                      "sigma_i (mS/mm) of the 1D bidomain equations; the monodomain cable uses "
                      "sigma_i sigma_e / (sigma_i + sigma_e). SPEC.md section 5.");
    prm.declare_entry("Extracellular conductivity",
                      "0.67",
                      Patterns::Double(0),
                      "sigma_e (mS/mm). SPEC.md section 5.");
    prm.declare_entry(
      "Surface to volume ratio",
      "50",
      Patterns::Double(0),
      "A_m (1/mm), membrane area per volume (fibre diameter 80 um). SPEC.md section 5.");
    prm.declare_entry("Cell model fast",
                      "shorten-fast",
                      Patterns::Anything(),
                      "Cell model of fast-twitch fibres: shorten-fast, shorten-slow, "
                      "hodgkin-huxley, or a CellML 1.0/1.1 file (name ending in .cellml, relative "
                      "to the working directory), evaluated by the interpreter (slower than the "
                      "built-in models; explicit steps, so a smaller Cell time step may be "
                      "needed). Coupled runs need the crossbridge states A_1 and A_2. SPEC.md "
                      "section 4.");
    prm.declare_entry("Cell model slow",
                      "shorten-slow",
                      Patterns::Anything(),
                      "Cell model of slow-twitch fibres, as Cell model fast. SPEC.md section 4.");
    prm.declare_entry("Membrane capacitance fast",
                      "0.01",
                      Patterns::Double(0),
                      "C_m (uF/mm^2) of fast-twitch fibres; replaces the cell model's own C_m "
                      "(converted to uF/cm^2). SPEC.md section 5.");
    prm.declare_entry("Membrane capacitance slow",
                      "0.0058",
                      Patterns::Double(0),
                      "C_m (uF/mm^2) of slow-twitch fibres. SPEC.md section 5.");
    prm.declare_entry("Points per mm",
                      "16",
                      Patterns::Double(1),
                      "Grid resolution along the fibres (points per mm; h = 1/value). At least 1. "
                      "SPEC.md sections 2 and 5.");
    prm.declare_entry(
      "Stimulus current",
      "50",
      Patterns::Double(0),
      "Stimulus current density per membrane area (uA/mm^2) at the innervation point "
      "while a firing is applied; the monodomain source is A_m times it. The default "
      "elicits exactly one action potential per firing at 2 to 128 points per mm "
      "(tests/fiber). SPEC.md section 5, Decision.");
    prm.declare_entry("Stimulus duration",
                      "0.1",
                      Patterns::Double(0),
                      "Duration of the stimulus of one firing (ms). SPEC.md section 5.");
    prm.declare_entry(
      "Stimulated length",
      "0.5",
      Patterns::Double(0),
      "Length of fibre centred on its midpoint over which the stimulus is applied (mm); "
      "the nodal weights are the overlap of each hat function with it, so the injected "
      "charge does not depend on h. SPEC.md section 5, Decision.");
    prm.declare_entry(
      "Time integration",
      "fast",
      Patterns::Selection("fast|reference"),
      "fast: operator splitting with a vectorized cell step and an implicit tridiagonal "
      "diffusion step; reference: CVODE BDF on the whole semi-discrete system. "
      "SPEC.md section 5.");
    prm.declare_entry("Splitting",
                      "godunov",
                      Patterns::Selection("strang|godunov"),
                      "Operator splitting of the fast path: godunov (cell step, then diffusion "
                      "step) or strang (half cell steps around the diffusion step). At the same "
                      "cost (one cell step per 0.005 ms) godunov is the more accurate here "
                      "(src/fiber/README.md). SPEC.md section 5.");
    prm.declare_entry("Diffusion scheme",
                      "crank-nicolson",
                      Patterns::Selection("crank-nicolson|backward-euler"),
                      "Implicit scheme of the diffusion step of the fast path. SPEC.md section 5.");
    prm.declare_entry("Mass matrix",
                      "consistent",
                      Patterns::Selection("consistent|lumped"),
                      "Mass matrix of the linear finite elements. SPEC.md section 5.");
    prm.declare_entry("Time step",
                      "0.005",
                      Patterns::Double(0),
                      "Splitting time step of the fast path (ms); the reference path samples its "
                      "solution at this step for the upstroke detection. SPEC.md section 5.");
    prm.declare_entry(
      "Cell time step",
      "0.005",
      Patterns::Double(0),
      "Largest step of the cell model's fast scheme (ms); a splitting sub-step takes as "
      "many equal cell steps as this requires. The default is one cell step per splitting "
      "step; Shorten's scheme is stable to about 0.02 ms (src/cell/README.md). SPEC.md "
      "sections 4 and 5.");
    prm.declare_entry("Cell scheme",
                      "rush-larsen-heun",
                      Patterns::Selection("rush-larsen-heun|rush-larsen-euler"),
                      "Fast scheme of the cell step (src/cell/integrators.h): second-order Heun or "
                      "first-order Euler, exponential for the gating variables, linearly implicit "
                      "for the stiff Ca2+ exchanges.");
    prm.declare_entry(
      "Rest time step",
      "0.01",
      Patterns::Double(0),
      "Cell step of the quiescent parts of a fibre (ms): blocks of 32 nodes whose max "
      "|dV/dt| is below Rest threshold and that carry no stimulus take their cell steps "
      "this long (the diffusion keeps Time step), and a wholly quiescent fibre takes "
      "splitting steps this long. Equal to Time step switches it off. Half the stability "
      "bound of the explicit part of Shorten's scheme (src/fiber/README.md).");
    prm.declare_entry("Rest threshold",
                      "5",
                      Patterns::Double(0),
                      "max |dV/dt| (mV/ms) below which a block of a fibre (or the whole fibre) "
                      "counts as quiescent: far below the upstroke (hundreds of mV/ms); at 5 mV/ms "
                      "the latent blocks change A_2 by 1e-4 of its peak, less than the error of "
                      "the splitting itself (src/fiber/README.md).");
    prm.declare_entry("Reference relative tolerance",
                      "1e-6",
                      Patterns::Double(0),
                      "CVODE relative tolerance of the reference path.");
    prm.declare_entry("Reference absolute tolerance",
                      "1e-7",
                      Patterns::Double(0),
                      "CVODE absolute tolerance of the reference path (in each state's unit).");
    prm.declare_entry("Upstroke threshold",
                      "20",
                      Patterns::Double(0),
                      "dV/dt (mV/ms) above which a node is in an upstroke; the time of the maximum "
                      "dV/dt of each upstroke is its activation time, from which the conduction "
                      "velocity is measured. SPEC.md section 5.");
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
      prm.get("Time integration") == "reference" ? TimeMethod::reference : TimeMethod::fast;
    numerics.splitting = prm.get("Splitting") == "godunov" ? Splitting::godunov : Splitting::strang;
    numerics.diffusion = prm.get("Diffusion scheme") == "backward-euler"
                           ? DiffusionScheme::backward_euler
                           : DiffusionScheme::crank_nicolson;
    numerics.mass =
      prm.get("Mass matrix") == "lumped" ? MassMatrix::lumped : MassMatrix::consistent;
    numerics.time_step          = prm.get_double("Time step");
    numerics.cell_time_step     = prm.get_double("Cell time step");
    numerics.cell_scheme        = prm.get("Cell scheme");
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
