// TwoPhaseSolver: the momentum/continuity solve with lagged viscosity (one Picard iterate).
//
//   rho (u - u^n)/dt + rho (u^n . grad) u - div(2 eta D(u)) + grad p = rho g,   div u = 0,
//   eta = c eta_g(|gamma_dot|, p) + (1 - c) eta_ambient,  rho = c rho_g + (1 - c) rho_ambient,
// with eta_g from granular_viscosity.h evaluated on the previous iterate (u, p).
// Weak form (Taylor-Hood Q2/Q1): (rho/dt u, v) + (rho (u^n.grad)u, v) + (2 eta D(u), D(v))
//   - (p, div v) - (q, div u) + <beta u_x, v_x>_bottom = (rho g, v) + (rho/dt u^n, v),
// beta = mu_w p/max(|u_x|, u_reg) for the Coulomb bottom (regularised, lagged). The top is
// traction free. The indefinite system goes to MUMPS (Trilinos Amesos), which also runs in
// parallel; see docs/mu_i_2d.md for why a direct solver.
#include "continuum/mu_i_2d/two_phase_solver.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace viscol::mu_i_2d
{
using namespace dealii;

void TwoPhaseSolver::assemble_flow(double dt)
{
  flow_matrix = 0;
  flow_rhs = 0;
  const bool inertia = dt > 0;
  const double inv_dt = inertia ? 1 / dt : 0;
  const QGauss<2> quad(3);
  const QGauss<1> face_quad(3);
  FEValues<2> fv(fe_flow, quad, update_values | update_gradients | update_JxW_values);
  FEValues<2> pv(fe_phase, quad, update_values);
  FEFaceValues<2> ffv(fe_flow, face_quad, update_values | update_JxW_values);
  FEFaceValues<2> fpv(fe_phase, face_quad, update_values);
  const FEValuesExtractors::Vector velocity(0);
  const FEValuesExtractors::Scalar pressure(2);
  const unsigned int n = fe_flow.n_dofs_per_cell(), nq = quad.size(), nfq = face_quad.size();

  FullMatrix<double> A(n, n);
  Vector<double> b(n);
  std::vector<types::global_dof_index> dofs(n);
  std::vector<Tensor<1, 2>> u_old(nq), u_face(nfq);
  std::vector<SymmetricTensor<2, 2>> D(nq);
  std::vector<double> p(nq), c(nq), p_face(nfq), c_face(nfq);
  std::vector<Tensor<1, 2>> phi(n);
  std::vector<Tensor<2, 2>> grad(n);
  std::vector<SymmetricTensor<2, 2>> sym(n);
  std::vector<double> div(n), psi(n);
  const Tensor<1, 2> g({cfg.gx, cfg.gz});
  const bool friction = cfg.bottom == BottomCondition::coulomb_friction;

  for (const auto& cell : dof_flow.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    const DoFHandler<2>::active_cell_iterator pcell(&tria, cell->level(), cell->index(), &dof_phase);
    fv.reinit(cell);
    pv.reinit(pcell);
    fv[velocity].get_function_values(old_solution, u_old);
    fv[velocity].get_function_symmetric_gradients(solution, D);
    fv[pressure].get_function_values(solution, p);
    pv.get_function_values(phase, c);
    A = 0;
    b = 0;
    for (unsigned int q = 0; q < nq; ++q)
    {
      const double cq = std::clamp(c[q], 0.0, 1.0);
      const double gamma_dot = std::sqrt(2 * (D[q] * D[q]));
      // Before the first solve there is no iterate to lag: start rigid (eta_max). The granular
      // phase is never less viscous than the ambient one.
      double eta_g = cfg.granular.eta_max;
      if (have_iterate)
      {
        const LocalRheology local = granular_viscosity(cfg.law, cfg.granular, gamma_dot, p[q]);
        eta_g = local.eta;
        // Calibrated-range monitor: flowing granular material, measure c JxW dt.
        if (tally_weight > 0 && cq > 0 && gamma_dot > cfg.flowing_shear_rate)
        {
          if (p[q] > 0)
            range_tally->add(local.Ic, local.Iv, cq * fv.JxW(q) * tally_weight);
          else
            range_tally->add_unconfined(cq * fv.JxW(q) * tally_weight);
        }
      }
      const double eta = cq * std::max(eta_g, cfg.eta_ambient) + (1 - cq) * cfg.eta_ambient;
      const double rho = cq * cfg.rho_granular + (1 - cq) * cfg.rho_ambient;
      const double JxW = fv.JxW(q);
      for (unsigned int k = 0; k < n; ++k)
      {
        phi[k] = fv[velocity].value(k, q);
        sym[k] = fv[velocity].symmetric_gradient(k, q);
        div[k] = fv[velocity].divergence(k, q);
        psi[k] = fv[pressure].value(k, q);
        if (inertia)
          grad[k] = fv[velocity].gradient(k, q);
      }
      for (unsigned int i = 0; i < n; ++i)
      {
        for (unsigned int j = 0; j < n; ++j)
        {
          double a = 2 * eta * (sym[i] * sym[j]) - div[i] * psi[j] - psi[i] * div[j];
          if (inertia)
            a += rho * (inv_dt * (phi[i] * phi[j]) + phi[i] * (grad[j] * u_old[q]));
          A(i, j) += a * JxW;
        }
        b(i) += rho * ((g + inv_dt * u_old[q]) * phi[i]) * JxW;
      }
    }
    if (friction && cell->at_boundary())
      for (const unsigned int f : cell->face_indices())
      {
        if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != 2)
          continue;
        ffv.reinit(cell, f);
        fpv.reinit(pcell, f);
        ffv[velocity].get_function_values(solution, u_face);
        ffv[pressure].get_function_values(solution, p_face);
        fpv.get_function_values(phase, c_face);
        for (unsigned int q = 0; q < nfq; ++q)
        {
          // Regularised Coulomb friction: tau_x = mu_w p u_x / max(|u_x|, u_reg), granular only.
          const double beta = std::clamp(c_face[q], 0.0, 1.0) * cfg.wall_friction *
                              std::max(p_face[q], 0.0) /
                              std::max(std::abs(u_face[q][0]), cfg.friction_slip_velocity);
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j < n; ++j)
              A(i, j) += beta * ffv[velocity].value(i, q)[0] * ffv[velocity].value(j, q)[0] *
                         ffv.JxW(q);
        }
      }
    cell->get_dof_indices(dofs);
    flow_constraints.distribute_local_to_global(A, b, dofs, flow_matrix, flow_rhs);
  }
  flow_matrix.compress(VectorOperation::add);
  flow_rhs.compress(VectorOperation::add);
}

