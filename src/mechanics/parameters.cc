#include "mechanics/parameters.h"

#include "io/input_error.h"
#include "io/number_format.h"

#include <deal.II/base/utilities.h>

namespace musculus::mechanics
{
  namespace
  {
    using io::entry_text;

    std::vector<double> doubles(const std::string &text)
    {
      return dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(text));
    }

    /// The material constants of the muscle law (doc/model.md section 7).
    void declare_material(dealii::ParameterHandler &prm, const MechanicsParameters &d)
    {
      using namespace dealii;
      prm.declare_entry(
        "c1",
        entry_text(d.c1_kPa),
        Patterns::Double(),
        "Mooney-Rivlin constant c1 in S = c1 I + c2 (I1 I - C) - ... (kPa, must be > "
        "0). doc/model.md section 7.");
      prm.declare_entry("c2",
                        entry_text(d.c2_kPa),
                        Patterns::Double(),
                        "Mooney-Rivlin constant c2 (kPa, must be > 0). doc/model.md section 7.");
      prm.declare_entry(
        "Sigma pass ff",
        entry_text(d.sigma_pass_MPa),
        Patterns::Double(),
        "Passive fibre stress scale sigma_pass^ff (MPa, > 0). doc/model.md sections 7, 8.");
      prm.declare_entry(
        "Sigma ten ff",
        entry_text(d.sigma_ten_MPa),
        Patterns::Double(),
        "Maximal active (tetanic) fibre stress sigma_ten^ff (MPa, > 0): the specific tension of "
        "human muscle, 0.25 MPa (250 +- 19 kN/m^2, Narici, Landoni & Minetti 1992, Eur J Appl "
        "Physiol 65:438). The seed prints 0.03 MPa (scenarios/published-parameters.prm). "
        "doc/model.md "
        "sections 7, 8.");
      prm.declare_entry(
        "Optimal stretch",
        entry_text(d.lambda_opt),
        Patterns::Double(),
        "lambda_opt in x = lambda/lambda_opt of f_active (1, > 0). doc/model.md section 7.");
      prm.declare_entry(
        "Active force-length coefficients",
        entry_text(d.f_active_coefficients),
        Patterns::List(Patterns::Double(), 3, 3),
        "a2, a1, a0 of f_active(x) = max(0, a2 x^2 + a1 x + a0) (1). doc/model.md section 7.");
      prm.declare_entry("Active force-length range",
                        entry_text(std::vector<double>{d.f_active_min_x, d.f_active_max_x}),
                        Patterns::List(Patterns::Double(0), 2, 2),
                        "f_active is zero outside xmin <= x <= xmax (1). doc/model.md section 7.");
      prm.declare_entry(
        "Passive force-length scale",
        entry_text(d.f_passive_scale),
        Patterns::Double(0),
        "f_passive(lambda) = scale (exp(rate (lambda - 1)) - 1) for lambda > 1 (1). "
        "doc/model.md section 7.");
      prm.declare_entry("Passive force-length rate",
                        entry_text(d.f_passive_rate),
                        Patterns::Double(0),
                        "The rate in f_passive (1). doc/model.md section 7.");
    }

