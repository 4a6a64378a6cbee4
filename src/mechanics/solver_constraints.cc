// The boundary conditions of QuasiStaticSolver: the supports held or displaced, given Dirichlet
// conditions, the pressure pin; their constraints and the sparsity pattern of the Jacobian.
#include "mechanics/solver_impl.h"

#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools_boundary.h>

#include <algorithm>

namespace musculus::mechanics
{
  using namespace dealii;

  namespace
  {
    /// A vector function from a std::function displacement (pressure component zero).
    class DisplacementFunction : public Function<3>
    {
    public:
      explicit DisplacementFunction(const std::function<Tensor<1, 3>(const Point<3> &)> &f)
          : Function<3>(4)
          , f(f)
      {
      }
      double value(const Point<3> &X, const unsigned int component) const override
      {
        return (component < 3 && f) ? f(X)[component] : 0.0;
      }

    private:
      std::function<Tensor<1, 3>(const Point<3> &)> f;
    };
  } // namespace

  Tensor<1, 3> QuasiStaticSolver::Impl::line() const
  {
    if (has_force_path())
      return tendon_line;
    const Tensor<1, 3> d = centroid[1] - centroid[0];
    return d / d.norm();
  }

  void QuasiStaticSolver::Impl::set_isometric(const double displacement)
  {
    if (has_force_path())
      {
        // Lengthening moves the insertion away from the origins.
        conditions       = {};
        use_supports     = true;
        support_shift[0] = -displacement * line();
        support_shift[1] = Tensor<1, 3>();
        make_constraints();
        return;
      }
    DirichletCondition first, second;
    first.boundary_id  = first_attachment_id;
    second.boundary_id = second_attachment_id;
    if (displacement != 0.0)
      {
        const Tensor<1, 3> shift = displacement * line();
        second.displacement      = [shift](const Point<3> &) { return shift; };
      }
    conditions = {first, second};
    make_constraints();
  }

  void QuasiStaticSolver::Impl::make_constraints()
  {
    dirichlet_targets.clear();
    for (const auto &condition : conditions)
      {
        std::vector<bool> mask(4, false);
        for (unsigned int c = 0; c < 3; ++c)
          mask[c] = condition.components[c];
        VectorTools::interpolate_boundary_values(mapping,
                                                 dof_handler,
                                                 condition.boundary_id,
                                                 DisplacementFunction(condition.displacement),
                                                 dirichlet_targets,
                                                 ComponentMask(mask));
      }
    if (use_supports)
      for (unsigned int k : {1u, 0u}) // the insertion's values win on a shared DoF
        for (unsigned int c = 0; c < 3; ++c)
          for (const auto dof : support_dofs[k][c])
            if (relevant.is_element(dof))
              dirichlet_targets[dof] = support_shift[k][c];
    if (pin_pressure)
      {
        const types::global_dof_index first =
          Utilities::MPI::min(owned_constant_pressure.n_elements() > 0
                                ? *owned_constant_pressure.begin()
                                : numbers::invalid_dof_index,
                              comm);
        // Every constant-carrying shape function has the same coefficient for the constant
        // (Q1: 1 at each node; P1disc: the constant mode's).
        const double coefficient = *std::find_if(unit_constant.begin(),
                                                 unit_constant.end(),
                                                 [](const double c) { return c != 0.0; });
        if (relevant.is_element(first))
          dirichlet_targets[first] = pin_value * coefficient;
      }
    constraints.clear();
    constraints.reinit(relevant);
    for (const auto &[dof, value] : dirichlet_targets)
      constraints.add_line(dof);
    constraints.close();

    DynamicSparsityPattern dsp(relevant);
    Table<2, DoFTools::Coupling> coupling(4, 4);
    for (unsigned int i = 0; i < 4; ++i)
      for (unsigned int j = 0; j < 4; ++j)
        coupling[i][j] = (i == 3 && j == 3) ? DoFTools::none : DoFTools::always;
    DoFTools::make_sparsity_pattern(dof_handler, coupling, dsp, constraints, false);
    // An explicit (zero) diagonal in the pressure rows: PETSc's symmetric MUMPS input takes each
    // row from its diagonal entry on.
    for (const auto dof : owned_pressure)
      dsp.add(dof, dof);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
    reset_direct_solver();
    jacobian.reinit(owned, owned, dsp, comm);
    solved = have_increment = false;
  }

} // namespace musculus::mechanics
