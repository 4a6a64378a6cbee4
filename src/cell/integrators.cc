#include "cell/integrators.h"

#include "io/input_error.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>

namespace musculus::cell
{
  // ---- CvodeIntegrator
  // -------------------------------------------------------------------------------

  struct CvodeIntegrator::Implementation
  {
    CvodeOptions options;
    SUNContext context     = nullptr;
    void *memory           = nullptr;
    N_Vector y             = nullptr;
    SUNMatrix matrix       = nullptr;
    SUNLinearSolver solver = nullptr;

    // What CVODE's history belongs to: continuing from here needs no restart.
    const CellModel *model = nullptr;
    unsigned int n         = 0;
    double t               = 0.0;
    double i_app           = 0.0;
    std::vector<double> y_last;
    long previous_steps = 0, previous_rhs = 0;

    static int rhs(const double t, N_Vector y, N_Vector ydot, void *user_data)
    {
      const auto *self = static_cast<const Implementation *>(user_data);
      self->model->rhs(t, N_VGetArrayPointer(y), self->i_app, N_VGetArrayPointer(ydot));
      return 0;
    }

    void free_solver()
    {
      if (memory != nullptr)
        {
          long steps = 0, evaluations = 0, jacobian_evaluations = 0;
          CVodeGetNumSteps(memory, &steps);
          CVodeGetNumRhsEvals(memory, &evaluations);
          CVodeGetNumLinRhsEvals(memory, &jacobian_evaluations);
          previous_steps += steps;
          previous_rhs += evaluations + jacobian_evaluations;
          CVodeFree(&memory);
        }
      if (solver != nullptr)
        SUNLinSolFree(solver);
      if (matrix != nullptr)
        SUNMatDestroy(matrix);
      if (y != nullptr)
        N_VDestroy(y);
      memory = nullptr;
      solver = nullptr;
      matrix = nullptr;
      y      = nullptr;
    }

    void check(const int flag, const char *call) const
    {
      if (flag < 0)
        throw SolverError(std::string("CVODE: ") + call + " failed with flag " +
                          std::to_string(flag) + " (" + CVodeGetReturnFlagName(flag) + ")");
    }

