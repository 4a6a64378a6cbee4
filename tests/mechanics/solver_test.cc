// Verification of the quasi-static Q2-Q1 solver against analytic solutions (doc/model.md section
// 7).
#include "approx.h"
#include "io/input_error.h"
#include "mechanics/geometry.h"
#include "mechanics/parameters.h"
#include "mechanics/solver.h"

#include <cmath>
#include <cstdio>
#include <iostream>

using namespace musculus;
using namespace musculus::mechanics;
using dealii::Point;
using dealii::Tensor;
using musculus::testing::approx;

namespace
{
  /// The default law at the printed sigma_ten^ff = 0.03 MPa, the value these checks were stated
  /// for (the default 0.25 MPa puts the isometric block deeper into the descending limb).
  MaterialConstants default_constants()
  {
    MaterialConstants c = MaterialConstants::from(MechanicsParameters());
    c.sigma_ten         = 0.03;
    return c;
  }

  SolverSettings settings(const unsigned int refinements = 0)
  {
    SolverSettings s;
    s.refinements = refinements;
    return s;
  }

  Tensor<1, 3> along(const unsigned int d, const double value)
  {
    Tensor<1, 3> t;
    t[d] = value;
    return t;
  }

  /// Unit cube, x- face (first attachment) u_x = 0, y- u_y = 0, z- u_z = 0, x+ face u_x = lambda
  /// - 1.
  void uniaxial_conditions(QuasiStaticSolver &solver, const double lambda)
  {
    DirichletCondition x0, x1, y0, z0;
    x0.boundary_id  = first_attachment_id;
    x0.components   = {{true, false, false}};
    x1.boundary_id  = second_attachment_id;
    x1.components   = {{true, false, false}};
    x1.displacement = [lambda](const Point<3> &) { return along(0, lambda - 1.0); };
    y0.boundary_id  = 2;
    y0.components   = {{false, true, false}};
    z0.boundary_id  = 4;
    z0.components   = {{false, false, true}};
    solver.set_dirichlet_conditions({x0, x1, y0, z0});
  }
} // namespace

/*
 * Uniaxial stretch of a unit cube of the incompressible law, traction-free lateral faces.
 * With F = diag(lambda, lambda^-1/2, lambda^-1/2), C = diag(lambda^2, 1/lambda, 1/lambda), J = 1,
 * I1 = lambda^2 + 2/lambda, and the fibres along x (I4 = lambda^2):
 *   S_yy = c1 + c2 (I1 - 1/lambda) - p lambda = 0    =>   p = (c1 + c2 (lambda^2 + 1/lambda)) /
 * lambda S_xx = c1 + c2 (I1 - lambda^2) - p / lambda^2 + g,  g = (sigma_pass f_p + alpha sigma_ten
 * f_a)/lambda^2 = c1 (1 - lambda^-3) + c2 (lambda^-1 - lambda^-4) + g and the nominal stress (force
 * per reference area) P_xx = lambda S_xx: P = c1 (lambda - lambda^-2) + c2 (1 - lambda^-3) +
 * (sigma_pass f_p(lambda) + alpha sigma_ten f_a(lambda)) / lambda. The homogeneous solution lies in
 * the Q2-Q1 space, so the reaction must match P to solver tolerance. If this fails: the stress, the
 * pressure term, the reactions or the boundary conditions are wrong.
 */
