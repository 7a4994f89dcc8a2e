// TwoPhaseSolver: the conservative level set c (Olsson & Kreiss, JCP 210, 2005), Q2 Galerkin.
//
// Advection (Crank-Nicolson), in conservative weak form so that v = 1 gives d/dt int c = 0:
//   (dc/dt, v) - (c u, grad v) + <c u.n, v>_outflow = 0     (inflow carries c = 0).
// Re-initialisation, pseudo time tau with step dtau = h_fine/4, implicit diffusion:
//   (c^{k+1} - c^k, v)/dtau + (eps (grad c^{k+1} . n)(grad v . n)) = (c^k (1 - c^k) n, grad v),
// n = grad c^k/|grad c^k| (isotropic diffusion where |grad c| < 1e-3/eps). Its steady state is
// c = 1/(1 + exp(-s/eps)); every term but the mass conserves int c exactly.
#include "continuum/mu_i_2d/two_phase_solver.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

namespace viscol::mu_i_2d
{
using namespace dealii;

namespace
{
constexpr double linear_tolerance = 1e-12;  // relative; keeps int c to ~1e-12
}

void TwoPhaseSolver::advect_phase(double dt)
{
  phase_matrix = 0;
  phase_rhs = 0;
  const QGauss<2> quad(3);
  const QGauss<1> face_quad(3);
  FEValues<2> pv(fe_phase, quad, update_values | update_gradients | update_JxW_values);
  FEValues<2> fv(fe_flow, quad, update_values);
  FEFaceValues<2> fpv(fe_phase, face_quad, update_values | update_normal_vectors | update_JxW_values);
  FEFaceValues<2> ffv(fe_flow, face_quad, update_values);
  const FEValuesExtractors::Vector velocity(0);
  const unsigned int n = fe_phase.n_dofs_per_cell(), nq = quad.size(), nfq = face_quad.size();
  FullMatrix<double> A(n, n);
  Vector<double> b(n);
  std::vector<types::global_dof_index> dofs(n);
  std::vector<Tensor<1, 2>> u(nq), uf(nfq);
  std::vector<double> c(nq), cf(nfq);
  const double half = 0.5 * dt;
  for (const auto& cell : dof_phase.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    const DoFHandler<2>::active_cell_iterator fcell(&tria, cell->level(), cell->index(), &dof_flow);
    pv.reinit(cell);
    fv.reinit(fcell);
    fv[velocity].get_function_values(solution, u);
    pv.get_function_values(phase, c);
    A = 0;
    b = 0;
    for (unsigned int q = 0; q < nq; ++q)
    {
      const double JxW = pv.JxW(q);
      for (unsigned int i = 0; i < n; ++i)
      {
        const double vi = pv.shape_value(i, q);
        const double u_grad_vi = u[q] * pv.shape_grad(i, q);
        for (unsigned int j = 0; j < n; ++j)
        {
          const double vj = pv.shape_value(j, q);
          A(i, j) += (vi * vj - half * vj * u_grad_vi) * JxW;
        }
        b(i) += (vi * c[q] + half * c[q] * u_grad_vi) * JxW;
      }
    }
    if (cell->at_boundary())
      for (const unsigned int f : cell->face_indices())
      {
        if (!cell->face(f)->at_boundary())
          continue;
        fpv.reinit(cell, f);
        ffv.reinit(fcell, f);
        ffv[velocity].get_function_values(solution, uf);
        fpv.get_function_values(phase, cf);
        for (unsigned int q = 0; q < nfq; ++q)
        {
          const double un = uf[q] * fpv.normal_vector(q);
          if (un <= 0)
            continue;  // inflow: c = 0 enters
          for (unsigned int i = 0; i < n; ++i)
          {
            const double vi = fpv.shape_value(i, q);
            for (unsigned int j = 0; j < n; ++j)
              A(i, j) += half * un * fpv.shape_value(j, q) * vi * fpv.JxW(q);
            b(i) -= half * un * cf[q] * vi * fpv.JxW(q);
          }
        }
      }
    cell->get_dof_indices(dofs);
    phase_constraints.distribute_local_to_global(A, b, dofs, phase_matrix, phase_rhs);
  }
  phase_matrix.compress(VectorOperation::add);
  phase_rhs.compress(VectorOperation::add);

  TrilinosWrappers::MPI::Vector x(phase_owned, comm);
  x = phase;
  SolverControl control(500, linear_tolerance * phase_rhs.l2_norm());
  TrilinosWrappers::SolverGMRES gmres(control);
  TrilinosWrappers::PreconditionILU ilu;
  ilu.initialize(phase_matrix);
  gmres.solve(phase_matrix, x, phase_rhs, ilu);
  phase_constraints.distribute(x);
  phase = x;
}

void TwoPhaseSolver::reinitialise_phase()
{
  phase_matrix = 0;
  phase_rhs = 0;
  const double dtau = 0.25 * h_fine;
  const double grad_min = 1e-3 / eps;
  const QGauss<2> quad(3);
  FEValues<2> pv(fe_phase, quad, update_values | update_gradients | update_JxW_values);
  const unsigned int n = fe_phase.n_dofs_per_cell(), nq = quad.size();
  FullMatrix<double> A(n, n);
  Vector<double> b(n);
  std::vector<types::global_dof_index> dofs(n);
  std::vector<double> c(nq);
  std::vector<Tensor<1, 2>> gc(nq);
  for (const auto& cell : dof_phase.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    pv.reinit(cell);
    pv.get_function_values(phase, c);
    pv.get_function_gradients(phase, gc);
    A = 0;
    b = 0;
    for (unsigned int q = 0; q < nq; ++q)
    {
      const double JxW = pv.JxW(q);
      const double norm = gc[q].norm();
      const bool normal = norm > grad_min;
      const Tensor<1, 2> nvec = normal ? gc[q] / norm : Tensor<1, 2>();
      const double flux = c[q] * (1 - c[q]);
      for (unsigned int i = 0; i < n; ++i)
      {
        const double vi = pv.shape_value(i, q);
        const Tensor<1, 2> gi = pv.shape_grad(i, q);
        const double gi_n = gi * nvec;
        for (unsigned int j = 0; j < n; ++j)
        {
          const Tensor<1, 2> gj = pv.shape_grad(j, q);
          const double diffusion = normal ? gi_n * (gj * nvec) : gi * gj;
          A(i, j) += (vi * pv.shape_value(j, q) + dtau * eps * diffusion) * JxW;
        }
        b(i) += (vi * c[q] + dtau * flux * gi_n) * JxW;
      }
    }
    cell->get_dof_indices(dofs);
    phase_constraints.distribute_local_to_global(A, b, dofs, phase_matrix, phase_rhs);
  }
  phase_matrix.compress(VectorOperation::add);
  phase_rhs.compress(VectorOperation::add);

  TrilinosWrappers::MPI::Vector x(phase_owned, comm);
  x = phase;
  SolverControl control(500, linear_tolerance * phase_rhs.l2_norm());
  TrilinosWrappers::SolverCG cg(control);
  TrilinosWrappers::PreconditionJacobi jacobi;
  jacobi.initialize(phase_matrix);
  cg.solve(phase_matrix, x, phase_rhs, jacobi);
  phase_constraints.distribute(x);
  phase = x;
}

}  // namespace viscol::mu_i_2d