void TwoPhaseSolver::solve_flow()
{
  TrilinosWrappers::MPI::Vector x(flow_owned, comm);
  SolverControl control(1, 0);
  TrilinosWrappers::SolverDirect::AdditionalData data(false, cfg.direct_solver);
  TrilinosWrappers::SolverDirect direct(control, data);
  direct.solve(flow_matrix, x, flow_rhs);
  flow_constraints.distribute(x);
  solution = x;
  have_iterate = true;
}

StepInfo TwoPhaseSolver::step(double dt)
{
  StepInfo info;
  old_solution = solution;
  for (unsigned int it = 0; it < std::max(1u, cfg.picard_iterations); ++it)
  {
    TrilinosWrappers::MPI::Vector previous(flow_owned, comm);
    previous = solution;
    const auto t0 = std::chrono::steady_clock::now();
    tally_weight = range_tally && dt > 0 && cfg.track_phase && it == 0 ? dt : 0.0;
    assemble_flow(dt);
    tally_weight = 0;
    const auto t1 = std::chrono::steady_clock::now();
    solve_flow();
    const auto t2 = std::chrono::steady_clock::now();
    time_spent.assemble += std::chrono::duration<double>(t1 - t0).count();
    time_spent.solve += std::chrono::duration<double>(t2 - t1).count();
    // Norms on owned (non-ghosted) copies: Trilinos refuses them on ghosted vectors.
    TrilinosWrappers::MPI::Vector diff(flow_owned, comm);
    diff = solution;
    const double norm = diff.l2_norm();
    diff -= previous;
    if (!std::isfinite(norm))
      throw std::runtime_error("mu_i_2d: the flow solve produced NaN/Inf (time step too large, "
                               "or a setting the model cannot represent)");
    info.picard_change = norm > 0 ? diff.l2_norm() / norm : 0;
  }
  if (dt > 0 && cfg.track_phase)
  {
    const auto t0 = std::chrono::steady_clock::now();
    advect_phase(dt);
    for (unsigned int k = 0; k < cfg.reinit_steps; ++k)
      reinitialise_phase();
    time_spent.phase += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!finite())
      throw std::runtime_error("mu_i_2d: the phase field became NaN/Inf");
  }
  info.max_speed = max_granular_speed();
  return info;
}

unsigned int TwoPhaseSolver::solve_steady(double tol, unsigned int max_iterations)
{
  for (unsigned int it = 1; it <= max_iterations; ++it)
    if (step(0).picard_change < tol)
      return it;
  throw std::runtime_error("mu_i_2d: the steady Picard iteration did not converge");
}

}  // namespace viscol::mu_i_2d