TEST(MechanicsSolver, UniaxialStretchMatchesAnalyticNominalStress)
{
  MaterialConstants c = default_constants();
  c.c1                = 1e-3; // also exercise the c1 terms (the default 6e-13 MPa is negligible)
  for (const bool fibres : {false, true})
    for (const double alpha : {0.0, 0.3, 1.0})
      for (const double lambda : {1.2, 0.8})
        {
          // alpha = 1 at lambda = 1.2 lies on the descending limb of f_active, steeper than the
          // passive and matrix stiffness: the homogeneous state is unstable there (strain
          // softening) and Newton may find a bifurcated state, so stretch is checked at alpha = 0.3
          // and compression at 1.
          if ((!fibres && alpha > 0) || (lambda > 1 && alpha == 1.0) ||
              (lambda < 1 && alpha == 0.3))
            continue;
          auto mesh = make_block_mesh(Point<3>(1, 1, 1), {{1, 1, 1}});
          if (!fibres)
            mesh.elements[0].fibre.axis = -1;
          // The state is exact in the discrete space: converge far below the displacement check
          // (at the default tolerance 1e-10 the iterate may stop at about 1e-10 mm from it).
          SolverSettings tight   = settings();
          tight.newton_tolerance = 1e-13;
          QuasiStaticSolver solver(mesh, c, tight);
          uniaxial_conditions(solver, lambda);
          solver.set_uniform_activation(ActiveState{alpha});
          solver.solve();
          const ForceLength fl;
          double P = c.c1 * (lambda - 1 / (lambda * lambda)) + c.c2 * (1 - std::pow(lambda, -3));
          if (fibres)
            P += (c.sigma_pass * fl.passive(lambda) + alpha * c.sigma_ten * fl.active(lambda)) /
                 lambda;
          const auto forces = solver.attachment_forces();
          EXPECT_TRUE(approx(forces[1].along_line, P, 1e-11, 1e-8))
            << "fibres " << fibres << " alpha " << alpha << " lambda " << lambda;
          EXPECT_TRUE(approx(forces[0].along_line, P, 1e-11, 1e-8));
          // Lateral contraction lambda^-1/2 at every Gauss point.
          const auto values = solver.point_values();
          for (std::size_t i = 0; i < values.size(); ++i)
            EXPECT_TRUE(approx(values[i].u[1],
                               (1 / std::sqrt(lambda) - 1) * solver.gauss_points()[i].X[1],
                               1e-10));
          EXPECT_LT(solver.max_volume_change(), 1e-8);
        }
}

/*
 * The force-velocity relation in the solver: the cube of the test above, fibres along x, alpha =
 * 0.8, stretched from lambda_0 = 1 (a static solve) to lambda_1 = 1.01 in dt = 2 ms and back to
 * lambda_2 = 0.995 in the next 2 ms. The state stays homogeneous, so the nominal stress is the
 * uniaxial one with the active term times f_V(v_k), v_k = (lambda_k - lambda_{k-1}) / (dt v_max)
 * (lengthening, then shortening). The second step is also solved by a new solver restored from the
 * first one's saved state, which must give the same force. If this fails: the rate is not taken
 * from the previous increment, the solver ignores its time step, or save/restore loses the history.
 */
TEST(MechanicsSolver, ForceVelocityInAUniaxialRamp)
{
  MaterialConstants c = default_constants();
  c.sigma_ten         = 0.25;
  ASSERT_TRUE(c.force_velocity.enabled);
  const auto mesh        = make_block_mesh(Point<3>(1, 1, 1), {{1, 1, 1}});
  SolverSettings tight   = settings();
  tight.newton_tolerance = 1e-13;
  const double alpha = 0.8, dt = 2e-3;
  const auto nominal = [&](const double lambda, const double f_V) {
    const ForceLength fl;
    return c.c1 * (lambda - 1 / (lambda * lambda)) + c.c2 * (1 - std::pow(lambda, -3)) +
           (c.sigma_pass * fl.passive(lambda) + alpha * c.sigma_ten * fl.active(lambda) * f_V) /
             lambda;
  };
  QuasiStaticSolver solver(mesh, c, tight);
  solver.set_uniform_activation(ActiveState{alpha});
  uniaxial_conditions(solver, 1.0);
  solver.solve(); // static: no time step yet
  EXPECT_TRUE(approx(solver.attachment_forces()[1].along_line, nominal(1.0, 1.0), 1e-11, 1e-9));
  solver.set_time_step(dt);
  double lambda_previous = 1.0;
  SolverState saved;
  for (const double lambda : {1.01, 0.995})
    {
      uniaxial_conditions(solver, lambda);
      solver.solve();
      const double v   = (lambda - lambda_previous) / (dt * c.force_velocity.v_max);
      const double f_V = c.force_velocity.value(v);
      EXPECT_TRUE(std::abs(f_V - 1.0) > 0.1) << "the rate is too small to be seen";
      EXPECT_TRUE(
        approx(solver.attachment_forces()[1].along_line, nominal(lambda, f_V), 1e-11, 1e-9))
        << "lambda " << lambda << " v " << v;
      if (lambda > 1.0)
        saved = solver.save_state();
      else
        {
          QuasiStaticSolver restored(mesh, c, tight);
          restored.set_uniform_activation(ActiveState{alpha});
          uniaxial_conditions(restored, 1.01);
          restored.restore_state(saved); // with the time step it was saved with
          EXPECT_TRUE(approx(restored.attachment_forces()[1].along_line,
                             nominal(1.01, c.force_velocity.value(0.01 / (dt * 10.0))),
                             1e-11,
                             1e-9));
          uniaxial_conditions(restored, lambda);
          restored.solve();
          EXPECT_TRUE(approx(restored.attachment_forces()[1].along_line,
                             solver.attachment_forces()[1].along_line,
                             1e-12,
                             1e-12));
        }
      lambda_previous = lambda;
    }
}