    /// (Re)starts CVODE at (t0, y0).
    void start(const CellModel &cell, const double t0, const std::vector<double> &y0)
    {
      if (memory == nullptr || n != y0.size())
        {
          free_solver();
          n      = static_cast<unsigned int>(y0.size());
          y      = N_VNew_Serial(n, context);
          memory = CVodeCreate(CV_BDF, context);
          std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y));
          check(CVodeInit(memory, &Implementation::rhs, t0, y), "CVodeInit");
          check(CVodeSStolerances(memory, options.relative_tolerance, options.absolute_tolerance),
                "CVodeSStolerances");
          matrix = SUNDenseMatrix(n, n, context);
          solver = SUNLinSol_Dense(y, matrix, context);
          check(CVodeSetLinearSolver(memory, solver, matrix), "CVodeSetLinearSolver");
          check(CVodeSetUserData(memory, this), "CVodeSetUserData");
          check(CVodeSetMaxNumSteps(memory, options.max_steps_per_call), "CVodeSetMaxNumSteps");
          if (options.max_step > 0.0)
            check(CVodeSetMaxStep(memory, options.max_step), "CVodeSetMaxStep");
        }
      else
        {
          std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y));
          check(CVodeReInit(memory, t0, y), "CVodeReInit");
        }
      model = &cell;
      t     = t0;
    }
  };

  CvodeIntegrator::CvodeIntegrator(const CvodeOptions &options)
      : impl(std::make_unique<Implementation>())
  {
    impl->options = options;
    if (SUNContext_Create(nullptr, &impl->context) != 0)
      throw SolverError("CVODE: SUNContext_Create failed");
  }

  CvodeIntegrator::~CvodeIntegrator()
  {
    impl->free_solver();
    SUNContext_Free(&impl->context);
  }

  long CvodeIntegrator::n_steps() const
  {
    long steps = 0;
    if (impl->memory != nullptr)
      CVodeGetNumSteps(impl->memory, &steps);
    return impl->previous_steps + steps;
  }

  long CvodeIntegrator::n_rhs_evaluations() const
  {
    long evaluations = 0, jacobian_evaluations = 0;
    if (impl->memory != nullptr)
      {
        CVodeGetNumRhsEvals(impl->memory, &evaluations);
        CVodeGetNumLinRhsEvals(impl->memory, &jacobian_evaluations);
      }
    return impl->previous_rhs + evaluations + jacobian_evaluations;
  }

  void CvodeIntegrator::advance(const CellModel &model,
                                const double t_begin,
                                const double t_end,
                                const double i_app,
                                std::vector<double> &y)
  {
    if (t_end <= t_begin)
      return;
    Implementation &s = *impl;
    // Continue the history only if this call picks up exactly where the last one ended.
    const bool continues = s.memory != nullptr && s.model == &model && s.t == t_begin &&
                           s.i_app == i_app && s.y_last == y;
    s.i_app = i_app;
    if (!continues)
      s.start(model, t_begin, y);

    std::vector<double> stops = model.own_stimulus_edges(t_begin, t_end);
    stops.push_back(t_end);
    for (std::size_t k = 0; k < stops.size(); ++k)
      {
        const double stop = stops[k];
        // The right-hand side jumps at an edge: restart there, so that no step straddles it.
        if (k > 0)
          s.start(model,
                  s.t,
                  std::vector<double>(N_VGetArrayPointer(s.y), N_VGetArrayPointer(s.y) + s.n));
        s.check(CVodeSetStopTime(s.memory, stop), "CVodeSetStopTime");
        double t_reached = s.t;
        const int flag   = CVode(s.memory, stop, s.y, &t_reached, CV_NORMAL);
        if (flag < 0)
          {
            std::ostringstream message;
            message << "CVODE failed at t = " << t_reached << " ms integrating model '"
                    << model.name() << "' towards t = " << stop
                    << " ms: " << CVodeGetReturnFlagName(flag);
            throw SolverError(message.str());
          }
        s.t = stop;
      }
    std::copy(N_VGetArrayPointer(s.y), N_VGetArrayPointer(s.y) + s.n, y.begin());
    s.y_last = y;
  }

  // ---- factory and relaxation
  // ------------------------------------------------------------------------

  std::vector<std::string> cell_integrator_names()
  {
    return {"cvode", "rush-larsen-heun", "rush-larsen-euler"};
  }

  std::unique_ptr<CellIntegrator> make_cell_integrator(const std::string &integrator_name,
                                                       const double dt,
                                                       const CvodeOptions &options,
                                                       const CellPrecision precision)
  {
    if (integrator_name == "cvode")
      return std::make_unique<CvodeIntegrator>(options);
    if (integrator_name == "rush-larsen-heun" || integrator_name == "rush-larsen-euler")
      return std::make_unique<RushLarsenIntegrator>(dt,
                                                    fast_scheme_from_string(integrator_name),
                                                    precision);
    throw InputError("unknown cell integrator '" + integrator_name +
                     "' (valid: cvode, rush-larsen-heun, rush-larsen-euler)");
  }

  std::vector<double> relaxed_initial_state(const CellModel &model, const double relaxation_time)
  {
    if (!(relaxation_time >= 0.0) || !std::isfinite(relaxation_time))
      throw InputError("the relaxation time must be a non-negative number of ms (got " +
                       std::to_string(relaxation_time) + ")");
    std::vector<double> y = model.initial_state();
    if (relaxation_time == 0.0)
      return y;
    const auto quiet = model.clone();
    quiet->set_own_stimulus(OwnStimulus::none);
    CvodeOptions options;
    options.relative_tolerance = 1e-10;
    options.absolute_tolerance = 1e-12;
    CvodeIntegrator cvode(options);
    cvode.advance(*quiet, 0.0, relaxation_time, 0.0, y);
    return y;
  }
} // namespace musculus::cell
