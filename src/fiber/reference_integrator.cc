#include "fiber/reference_integrator.h"

#include "fiber/fibre.h"
#include "io/input_error.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_band.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace musculus::fiber
{
  namespace
  {
    int cvode_rhs(const sunrealtype t, N_Vector u, N_Vector dudt, void *data)
    {
      static_cast<ReferenceIntegrator *>(data)->rhs(t,
                                                    N_VGetArrayPointer(u),
                                                    N_VGetArrayPointer(dudt));
      return 0;
    }

    int cvode_psetup(sunrealtype t,
                     N_Vector u,
                     N_Vector,
                     sunbooleantype jok,
                     sunbooleantype *jcur,
                     sunrealtype gamma,
                     void *data)
    {
      bool current   = false;
      const int flag = static_cast<ReferenceIntegrator *>(data)->preconditioner_setup(
        t, N_VGetArrayPointer(u), jok, &current, gamma);
      *jcur = current;
      return flag;
    }

    int cvode_psolve(sunrealtype,
                     N_Vector,
                     N_Vector,
                     N_Vector r,
                     N_Vector z,
                     sunrealtype,
                     sunrealtype,
                     int,
                     void *data)
    {
      static_cast<ReferenceIntegrator *>(data)->preconditioner_solve(N_VGetArrayPointer(r), z);
      return 0;
    }

    void check(const int flag, const char *what)
    {
      if (flag < 0)
        throw SolverError(std::string("CVODE (reference fibre integrator): ") + what +
                          " failed with flag " + std::to_string(flag));
    }
  } // namespace

  ReferenceIntegrator::ReferenceIntegrator(const Fibre &fibre)
  {
    const sunindextype n_nodes = fibre.n_nodes(), ns = fibre.n_states(), size = n_nodes * ns;
    check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
    u     = N_VNew_Serial(size, context);
    cvode = CVodeCreate(CV_BDF, context);
    check(CVodeInit(cvode, cvode_rhs, 0.0, u), "CVodeInit");
    check(CVodeSetUserData(cvode, this), "CVodeSetUserData");
    check(CVodeSStolerances(cvode,
                            fibre.spec().numerics.reference_rtol,
                            fibre.spec().numerics.reference_atol),
          "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(cvode, 1000000), "CVodeSetMaxNumSteps");
    if (fibre.spec().numerics.mass == MassMatrix::lumped)
      {
        matrix = SUNBandMatrix(size, ns, ns, context);
        solver = SUNLinSol_Band(u, matrix, context);
        check(CVodeSetLinearSolver(cvode, solver, matrix), "CVodeSetLinearSolver");
      }
    else
      {
        solver = SUNLinSol_SPGMR(u, SUN_PREC_LEFT, 20, context);
        check(CVodeSetLinearSolver(cvode, solver, nullptr), "CVodeSetLinearSolver");
        p_matrix = SUNBandMatrix(size, 2 * ns - 1, 2 * ns - 1, context);
        p_solver = SUNLinSol_Band(u, p_matrix, context);
        p_rhs    = N_VNew_Serial(size, context);
        check(SUNLinSolInitialize(p_solver), "SUNLinSolInitialize");
        check(CVodeSetPreconditioner(cvode, cvode_psetup, cvode_psolve), "CVodeSetPreconditioner");
        blocks.resize(std::size_t(n_nodes) * ns * ns);
      }
    v.resize(n_nodes);
    z.resize(n_nodes);
  }

  ReferenceIntegrator::~ReferenceIntegrator()
  {
    CVodeFree(&cvode);
    if (solver)
      SUNLinSolFree(solver);
    if (matrix)
      SUNMatDestroy(matrix);
    if (p_solver)
      SUNLinSolFree(p_solver);
    if (p_matrix)
      SUNMatDestroy(p_matrix);
    if (p_rhs)
      N_VDestroy(p_rhs);
    N_VDestroy(u);
    SUNContext_Free(&context);
  }

  long int ReferenceIntegrator::n_steps() const
  {
    long int steps = 0;
    CVodeGetNumSteps(cvode, &steps);
    return steps;
  }

  void ReferenceIntegrator::rhs(const double t, const double *y, double *dydt)
  {
    const Fibre &f       = *current;
    const unsigned int n = f.n_nodes(), ns = f.n_states(),
                       iv = f.model().membrane_potential_index();
    for (unsigned int i = 0; i < n; ++i)
      {
        f.model().rhs(t,
                      y + std::size_t(i) * ns,
                      i_stim * f.stimulus_weights()[i],
                      dydt + std::size_t(i) * ns);
        v[i] = y[std::size_t(i) * ns + iv];
      }
    f.discretization().apply_inverse_mass_stiffness(v.data(), z.data());
    const double D = f.spec().cable.diffusivity();
    for (unsigned int i = 0; i < n; ++i)
      dydt[std::size_t(i) * ns + iv] -= D * z[i];
  }

  int ReferenceIntegrator::preconditioner_setup(const double t,
                                                const double *y,
                                                const bool jacobian_ok,
                                                bool *jacobian_current,
                                                const double gamma)
  {
    const Fibre &f       = *current;
    const unsigned int n = f.n_nodes(), ns = f.n_states(),
                       iv = f.model().membrane_potential_index();
    if (!jacobian_ok)
      {
        // Cell Jacobians by forward differences, one state at a time for all nodes (nodes do not
        // couple through the cell model).
        std::vector<double> y0(y, y + std::size_t(n) * ns), f0(y0.size()), f1(y0.size());
        for (unsigned int i = 0; i < n; ++i)
          f.model().rhs(t,
                        y + std::size_t(i) * ns,
                        i_stim * f.stimulus_weights()[i],
                        f0.data() + std::size_t(i) * ns);
        for (unsigned int c = 0; c < ns; ++c)
          for (unsigned int i = 0; i < n; ++i)
            {
              double *yi         = y0.data() + std::size_t(i) * ns;
              const double saved = yi[c];
              const double delta = 1e-7 * std::max(1e-6, std::abs(saved));
              yi[c]              = saved + delta;
              f.model().rhs(t,
                            yi,
                            i_stim * f.stimulus_weights()[i],
                            f1.data() + std::size_t(i) * ns);
              yi[c] = saved;
              for (unsigned int r = 0; r < ns; ++r)
                blocks[(std::size_t(i) * ns + r) * ns + c] =
                  (f1[std::size_t(i) * ns + r] - f0[std::size_t(i) * ns + r]) / delta;
            }
        *jacobian_current = true;
      }
    else
      *jacobian_current = false;
    // P = M (x) I - gamma (M (x) I) diag(J_i) + gamma D K (x) e_V e_V^T.
    SUNMatZero(p_matrix);
    const Tridiagonal &M = f.discretization().mass(), &K = f.discretization().stiffness();
    const double D = f.spec().cable.diffusivity();
    for (unsigned int i = 0; i < n; ++i)
      for (int o = -1; o <= 1; ++o)
        {
          const int j = int(i) + o;
          if (j < 0 || j >= int(n))
            continue;
          const double m = o == 0 ? M.diagonal[i] : o < 0 ? M.lower[i] : M.upper[i];
          const double k = o == 0 ? K.diagonal[i] : o < 0 ? K.lower[i] : K.upper[i];
          for (unsigned int r = 0; r < ns; ++r)
            for (unsigned int c = 0; c < ns; ++c)
              {
                double value = -gamma * m * blocks[(std::size_t(j) * ns + r) * ns + c];
                if (r == c)
                  value += m;
                if (r == iv && c == iv)
                  value += gamma * D * k;
                if (value != 0)
                  SM_ELEMENT_B(p_matrix, sunindextype(i) * ns + r, sunindextype(j) * ns + c) =
                    value;
              }
        }
    return SUNLinSolSetup(p_solver, p_matrix) == 0 ? 0 : 1;
  }

  void ReferenceIntegrator::preconditioner_solve(const double *r, N_Vector z)
  {
    const Fibre &f       = *current;
    const unsigned int n = f.n_nodes(), ns = f.n_states();
    const Tridiagonal &M = f.discretization().mass();
    double *b            = N_VGetArrayPointer(p_rhs);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int s = 0; s < ns; ++s)
        {
          double value = M.diagonal[i] * r[std::size_t(i) * ns + s];
          if (i > 0)
            value += M.lower[i] * r[std::size_t(i - 1) * ns + s];
          if (i + 1 < n)
            value += M.upper[i] * r[std::size_t(i + 1) * ns + s];
          b[std::size_t(i) * ns + s] = value;
        }
    SUNLinSolSolve(p_solver, p_matrix, z, p_rhs, 0.0);
  }

  void ReferenceIntegrator::reinit(const double t0)
  {
    check(CVodeReInit(cvode, t0, u), "CVodeReInit");
  }

  void ReferenceIntegrator::advance(Fibre &fibre, const double t_end)
  {
    current              = &fibre;
    const unsigned int n = fibre.n_nodes(), ns = fibre.n_states(),
                       iv = fibre.model().membrane_potential_index();
    double *data          = N_VGetArrayPointer(u);
    // CVODE's history can be kept if this call continues the last one: same time, same state
    // (nobody changed the fibre in between), same stimulus. Restarting BDF at every call made the
    // path about 9 times slower when advanced in 0.05 ms increments.
    bool continues = fibre.time() == t_history;
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int s = 0; s < ns; ++s)
        {
          const double value            = fibre.state(s)[i];
          continues                     = continues && data[std::size_t(i) * ns + s] == value;
          data[std::size_t(i) * ns + s] = value;
        }

    const double dt_sample = fibre.spec().numerics.time_step;
    N_Vector dky           = N_VNew_Serial(sunindextype(n) * ns, context);
    double t               = fibre.time();
    try
      {
        while (t < t_end - 1e-12)
          {
            // One interval without a stimulus edge: the right-hand side is smooth in it.
            const double edge       = std::min(t_end, fibre.next_stimulus_edge(t));
            const double i_stim_new = fibre.stimulus_on(0.5 * (t + edge))
                                        ? fibre.spec().stimulus.current * mm2_per_cm2
                                        : 0.0;
            if (!(continues && i_stim_new == i_stim))
              {
                i_stim = i_stim_new;
                reinit(t);
              }
            continues = false;
            check(CVodeSetStopTime(cvode, edge), "CVodeSetStopTime");
            while (t < edge - 1e-12)
              {
                double t_out = std::min(edge, t + dt_sample);
                if (edge - t_out < 1e-3 * dt_sample)
                  t_out = edge;
                double t_reached = t;
                check(CVode(cvode, t_out, u, &t_reached, CV_NORMAL), "CVode");
                check(CVodeGetDky(cvode, t_reached, 1, dky), "CVodeGetDky");
                const double *slope = N_VGetArrayPointer(dky);
                for (unsigned int i = 0; i < n; ++i)
                  if (!std::isfinite(data[std::size_t(i) * ns + iv]))
                    throw SolverError("reference fibre integrator: membrane potential not finite");
                t = t_reached;
                fibre.record_sample(t, data + iv, slope + iv, ns);
              }
          }
      }
    catch (...)
      {
        N_VDestroy(dky);
        t_history = -1;
        throw;
      }
    N_VDestroy(dky);
    fibre.set_states(t, data);
    t_history = t;
  }
} // namespace musculus::fiber