/*
 * Patch test: a homogeneous deformation u = (F - I) X with det F = 1 prescribed on the whole
 * boundary of a distorted (curved tri-quadratic) 2x2x2 mesh of the matrix material, pressure pinned
 * at one node (P1disc: the constant mode of one cell): with either pressure element the solution
 * must be exactly u = (F - I) X and p = p0 everywhere (the isoparametric Q2 space contains linear
 * fields, both pressure spaces the constants). If this fails, the mapping, the assembly or the
 * constraints are inconsistent.
 */
TEST(MechanicsSolver, PatchTestOnDistortedMesh)
{
  const auto distortion = [](const Point<3> &X) {
    const double s = 0.08 * std::sin(M_PI * X[0]) * std::sin(M_PI * X[1]) * std::sin(M_PI * X[2]);
    return Point<3>(X[0] + s, X[1] - 0.7 * s, X[2] + 0.5 * s);
  };
  auto mesh = make_block_mesh(Point<3>(1, 1, 1), {{2, 2, 2}}, distortion);
  for (auto &e : mesh.elements)
    e.fibre.axis = -1;
  for (const PressureElement element :
       {PressureElement::continuous_q1, PressureElement::discontinuous_p1})
    {
      SCOPED_TRACE(element == PressureElement::continuous_q1 ? "Q1" : "P1disc");
      SolverSettings s = settings();
      s.pressure       = element;
      QuasiStaticSolver solver(mesh, default_constants(), s);
      Tensor<2, 3> F;
      F[0][0] = 1.1, F[0][1] = 0.1, F[1][1] = 1 / 1.1, F[1][2] = 0.05, F[2][2] = 1.0;
      const Tensor<2, 3> H = F - dealii::unit_symmetric_tensor<3>();
      std::vector<DirichletCondition> all;
      for (const dealii::types::boundary_id id : {first_attachment_id, second_attachment_id})
        all.push_back(
          DirichletCondition{id, {{true, true, true}}, [H](const Point<3> &X) { return H * X; }});
      for (const dealii::types::boundary_id id : {2, 3, 4, 5})
        all.push_back(DirichletCondition{dealii::types::boundary_id(id),
                                         {{true, true, true}},
                                         [H](const Point<3> &X) { return H * X; }});
      solver.set_dirichlet_conditions(all);
      const double p0 = 0.002;
      solver.set_pressure_pin(p0);
      solver.solve();
      const auto values = solver.point_values();
      double u_error = 0, p_error = 0;
      for (std::size_t i = 0; i < values.size(); ++i)
        {
          u_error = std::max(u_error, (values[i].u - H * solver.gauss_points()[i].X).norm());
          p_error = std::max(p_error, std::abs(values[i].p - p0));
        }
      EXPECT_LT(u_error, 1e-10);
      EXPECT_LT(p_error, 1e-10);
      EXPECT_LT(solver.max_volume_change(), 1e-8);
    }
}