    /// The prescribed activation and the multi-scale law's troponin (doc/model.md sections 7, 8),
    /// the force-velocity relation (doc/mechanics.md).
    void declare_activation(dealii::ParameterHandler &prm, const MechanicsParameters &d)
    {
      using namespace dealii;
      prm.declare_entry(
        "Activation",
        entry_text(d.alpha),
        Patterns::Double(0, 1),
        "Uniform prescribed activation alpha (1) when no activation table is given. "
        "doc/model.md section 7.");
      prm.declare_entry(
        "Activation table",
        entry_text(d.activation_table),
        Patterns::Anything(),
        "CSV file with columns t_ms,alpha (linear interpolation, constant beyond the "
        "ends); empty: constant Activation.");
      prm.declare_entry(
        "Troponin concentration",
        entry_text(d.c_trop_uM),
        Patterns::Double(),
        "c_trop = T_tot of the cell model, in the multi-scale active stress of the coupled run "
        "(uM, > 0). doc/model.md section 8.");
      prm.declare_entry(
        "Force-velocity",
        entry_text(d.force_velocity),
        Patterns::Selection("hill|none"),
        "The active stress times f_V of the fibre's stretch rate (doc/mechanics.md): hill = Hill's "
        "hyperbola in shortening (Hill 1938), rising to Eccentric force limit in lengthening, the "
        "rate from the previous mechanics increment (coupled runs and time series); none = no rate "
        "dependence (doc/model.md section 7 as written). Static solves never see a rate.");
      prm.declare_entry("Maximum shortening velocity",
                        entry_text(d.max_shortening_velocity),
                        Patterns::Double(),
                        "v_max of the force-velocity relation (optimal fibre lengths per second, "
                        "> 0): 10 /s, the value of musculoskeletal models of human muscle (Zajac "
                        "1989, Crit Rev Biomed Eng 17:359).");
      prm.declare_entry("Force-velocity curvature",
                        entry_text(d.force_velocity_curvature),
                        Patterns::Double(),
                        "Hill's a / F_0 of the shortening branch (> 0; 0.25, Hill 1938, Proc R Soc "
                        "Lond B 126:136).");
      prm.declare_entry("Eccentric force limit",
                        entry_text(d.eccentric_force_limit),
                        Patterns::Double(),
                        "The limit of f_V in fast lengthening (> 1; 1.8, Katz 1939, J Physiol "
                        "96:45, as in Zajac 1989).");
    }

    /// Newton's method and the load steps.
    void declare_solver(dealii::ParameterHandler &prm, const MechanicsParameters &d)
    {
      using namespace dealii;
      prm.declare_entry(
        "Global refinements",
        entry_text(d.refinements),
        Patterns::Integer(0, 6),
        "Uniform refinements of the muscle mesh (each element split in 8 per refinement).");
      prm.declare_entry(
        "Newton tolerance",
        entry_text(d.newton_tolerance),
        Patterns::Double(1e-16, 1e-2),
        "Newton stops when |R_u| <= tol sigma_ref L^2 and |R_p| <= tol L^3 (sigma_ref the largest "
        "material stress constant, L the mesh size) (1). doc/model.md section 7.");
      prm.declare_entry("Max Newton iterations",
                        entry_text(d.max_newton_iterations),
                        Patterns::Integer(1, 1000),
                        "Newton iterations per load step before the step is halved.");
      prm.declare_entry("Max step halvings",
                        entry_text(d.max_step_halvings),
                        Patterns::Integer(0, 30),
                        "How often a load step that fails to converge is halved before the solve "
                        "stops with an error.");
      prm.declare_entry("Line search",
                        entry_text(d.line_search),
                        Patterns::Bool(),
                        "Backtracking line search on the residual norm in each Newton step.");
      prm.declare_entry(
        "Pressure element",
        d.pressure_element,
        Patterns::Selection("Q1|P1disc"),
        "The pressure of the incompressible mixed formulation, with the Q2 displacement: Q1 = "
        "trilinear and continuous (Taylor-Hood, as published); P1disc = linear in each element, "
        "discontinuous between elements, so that every element keeps its volume and the pressure "
        "can jump between muscle and passive tissue. doc/mechanics.md, \"Pressure element\".");
    }

