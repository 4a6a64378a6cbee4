// The nonlinear solve of QuasiStaticSolver: load stepping (halving and doubling), the warm start's
// extrapolation, Newton's method with a backtracking line search, and the sparse direct solve
// (MUMPS LDL^T through PETSc).
#include "io/input_error.h"
#include "mechanics/solver_impl.h"

#include <deal.II/base/mpi.h>
#include <deal.II/lac/exceptions.h>

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace musculus::mechanics
{
  using namespace dealii;

  namespace
  {
    void check_petsc(const PetscErrorCode code)
    {
      AssertThrow(code == 0, ExcPETScError(code));
    }

    /// a + s (b - a), the value at load fraction s between the converged a and the target b.
    double interpolate(const double a, const double b, const double s)
    {
      return a + s * (b - a);
    }
  } // namespace

  void QuasiStaticSolver::Impl::apply_load(const double s)
  {
    PETScWrappers::MPI::Vector u(owned, comm);
    u = converged;
    for (const auto &[dof, target] : dirichlet_targets)
      if (owned.is_element(dof))
        u[dof] = converged[dof] + s * (target - converged[dof]);
    u.compress(VectorOperation::insert);
    solution = u;
    for (std::size_t i = 0; i < active_now.size(); ++i)
      {
        const ActiveState &a = active_converged[i], &b = active_target[i];
        active_now[i].alpha = interpolate(a.alpha, b.alpha, s);
        active_now[i].attached_crossbridges_uM =
          interpolate(a.attached_crossbridges_uM, b.attached_crossbridges_uM, s);
        active_now[i].normalized_A2 = interpolate(a.normalized_A2, b.normalized_A2, s);
      }
  }

  bool QuasiStaticSolver::Impl::solve_linear(PETScWrappers::MPI::Vector &du)
  {
    PETScWrappers::MPI::Vector rhs(owned, comm);
    rhs = residual;
    rhs *= -1.0;
    if (!direct_solver)
      {
        // The Jacobian is symmetric (see the class documentation): an LDL^T factorization
        // (MUMPS, symmetric indefinite) needs half the work of LU.
        check_petsc(KSPCreate(comm, &direct_solver));
        check_petsc(KSPSetType(direct_solver, KSPPREONLY));
        PC pc;
        check_petsc(KSPGetPC(direct_solver, &pc));
        check_petsc(PCSetType(pc, PCCHOLESKY));
        check_petsc(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
        check_petsc(MatSetOption(jacobian.petsc_matrix(), MAT_SYMMETRIC, PETSC_TRUE));
        check_petsc(MatSetOption(jacobian.petsc_matrix(), MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
        check_petsc(KSPSetFromOptions(direct_solver));
      }
    // Same matrix object with new values: PETSc redoes only the numeric factorization.
    check_petsc(KSPSetOperators(direct_solver, jacobian, jacobian));
    check_petsc(KSPSolve(direct_solver, rhs, du));
    KSPConvergedReason reason;
    check_petsc(KSPGetConvergedReason(direct_solver, &reason));
    if (reason < 0)
      return false;
    constraints.set_zero(du);
    return true;
  }

  void QuasiStaticSolver::Impl::reset_direct_solver()
  {
    if (direct_solver)
      check_petsc(KSPDestroy(&direct_solver));
    direct_solver = nullptr;
  }

  bool QuasiStaticSolver::Impl::newton(const bool assembled)
  {
    if (!assembled)
      assemble(false);
    double m0 = merit();
    PETScWrappers::MPI::Vector du(owned, comm), start(owned, comm);
    for (unsigned int it = 0;; ++it)
      {
        history.push_back(m0);
        if (is_converged())
          return true;
        if (it == settings.max_newton_iterations || !std::isfinite(m0))
          return false;
        ++iterations;
        assemble(true);
        if (!solve_linear(du))
          return false;
        start = solution;
        m0    = line_search(start, du, m0);
      }
  }

  double QuasiStaticSolver::Impl::line_search(const PETScWrappers::MPI::Vector &start,
                                              const PETScWrappers::MPI::Vector &du,
                                              const double m0)
  {
    // Halve the step until the merit decreases sufficiently (Armijo, c = 1e-4), at most 10 times.
    PETScWrappers::MPI::Vector trial(owned, comm);
    double alpha = 1.0, m = 0.0;
    const unsigned int max_backtracks = settings.line_search ? 10 : 0;
    for (unsigned int ls = 0;; ++ls)
      {
        trial = start;
        trial.add(alpha, du);
        solution = trial;
        assemble(false);
        m = merit();
        if (ls == max_backtracks || (std::isfinite(m) && m <= (1.0 - 1e-4 * alpha) * m0))
          return m;
        alpha *= 0.5;
      }
  }

  void QuasiStaticSolver::Impl::extrapolate_start()
  {
    assemble(false);
    const double m_plain = merit();
    PETScWrappers::MPI::Vector plain(owned, comm), guess(owned, comm), increment(owned, comm);
    plain     = solution;
    increment = converged;
    increment.add(-1.0, previous);
    constraints.set_zero(increment); // the boundary values are those of apply_load()
    guess = plain;
    guess.add(1.0, increment);
    solution = guess;
    assemble(false);
    if (!(merit() < m_plain))
      {
        solution = plain;
        assemble(false);
      }
  }

  void QuasiStaticSolver::Impl::solve()
  {
    history.clear();
    iterations = 0;
    PETScWrappers::MPI::Vector start(owned, comm);
    start                        = converged;
    const bool start_is_solution = solved;
    if (time_step > 0.0)
      {
        solution     = converged;
        lambda_start = fibre_stretches();
      }
    // Ramp from the last converged state to the target in steps, halving a failing step and
    // doubling the step after an easy one. Steps never fall below 2^-max_step_halvings of the
    // whole change, which bounds the work of a solve that cannot succeed.
    double done = 0.0, step = 1.0;
    const double min_step = std::ldexp(1.0, -int(settings.max_step_halvings));
    while (done < 1.0)
      {
        const double s_end = std::min(1.0, done + step);
        // The load fraction between converged (0) and target (1) measured from the current start:
        // the converged state is updated after every accepted substep, so rescale.
        const double s = (s_end - done) / (1.0 - done);
        apply_load(s);
        const bool whole_step = (done == 0.0 && step == 1.0);
        if (whole_step && have_increment)
          extrapolate_start();
        const unsigned int iterations_before = iterations;
        if (newton(whole_step && have_increment))
          {
            converged = solution;
            for (std::size_t i = 0; i < active_now.size(); ++i)
              active_converged[i] = active_now[i];
            done = s_end;
            if (iterations - iterations_before <= 4)
              step = std::min(1.0, 2.0 * step);
          }
        else
          {
            solution = converged;
            solved   = false;
            if (step <= min_step)
              {
                have_increment = false;
                assemble(false); // keep reactions and residuals consistent with the kept state
                throw_not_converged(done, s_end);
              }
            step *= 0.5;
          }
      }
    previous       = start;
    have_increment = start_is_solution;
    solved         = true;
  }

  void QuasiStaticSolver::Impl::throw_not_converged(const double done, const double s_end) const
  {
    std::ostringstream out;
    out.precision(3);
    out << "Newton's method did not converge (doc/model.md section 7): load step from fraction "
        << done << " to " << s_end << " failed at the smallest load step (2^-"
        << settings.max_step_halvings << "); scaled residual history:";
    for (const double r : history)
      out << " " << std::scientific << r;
    // Every process fails here together (the norms are reduced), so the gather is collective.
    // Points within round-off of each other (a symmetric mesh) may be named differently on
    // another number of processes; the value agrees to its printed digits.
    const std::vector<DetFAt> all = Utilities::MPI::all_gather(comm, local_smallest_det_F);
    const auto &[det_F, at] =
      *std::min_element(all.begin(), all.end(), [](const DetFAt &a, const DetFAt &b) {
        return a.first < b.first;
      });
    out << " (tolerance " << settings.newton_tolerance << "). The last converged state is kept;"
        << " its smallest det F at a Gauss point is " << std::defaultfloat << det_F << ", at ("
        << std::fixed << std::setprecision(1) << at[0] << ", " << at[1] << ", " << at[2]
        << ") mm in the reference configuration (an element near inversion when it is far"
        << " below 1).";
    throw SolverError(out.str());
  }
} // namespace musculus::mechanics