/*
 * What the discontinuous pressure adds (doc/mechanics.md, "Pressure element"): the constraint
 * holds in every cell, so each cell keeps its reference volume, int_K J dV = |K|, to solver
 * tolerance; the continuous Q1 pressure enforces it only in patch averages. A fusiform block
 * under full activation (the fusiform test below), with its middle half passive so that the
 * stress jumps between cells, as between the TA's muscle and its passive sheet. Measured: P1disc
 * largest relative cell volume change 5e-13; Q1 0.047. If the P1disc bound fails, the pressure
 * space is not discontinuous or the constraint is not assembled cell by cell; if the Q1 one fails,
 * the test no longer tells the two apart.
 */
TEST(MechanicsSolver, DiscontinuousPressureKeepsEveryCellVolume)
{
  const Point<3> size(40, 10, 10);
  auto mesh                   = make_block_mesh(size, {{4, 1, 1}}, fusiform(size, 0.3));
  mesh.elements[1].fibre.axis = -1;
  mesh.elements[2].fibre.axis = -1;
  double largest[2];
  for (const PressureElement element :
       {PressureElement::continuous_q1, PressureElement::discontinuous_p1})
    {
      SolverSettings s = settings();
      s.pressure       = element;
      QuasiStaticSolver solver(mesh, default_constants(), s);
      solver.set_uniform_activation(ActiveState{1.0});
      solver.solve();
      const auto values = solver.point_values();
      std::vector<double> reference(mesh.elements.size()), deformed(mesh.elements.size());
      for (std::size_t i = 0; i < values.size(); ++i)
        {
          const auto &g = solver.gauss_points()[i];
          reference[g.element] += g.JxW;
          deformed[g.element] += values[i].stress.J * g.JxW;
        }
      double &change = largest[element == PressureElement::discontinuous_p1];
      change         = 0;
      for (std::size_t e = 0; e < reference.size(); ++e)
        change = std::max(change, std::abs(deformed[e] / reference[e] - 1));
      std::cout << (element == PressureElement::continuous_q1 ? "Q1" : "P1disc")
                << ": largest relative cell volume change " << change << std::endl;
    }
  EXPECT_LT(largest[1], 1e-8);
  EXPECT_GT(largest[0], 1e-3);
}

/*
 * A block with fibres along its axis, both ends fixed, full activation: u = 0, p = c1 + 2 c2 solves
 * the problem exactly (uniform stress, traction-free sides), so the force on each end is sigma_ten
 * f_active(1) * area, and the ends balance. Zero activation gives zero force. If this fails: the
 * active term, the reactions or their sign convention are wrong.
 */
TEST(MechanicsSolver, FullActivationForceAndZeroForce)
{
  auto mesh = make_block_mesh(Point<3>(20, 10, 8), {{2, 1, 1}});
  QuasiStaticSolver solver(mesh, default_constants(), settings());
  solver.solve(); // zero activation, zero displacement
  auto forces = solver.attachment_forces();
  EXPECT_LT(forces[0].magnitude, 1e-13);
  EXPECT_LT(forces[1].magnitude, 1e-13);

  solver.set_uniform_activation(ActiveState{1.0});
  solver.solve();
  forces                = solver.attachment_forces();
  const double expected = 0.03 * ForceLength().active(1.0) * 80.0;
  EXPECT_TRUE(approx(solver.attachment_area(0), 80.0, 1e-10, 1e-12));
  EXPECT_TRUE(approx(forces[0].along_line, expected, 0, 1e-8));
  EXPECT_TRUE(approx(forces[1].along_line, expected, 0, 1e-8));
  EXPECT_LT((forces[0].vector + forces[1].vector).norm(), 1e-8 * expected);
}