    /// Boundary conditions and the force path (doc/model.md section 7).
    void declare_force_transmission(dealii::ParameterHandler &prm, const MechanicsParameters &d)
    {
      using namespace dealii;
      prm.declare_entry(
        "Prescribed displacement",
        entry_text(d.prescribed_displacement_mm),
        Patterns::Double(),
        "Displacement of the insertion (with end faces: of the second attachment) "
        "along the line of action (mm; > 0 lengthens); 0: isometric. doc/model.md section "
        "7.");
      prm.declare_entry(
        "Force transmission",
        entry_text(d.force_transmission),
        Patterns::Selection("tendon|rigid insertion|end faces"),
        "How force gets from the fibres to the bones (doc/model.md section 7, doc/mechanics.md): "
        "tendon "
        "(the default) = the origins held, "
        "the aponeurosis and tendon an elastic membrane on the aponeurosis faces, the insertion "
        "(the "
        "tendon's end) held; the tendon force is the reaction at the insertion. rigid insertion = "
        "the "
        "whole aponeurosis moves with the tendon's end (verification). end faces = the two end "
        "faces "
        "of the long axis held (the attachments; no aponeurosis). The faces come from the Anatomy "
        "subsection or the mesh file's physical groups.");
      prm.declare_entry(
        "Aponeurosis thickness",
        entry_text(d.aponeurosis_thickness_mm),
        Patterns::Double(),
        "Thickness t of the aponeurosis and tendon sheet (mm, > 0); its stiffness per "
        "width is t times the moduli. doc/model.md section 7.");
      prm.declare_entry(
        "Tendon modulus",
        entry_text(d.tendon_modulus_MPa),
        Patterns::Double(),
        "Young's modulus Y_t of the sheet's collagen along the tendon's line of action "
        "(MPa, > 0): human tibialis anterior tendon 1.2 GPa at maximal load (Maganaris "
        "& Paul 1999, J Physiol 521:307). doc/model.md section 7.");
      prm.declare_entry(
        "Aponeurosis sheet modulus",
        entry_text(d.sheet_modulus_MPa),
        Patterns::Double(),
        "Isotropic in-plane modulus Y_s of the sheet across the collagen and in shear "
        "(MPa, > 0; a choice: 1 % of the tendon modulus). doc/model.md section 7.");
      prm.declare_entry("Tendon line of action",
                        entry_text(d.line_of_action),
                        Patterns::List(Patterns::Double(), 0, 3),
                        "Unit vector (x, y, z) of the tendon's line of action, from the insertion "
                        "towards the origins; empty: from the insertion's centroid to the origins' "
                        "centroid. Sets the collagen direction of the sheet and the reported force "
                        "component. doc/model.md section 7.");
    }

