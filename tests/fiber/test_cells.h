#pragma once

#include "cell/cell_model.h"
#include "io/input_error.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace musculus::testing
{
  /**
   * A small excitable membrane for the fibre tests (FitzHugh–Nagumo type, in mV and ms):
   * \f$ C_m \dot V = -k (V - V_r)(V - V_{th})(V - V_p) - w + i_{app} \f$,
   * \f$ \dot w = e (b (V - V_r) - w) \f$. Rest -80 mV, threshold -60 mV, peak about +20 mV, action
   * potential about 15 ms. It is independent of src/cell, so the cable can be tested on its own.
   */
  class ExcitableTestCell : public cell::CellModel
  {
  public:
    std::string name() const override { return "excitable-test"; }
    const std::vector<cell::VariableInfo> &state_info() const override { return states; }
    std::vector<double> initial_state() const override { return {-80.0, 0.0}; }
    const std::vector<cell::VariableInfo> &parameter_info() const override { return parameters; }
    double parameter(const std::string &name) const override
    {
      if (name == "C_m")
        return C_m;
      throw InputError("no parameter " + name);
    }
    void set_parameter(const std::string &name, const double value) override
    {
      if (name != "C_m")
        throw InputError("no parameter " + name);
      C_m = value;
    }
    std::unique_ptr<cell::CellModel> clone() const override
    {
      return std::make_unique<ExcitableTestCell>(*this);
    }
    unsigned int membrane_potential_index() const override { return 0; }
    double membrane_capacitance() const override { return C_m; }

    void rhs(double t, const double *y, double i_app, double *dydt) const override
    {
      kernel(y, i_app, dydt);
    }
    void rhs_batch(double t,
                   const cell::Batch *y,
                   const cell::Batch &i_app,
                   cell::Batch *dydt,
                   cell::Batch *a) const override
    {
      kernel(y, i_app, dydt);
      if (a != nullptr)
        a[0] = a[1] = cell::Batch(0.0);
    }

  private:
    template <typename T>
    void kernel(const T *y, const T &i_app, T *dydt) const
    {
      const T V = y[0], w = y[1];
      dydt[0] = (T(-k) * (V - T(-80.0)) * (V - T(-60.0)) * (V - T(20.0)) - w + i_app) / T(C_m);
      dydt[1] = T(e) * (T(b) * (V - T(-80.0)) - w);
    }

    double C_m = 1.0, k = 1.3e-3, e = 0.05, b = 1.5;
    std::vector<cell::VariableInfo> states{{"V", "mV", "membrane"},
                                           {"w", "uA_per_cm2", "recovery"}};
    std::vector<cell::VariableInfo> parameters{{"C_m", "uF_per_cm2", "membrane"}};
  };
} // namespace musculus::testing