/*
 * Volume conservation of the mixed formulation under full activation of a fusiform block
 * (isometric, 4 elements, refinements 0 and 1). Stated bounds:
 * - total volume: int (J - 1) dV = 0 to solver tolerance (the constant is in the Q1 pressure
 *   space);
 * - pointwise, J - 1 is enforced only weakly against the Q1 pressures, so it is a discretization
 *   error: the RMS of J - 1 must shrink under refinement and be < 0.1 at refinement 1 (measured
 *   0.149 -> 0.089), and away from the clamped ends (10 < x < 30 mm) max |J - 1| < 0.06 at
 *   refinement 1 (measured 0.21 -> 0.039);
 * - at the Gauss points next to the clamped edges (where a fixed face meets a free surface the
 *   solution is singular) and where the stretched end fibres reach the strain-softening descending
 *   limb of f_active, max |J - 1| < 0.4 at refinement 0 and < 0.25 at refinement 1 (measured 0.35,
 *   0.20); this pointwise bound is loose by nature, not by a defect of the solver.
 * If the total volume check fails, the pressure coupling is wrong; if the RMS does not shrink, the
 * discretization does not converge.
 */
TEST(MechanicsSolver, VolumeConservedUnderFullActivation)
{
  const Point<3> size(40, 10, 10);
  const auto mesh = make_block_mesh(size, {{4, 1, 1}}, fusiform(size, 0.3));
  double rms[2], interior[2], overall[2];
  for (unsigned int r = 0; r < 2; ++r)
    {
      QuasiStaticSolver solver(mesh, default_constants(), settings(r));
      solver.set_uniform_activation(ActiveState{1.0});
      solver.solve();
      double deformed = 0, sum2 = 0, V = 0;
      interior[r]       = 0;
      const auto values = solver.point_values();
      for (std::size_t i = 0; i < values.size(); ++i)
        {
          const auto &g  = solver.gauss_points()[i];
          const double e = values[i].stress.J - 1;
          deformed += values[i].stress.J * g.JxW;
          sum2 += e * e * g.JxW;
          V += g.JxW;
          if (g.X[0] > 10 && g.X[0] < 30)
            interior[r] = std::max(interior[r], std::abs(e));
        }
      rms[r]     = std::sqrt(sum2 / V);
      overall[r] = solver.max_volume_change();
      std::cout << "refinement " << r << ": volume change " << deformed - solver.volume() << " of "
                << solver.volume() << " mm^3; |J - 1|: RMS " << rms[r] << ", max " << overall[r]
                << ", max for 10 < x < 30 mm " << interior[r] << std::endl;
      EXPECT_TRUE(approx(deformed, solver.volume(), 1e-8 * solver.volume()));
      EXPECT_GT(solver.attachment_forces()[0].along_line, 0.0);
    }
  EXPECT_LT(rms[1], 0.8 * rms[0]);
  EXPECT_LT(rms[1], 0.1);
  EXPECT_LT(interior[1], 0.06);
  EXPECT_LT(overall[0], 0.4);
  EXPECT_LT(overall[1], 0.25);
}

namespace
{
  /**
   * The Newton steps of the last load step of @p r (the iterations after the last increase of
   * the residual) that are quadratic in the sense r_{k+1} <= 100 r_k^2 with r_k < 1e-2 and
   * r_{k+1} > 1e-13 (above round-off); returns the largest number of consecutive ones. Linear
   * convergence r_{k+1} = rho r_k can give at most one such step (two would need r_k >= 1e-2).
   */
  unsigned int consecutive_quadratic_steps(const std::vector<double> &r)
  {
    std::size_t start = 0;
    for (std::size_t k = 1; k < r.size(); ++k)
      if (!(r[k] < r[k - 1]))
        start = k;
    unsigned int run = 0, best = 0;
    std::cout << "last load step: r_k+1 / r_k^2 =";
    for (std::size_t k = start; k + 1 < r.size(); ++k)
      {
        std::cout << " " << r[k + 1] / (r[k] * r[k]);
        const bool quadratic = r[k] < 1e-2 && r[k + 1] > 1e-13 && r[k + 1] <= 100 * r[k] * r[k];
        run                  = quadratic ? run + 1 : 0;
        best                 = std::max(best, run);
      }
    std::cout << std::endl;
    return best;
  }
} // namespace