    /// The muscle of `musculus mechanics` and its run.
    void declare_mesh_and_run(dealii::ParameterHandler &prm, const MechanicsParameters &d)
    {
      using namespace dealii;
      prm.declare_entry(
        "Mesh",
        entry_text(d.mesh_source),
        Patterns::Selection("anatomy|block"),
        "The muscle of `musculus mechanics`: anatomy = the mesh of the Anatomy subsection (a file "
        "or "
        "the built-in TA template); block = the generated block below (doc/model.md section 1).");
      prm.declare_entry("Block size",
                        entry_text(d.block_size_mm),
                        Patterns::List(Patterns::Double(0), 3, 3),
                        "Length, width and height of the generated muscle block (mm), used when no "
                        "muscle mesh is given; fibres along its length.");
      prm.declare_entry("Block elements",
                        entry_text(d.block_elements),
                        Patterns::List(Patterns::Integer(1, 1000), 3, 3),
                        "Elements of the generated block along length, width, height.");
      prm.declare_entry("Block bulge",
                        entry_text(d.block_bulge),
                        Patterns::Double(0, 2),
                        "Fusiform shape of the generated block: cross-section scaled by 1 + bulge "
                        "sin(pi x / L) (1).");
      prm.declare_entry("End time",
                        entry_text(d.end_time_ms),
                        Patterns::Double(0),
                        "End of the time series of `musculus mechanics` (ms); 0: one solve.");
      prm.declare_entry("Time step",
                        entry_text(d.time_step_ms),
                        Patterns::Double(1e-6),
                        "Mechanics increment (ms). doc/model.md section 10.");
      prm.declare_entry(
        "Force-length stretches",
        entry_text(d.force_length_stretches),
        Patterns::List(Patterns::Double(0.1, 3)),
        "Muscle lengths relative to the rest length for the force-length study "
        "(passive and active isometric force); empty: no study. doc/model.md section 7.");
      prm.declare_entry(
        "Force-length activation time",
        entry_text(d.force_length_activation_ms),
        Patterns::Double(0),
        "Force-length study: at each length alpha rises from 0 to Activation over the "
        "first quarter of this time (ms, in steps of Time step) and is held; the "
        "active force is read at its end. Every length starts from the reference "
        "state. Time lets the force-velocity relation hold the fibres past "
        "lambda_opt (doc/mechanics.md); 0: one static solve per length (no rate).");
    }
  } // namespace

  void MechanicsParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    const MechanicsParameters defaults{};
    prm.enter_subsection("Mechanics");
    declare_material(prm, defaults);
    declare_activation(prm, defaults);
    declare_solver(prm, defaults);
    declare_force_transmission(prm, defaults);
    declare_mesh_and_run(prm, defaults);
    prm.leave_subsection();
  }

  void MechanicsParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Mechanics");
    c1_kPa                     = prm.get_double("c1");
    c2_kPa                     = prm.get_double("c2");
    sigma_pass_MPa             = prm.get_double("Sigma pass ff");
    sigma_ten_MPa              = prm.get_double("Sigma ten ff");
    lambda_opt                 = prm.get_double("Optimal stretch");
    f_active_coefficients      = doubles(prm.get("Active force-length coefficients"));
    const auto range           = doubles(prm.get("Active force-length range"));
    f_active_min_x             = range[0];
    f_active_max_x             = range[1];
    f_passive_scale            = prm.get_double("Passive force-length scale");
    f_passive_rate             = prm.get_double("Passive force-length rate");
    force_velocity             = prm.get("Force-velocity");
    max_shortening_velocity    = prm.get_double("Maximum shortening velocity");
    force_velocity_curvature   = prm.get_double("Force-velocity curvature");
    eccentric_force_limit      = prm.get_double("Eccentric force limit");
    alpha                      = prm.get_double("Activation");
    activation_table           = prm.get("Activation table");
    c_trop_uM                  = prm.get_double("Troponin concentration");
    refinements                = prm.get_integer("Global refinements");
    newton_tolerance           = prm.get_double("Newton tolerance");
    max_newton_iterations      = prm.get_integer("Max Newton iterations");
    max_step_halvings          = prm.get_integer("Max step halvings");
    line_search                = prm.get_bool("Line search");
    pressure_element           = prm.get("Pressure element");
    prescribed_displacement_mm = prm.get_double("Prescribed displacement");
    force_transmission         = prm.get("Force transmission");
    aponeurosis_thickness_mm   = prm.get_double("Aponeurosis thickness");
    tendon_modulus_MPa         = prm.get_double("Tendon modulus");
    sheet_modulus_MPa          = prm.get_double("Aponeurosis sheet modulus");
    line_of_action             = doubles(prm.get("Tendon line of action"));
    if (!line_of_action.empty() && line_of_action.size() != 3)
      throw InputError("Mechanics/Tendon line of action: expected three numbers (x, y, z) or "
                       "nothing, got " +
                       std::to_string(line_of_action.size()));
    mesh_source   = prm.get("Mesh");
    block_size_mm = doubles(prm.get("Block size"));
    block_elements.clear();
    for (const int n : dealii::Utilities::string_to_int(
           dealii::Utilities::split_string_list(prm.get("Block elements"))))
      block_elements.push_back(n);
    block_bulge                = prm.get_double("Block bulge");
    end_time_ms                = prm.get_double("End time");
    time_step_ms               = prm.get_double("Time step");
    force_length_stretches     = doubles(prm.get("Force-length stretches"));
    force_length_activation_ms = prm.get_double("Force-length activation time");
    prm.leave_subsection();
  }
} // namespace musculus::mechanics
