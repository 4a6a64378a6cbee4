#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace musculus::mechanics
{
  /**
   * The "Mechanics" subsection: material constants of the muscle law (doc/model.md sections 7, 8),
   * the Newton solver, the boundary conditions, the generated test block and the run of `musculus
   * mechanics`. Material constants are read in the units doc/model.md quotes them in (c1, c2 in
   * kPa; fibre stresses in MPa) and converted to MPa in one place, MaterialConstants::from().
   *
   * The initializers below are the only place a default is written: declare_parameters() declares
   * every entry with the value of a default-constructed MechanicsParameters.
   */
  struct MechanicsParameters
  {
    // Material (doc/model.md section 7)
    double c1_kPa         = 6.352e-10; ///< Mooney-Rivlin c1 (kPa)
    double c2_kPa         = 3.627;     ///< Mooney-Rivlin c2 (kPa)
    double sigma_pass_MPa = 0.03;      ///< sigma_pass^ff (MPa)
    double sigma_ten_MPa  = 0.25; ///< sigma_ten^ff (MPa), Narici et al. 1992 (doc/mechanics.md)
    double lambda_opt     = 1.0;  ///< optimal fibre stretch
    std::vector<double> f_active_coefficients{-6.25, 12.5, -5.25}; ///< a2, a1, a0 of f_active(x)
    double f_active_min_x           = 0.6;  ///< f_active = 0 below this x = lambda/lambda_opt
    double f_active_max_x           = 1.4;  ///< f_active = 0 above this x
    double f_passive_scale          = 0.05; ///< f_passive = scale (exp(rate (lambda-1)) - 1)
    double f_passive_rate           = 6.6;
    std::string force_velocity      = "hill"; ///< "hill" or "none" (doc/mechanics.md)
    double max_shortening_velocity  = 10.0;   ///< v_max, optimal lengths per second
    double force_velocity_curvature = 0.25;   ///< Hill's a / F_0
    double eccentric_force_limit    = 1.8;    ///< f_V in fast lengthening

    // Activation (doc/model.md sections 7, 8)
    double alpha = 1.0;           ///< uniform activation in [0,1]
    std::string activation_table; ///< CSV t_ms,alpha (empty: constant alpha)
    double c_trop_uM = 140.0;     ///< total troponin (uM), of the multi-scale law

    // Solver
    unsigned int refinements           = 0;
    double newton_tolerance            = 1e-10;
    unsigned int max_newton_iterations = 25;
    unsigned int max_step_halvings     = 6;
    bool line_search                   = true;
    std::string pressure_element       = "Q1"; ///< "Q1" or "P1disc" (doc/model.md section 7)

    // Boundary conditions and force transmission (doc/model.md section 7)
    double prescribed_displacement_mm =
      0.0; ///< of the insertion (or second end face), > 0 lengthens
    std::string force_transmission  = "tendon"; ///< "tendon", "rigid insertion" or "end faces"
    double aponeurosis_thickness_mm = 1.0;      ///< sheet thickness of aponeurosis and tendon
    double tendon_modulus_MPa       = 1200.0;   ///< along the collagen (Maganaris & Paul 1999)
    double sheet_modulus_MPa        = 12.0;     ///< isotropic in-plane modulus of the sheet
    std::vector<double> line_of_action;         ///< tendon's line of action; empty: computed

    // Mesh: "anatomy" (the Anatomy subsection: a read mesh or the TA template) or "block"
    // (generated)
    std::string mesh_source = "anatomy";

    // Generated block
    std::vector<double> block_size_mm{40.0, 10.0, 10.0};
    std::vector<unsigned int> block_elements{4, 1, 1};
    double block_bulge = 0.0; ///< fusiform: cross-section scaled by 1+bulge*sin(pi x/L)

    // Run of `musculus mechanics`
    double end_time_ms  = 0.0;
    double time_step_ms = 1.0;
    std::vector<double> force_length_stretches; ///< muscle lengths / rest length for the study
    double force_length_activation_ms = 200.0;  ///< activation time per length (0: static)

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace musculus::mechanics
