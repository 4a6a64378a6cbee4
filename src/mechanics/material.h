#pragma once

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace musculus::mechanics
{
  struct MechanicsParameters;

  /**
   * A normalized force-length relation of the fibres (SPEC.md section 7), with its derivative:
   * active: f(lambda) = max(0, a2 x^2 + a1 x + a0), x = lambda / lambda_opt, zero outside
   * [x_min, x_max]; passive: f(lambda) = scale (exp(rate (lambda - 1)) - 1) for lambda > 1, else 0.
   */
  struct ForceLength
  {
    double lambda_opt = 1.0;
    double a2 = -6.25, a1 = 12.5, a0 = -5.25;
    double x_min = 0.6, x_max = 1.4;
    double passive_scale = 0.05, passive_rate = 6.6;

    /// f_active(lambda) and its derivative d f_active / d lambda.
    double active(double lambda, double *derivative = nullptr) const;
    /// f_passive(lambda) and its derivative.
    double passive(double lambda, double *derivative = nullptr) const;
  };

  /**
   * The force-velocity relation of the active fibre stress (Hill 1938), a multiplier f_V(v) of
   * S_active with v = (d lambda / dt) / (lambda_opt v_max), the fibre's stretch rate in maximal
   * shortening velocities (v < 0 shortening):
   *  - shortening, Hill's hyperbola: f_V = (1 + v) / (1 - v / k) for -1 <= v <= 0, 0 below -1;
   *  - lengthening: f_V = (f_ecc v + c) / (v + c), rising to f_ecc, with c = (f_ecc - 1) / (1 +
   *    1/k) so that the slope at v = 0 is that of the hyperbola (f_V is C^1).
   * Not part of SPEC.md (doc/mechanics.md, "Force-velocity"): it is what keeps active fibres on
   * the descending limb of f_active from stretching without resistance.
   */
  struct ForceVelocity
  {
    bool enabled     = false;
    double v_max     = 10.0; ///< maximal shortening velocity, optimal lengths per second
    double curvature = 0.25; ///< Hill's a / F_0 (k)
    double f_ecc     = 1.8;  ///< limit of f_V in fast lengthening

    /// f_V(v) and its derivative d f_V / d v.
    double value(double v, double *derivative = nullptr) const;
  };

  /**
   * The fibre stretch at the end of the previous increment and the increment's length, the
   * history the force-velocity relation needs at a point. time_step = 0: quasi-static, f_V = 1.
   */
  struct StretchHistory
  {
    double lambda_previous = 1.0;
    double time_step       = 0.0; ///< s
  };

  /**
   * Every constant of the muscle material law in musculus units (stresses in MPa, concentrations in
   * uM). SPEC.md quotes c1, c2 in kPa: from() converts them, the only place where that happens.
   */
  struct MaterialConstants
  {
    double c1         = 6.352e-13; ///< MPa
    double c2         = 3.627e-3;  ///< MPa
    double sigma_pass = 0.03;      ///< sigma_pass^ff, MPa
    double sigma_ten  = 0.03;      ///< sigma_ten^ff, MPa
    ForceLength force_length;
    ForceVelocity force_velocity;
    bool multiscale = false;     ///< active term from A_1, A_2 (SPEC.md section 8) instead of alpha
    double c_trop   = 140.0;     ///< uM
    std::vector<double> A2_max;  ///< per fibre type, uM
    std::vector<double> A2_rest; ///< per fibre type, uM
    bool subtract_rest_A2 = false;

    /// The constants of the parameter file, c1 and c2 converted from kPa to MPa; checked.
    static MaterialConstants from(const MechanicsParameters &parameters);
    /// Throws InputError naming the constant if one is not positive (or inconsistent).
    void check() const;
    /// The largest stress constant (MPa), a scale for residual norms.
    double stress_scale() const;
  };

  /**
   * The active input of the law at one quadrature point: alpha for the prescribed-activation law,
   * A_1, A_2 (uM) and the fibre type (index into A2_max, A2_rest) for the multi-scale law.
   */
  struct ActiveState
  {
    double alpha            = 0.0;
    double A_1              = 0.0;
    double A_2              = 0.0;
    unsigned int fibre_type = 0;
  };

  /// What the law returns at one point: stress, its consistent tangent, and derived scalars for
  /// output.
  struct StressState
  {
    dealii::SymmetricTensor<2, 3> S;     ///< second Piola-Kirchhoff stress (MPa)
    dealii::SymmetricTensor<4, 3> dS_dC; ///< dS/dC at fixed p (so dS = dS_dC : dC, dC = 2 dE)
    dealii::SymmetricTensor<2, 3> dS_dp; ///< dS/dp = -J C^{-1}
    double J                    = 1.0;   ///< sqrt(I3) = det F
    double lambda               = 1.0;   ///< fibre stretch sqrt(I4) (1 without fibres)
    double passive_fibre_stress = 0.0;   ///< sigma_pass^ff f_passive(lambda) (MPa)
    double active_fibre_stress  = 0.0;   ///< T f_active(lambda) f_V, T from active_stress() (MPa)
  };

  /**
   * The incompressible transversely isotropic muscle law at a quadrature point (SPEC.md sections 7,
   * 8): \f[ S = c_1 I + c_2 (I_1 I - C) - p \sqrt{I_3} C^{-1}
   *       + \frac{\sigma_{pass}^{ff}}{I_4} f_{passive}(\lambda) a_0 \otimes a_0 + S_{active} \f]
   * with S_active = alpha (sigma_ten^ff / I4) f_active(lambda) a0 (x) a0 (prescribed activation,
   * Eq. 11 of the original) or \f[ S_{active} = \Big[\frac{A_1 + A_2}{c_{trop}}
   * \frac{\sigma_{pass}^{ff}}{I_4}
   *     + \frac{A_2}{A_2^{max}} \frac{\sigma_{ten}^{ff}}{I_4}\Big] f_{active}(\lambda) a_0 \otimes
   * a_0 \f] (multi-scale, SPEC.md section 8; optionally (A_2 - A_2^rest)/(A_2^max - A_2^rest) for
   * A_2/A_2^max), multiplied by f_V of ForceVelocity when that is enabled and a time step is
   * given. Knows nothing of DoFs: C, a0, p, the active state and the stretch history in, S and
   * dS/dC out.
   */
  class MuscleMaterial
  {
  public:
    /// Keeps a copy of @p constants (checked).
    explicit MuscleMaterial(const MaterialConstants &constants);

    /**
     * S and its tangent at right Cauchy-Green tensor @p C, unit reference fibre direction @p a0
     * (the zero vector for passive tissue: matrix law only), pressure @p p (MPa); @p history gives
     * the stretch rate of the force-velocity relation (the default: none, f_V = 1).
     */
    StressState evaluate(const dealii::SymmetricTensor<2, 3> &C,
                         const dealii::Tensor<1, 3> &a0,
                         double p,
                         const ActiveState &active,
                         const StretchHistory &history = {}) const;

    /**
     * The stress T (MPa) with S_active = T f_active(lambda) / I4 a0 (x) a0: alpha sigma_ten^ff, or
     * (A_1 + A_2)/c_trop sigma_pass^ff + A_2/A_2^max sigma_ten^ff (SPEC.md section 8).
     */
    double active_stress(const ActiveState &active) const;

    const MaterialConstants &constants() const { return c; }

  private:
    MaterialConstants c;
  };
} // namespace musculus::mechanics