/*
 * Quadratic convergence of Newton with the consistent tangent: near the solution r_{k+1} <= C r_k^2
 * with a constant C, shown on two consecutive steps (see consecutive_quadratic_steps()), for a
 * stretched fusiform block at activation 0.3 (passive fibre term on; measured C = 13, 21, 21) and
 * for the isometric block at full activation (the stretched end fibres on the descending limb of
 * f_active: Newton needs line search and load halving to get there, but the last load step
 * converges quadratically, C = 2.2, 2.1). If this fails, the tangent is inconsistent with the
 * residual (linear convergence).
 */
TEST(MechanicsSolver, NewtonConvergesQuadratically)
{
  const Point<3> size(40, 10, 10);
  const auto mesh = make_block_mesh(size, {{4, 1, 1}}, fusiform(size, 0.3));
  for (const auto &[displacement, alpha] :
       std::vector<std::pair<double, double>>{{4.0, 0.3}, {0.0, 1.0}})
    {
      SolverSettings s   = settings(0);
      s.newton_tolerance = 1e-13;
      QuasiStaticSolver solver(mesh, default_constants(), s);
      solver.set_attachment_displacement(displacement);
      solver.set_uniform_activation(ActiveState{alpha});
      solver.solve();
      std::cout << "displacement " << displacement << " mm, alpha " << alpha << ", "
                << solver.residual_history().size() << " Newton iterations; ";
      EXPECT_GE(consecutive_quadratic_steps(solver.residual_history()), 2u)
        << "displacement " << displacement << " alpha " << alpha;
    }
}

// If these fail, a bad mesh would give a wrong answer or a crash instead of a clear message.
TEST(MechanicsSolver, RejectsBadMeshes)
{
  const auto expect_error = [](anatomy::MuscleMesh mesh, const std::string &text) {
    try
      {
        QuasiStaticSolver solver(mesh, default_constants(), settings());
        ADD_FAILURE() << "accepted, expected: " << text;
      }
    catch (const InputError &e)
      {
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
      }
  };
  auto mesh = make_block_mesh(Point<3>(2, 1, 1), {{2, 1, 1}});
  auto none = mesh;
  none.attachments[1].clear();
  expect_error(none, "has no second end-face attachment");
  auto missing = mesh;
  missing.attachments[0].push_back(anatomy::ElementFace{7, 0});
  expect_error(missing, "(element index 7, face 0) does not exist");
  auto inner = mesh;
  inner.attachments[0].push_back(anatomy::ElementFace{0, 1}); // the face between the two elements
  expect_error(inner, "is not on the boundary");
}

// If this fails, a solve that cannot converge returns a wrong state instead of a clear error.
TEST(MechanicsSolver, DivergingSolveStopsWithClearError)
{
  auto mesh           = make_block_mesh(Point<3>(1, 1, 1), {{1, 1, 1}});
  SolverSettings s    = settings();
  s.max_step_halvings = 2;
  QuasiStaticSolver solver(mesh, default_constants(), s);
  uniaxial_conditions(solver, -0.2); // compress beyond zero length: no solution exists
  try
    {
      solver.solve();
      ADD_FAILURE() << "no error";
    }
  catch (const SolverError &e)
    {
      EXPECT_NE(std::string(e.what()).find("did not converge"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("residual history"), std::string::npos) << e.what();
      // The kept state's smallest det F and where: the block is incompressible and not inverted,
      // so det F is near 1, at a Gauss point inside the unit block.
      const std::string what = e.what();
      const std::string key  = "smallest det F at a Gauss point is ";
      const auto at          = what.find(key);
      ASSERT_NE(at, std::string::npos) << what;
      double det = 0, x = -1, y = -1, z = -1;
      ASSERT_EQ(
        std::sscanf(what.c_str() + at + key.size(), "%lf, at (%lf, %lf, %lf)", &det, &x, &y, &z), 4)
        << what;
      EXPECT_GT(det, 0.8) << what;
      EXPECT_LT(det, 1.2) << what;
      for (const double c : {x, y, z})
        {
          EXPECT_GT(c, 0.0) << what;
          EXPECT_LT(c, 1.0) << what;
        }
    }
  // The last converged state is kept and usable.
  EXPECT_TRUE(std::isfinite(solver.attachment_forces()[0].along_line));
}
