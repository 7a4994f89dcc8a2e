// TwoPhaseSolver: the momentum/continuity solve, Picard (lagged viscosity) or Newton iterates.
//
//   rho (u - u^n)/dt + rho (u^n . grad) u - div(2 eta D(u)) + grad p = rho g,   div u = 0,
//   eta = c eta_g(|gamma_dot|, p) + (1 - c) eta_ambient,  rho = c rho_g + (1 - c) rho_ambient,
// with eta_g from granular_viscosity.h evaluated on the previous iterate (u, p)
// with the intrinsic granular pressure p/c (granular_pressure).
// Weak form (Taylor-Hood Q2/Q1): (rho/dt u, v) + (rho (u^n.grad)u, v) + (2 eta D(u), D(v))
//   - (p, div v) - (q, div u) + <beta u_x, v_x>_bottom = (rho g, v) + (rho/dt u^n, v),
// beta = mu_w p/max(|u_x|, u_reg) for the Coulomb bottom (regularised, lagged). Newton adds the
// derivative of the stress 2 eta(|gamma_dot|, p) D at the iterate (u^k, p^k), |gamma_dot|^2 = 2 D:D:
//   (4 eta_gamma/|gamma_dot| (D^k:D(du)) D^k + 2 eta_p dp D^k, D(v)),
// and the same operator applied to (u^k, p^k) on the right, so that the solve gives the new
// iterate itself: J x^{k+1} = b + (J - A^k) x^k. eta_gamma, eta_p are zero where the cap or the
// floor holds eta (granular_viscosity.h), so there Newton is Picard. The top is
// traction free. The indefinite system [A B^T; B 0] goes either to MUMPS (Trilinos Amesos, also in
// parallel) or to FGMRES with the block upper-triangular preconditioner
//   P = [A  B^T; 0  -S],  S = (1/eta) pressure mass matrix  (Schur complement B A^{-1} B^T of a
// variable-viscosity Stokes problem, Grinevich & Olshanskii, SISC 2009; step-55/step-32 of
// deal.II), A^{-1} one ML AMG V-cycle, S^{-1} a few Jacobi-CG iterations on the mass matrix plus,
// with inertia, (1/dt) one AMG V-cycle on the 1/rho pressure Laplacian (Cahouet & Chabard, IJNMF
// 1988: the light ambient phase is inertia-dominated). Measured slower than MUMPS on the meshes
// used here (docs/mu_i_2d.md), hence linear_solver = direct by default.
#include "continuum/mu_i_2d/two_phase_solver.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/vector.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace viscol::mu_i_2d
{
using namespace dealii;

namespace
{
constexpr double flow_tolerance = 1e-9;       // FGMRES: relative residual of the flow system
constexpr unsigned int flow_max_iterations = 1000;
constexpr double schur_tolerance = 1e-3;      // inner CG on the 1/eta pressure mass matrix
constexpr double amg_aggregation_threshold = 0.02;

/// z = P^{-1} r for P = [A B^T; 0 -S] (velocity first, then pressure, in the local storage).
class BlockTriangularPreconditioner
{
public:
  BlockTriangularPreconditioner(const TrilinosWrappers::SparseMatrix& system,
                                const TrilinosWrappers::PreconditionAMG& amg,
                                const TrilinosWrappers::SparseMatrix& mass,
                                const TrilinosWrappers::PreconditionJacobi& mass_jacobi,
                                const IndexSet& u_owned, const IndexSet& p_owned,
                                const IndexSet& all_owned, MPI_Comm comm)
      : system(system), amg(amg), mass(mass), mass_jacobi(mass_jacobi),
        ru(u_owned, comm), zu(u_owned, comm), rp(p_owned, comm), zp(p_owned, comm),
        full(all_owned, comm), product(all_owned, comm), nu(u_owned.n_elements())
  {
  }

  void vmult(TrilinosWrappers::MPI::Vector& dst, const TrilinosWrappers::MPI::Vector& src) const
  {
    std::copy(src.begin(), src.begin() + nu, ru.begin());
    std::copy(src.begin() + nu, src.end(), rp.begin());
    // z_p = -S^{-1} r_p
    SolverControl control(200, schur_tolerance * rp.l2_norm());
    SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
    zp = 0;
    if (rp.l2_norm() > 0)
      cg.solve(mass, zp, rp, mass_jacobi);
    if (laplace_amg)
    {
      // Cahouet-Chabard: S^{-1} ~ M_{1/eta}^{-1} + (1/dt) K_{1/rho}^{-1} (inertia-dominated
      // ambient phase).
      laplace_amg->vmult(zk, rp);
      zp.add(inv_dt, zk);
    }
    zp *= -1;
    // z_u = A^{-1} (r_u - B^T z_p): B^T z_p is the velocity part of K (0, z_p).
    full = 0;
    std::copy(zp.begin(), zp.end(), full.begin() + nu);
    system.vmult(product, full);
    for (unsigned int k = 0; k < nu; ++k)
      ru.begin()[k] -= product.begin()[k];
    amg.vmult(zu, ru);
    std::copy(zu.begin(), zu.end(), dst.begin());
    std::copy(zp.begin(), zp.end(), dst.begin() + nu);
  }

private:
  const TrilinosWrappers::SparseMatrix& system;
  const TrilinosWrappers::PreconditionAMG& amg;
  const TrilinosWrappers::SparseMatrix& mass;
  const TrilinosWrappers::PreconditionJacobi& mass_jacobi;
  mutable TrilinosWrappers::MPI::Vector ru, zu, rp, zp, full, product;
  unsigned int nu;
public:
  const TrilinosWrappers::PreconditionAMG* laplace_amg = nullptr;
  double inv_dt = 0;
  mutable TrilinosWrappers::MPI::Vector zk;
};
}  // namespace

void TwoPhaseSolver::assemble_flow(double dt, bool newton_terms)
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
  std::vector<double> div(n), psi(n), Dsym(n);
  const Tensor<1, 2> g({cfg.gx, cfg.gz});
  const bool newton = newton_terms && have_iterate;
  // Block preconditioner: the velocity block of A and the 1/eta pressure mass matrix.
  const bool blocks = cfg.iterative_solver;
  std::vector<unsigned int> u_local, p_local;
  for (unsigned int i = 0; i < n; ++i)
    (fe_flow.system_to_component_index(i).first < 2 ? u_local : p_local).push_back(i);
  FullMatrix<double> Au(u_local.size(), u_local.size()), Mp(p_local.size(), p_local.size()),
      Kp(p_local.size(), p_local.size());
  std::vector<Tensor<1, 2>> gpsi(n);
  std::vector<types::global_dof_index> udofs(u_local.size()), pdofs(p_local.size());
  if (blocks)
  {
    velocity_matrix = 0;
    pressure_mass = 0;
    pressure_laplace = 0;
  }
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
    Mp = 0;
    Kp = 0;
    for (unsigned int q = 0; q < nq; ++q)
    {
      const double cq = std::clamp(c[q], 0.0, 1.0);
      const double gamma_dot = std::sqrt(2 * (D[q] * D[q]));
      // Before the first solve there is no iterate to lag: start rigid (eta_max). The granular
      // phase is never less viscous than the ambient one.
      double eta_g = cfg.granular.eta_max;
      double eta_gamma = 0, eta_p = 0;  // d eta/d|gamma_dot|, d eta/dp of the mixture (Newton)
      if (have_iterate)
      {
        const LocalRheology local = granular_viscosity(cfg.law, cfg.granular, gamma_dot,
                                                       granular_pressure(p[q], cq));
        eta_g = local.eta;
        if (newton && eta_g > cfg.eta_ambient && gamma_dot > 0)
        {
          eta_gamma = cq * local.deta_dgamma;
          eta_p = cq * local.deta_dp / std::max(cq, min_granular_fraction);  // p_g = p/c
        }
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
        if (newton)
          Dsym[k] = D[q] * sym[k];
      }
      const double k_gamma = newton ? 4 * eta_gamma / gamma_dot : 0;
      for (unsigned int i = 0; i < n; ++i)
      {
        for (unsigned int j = 0; j < n; ++j)
        {
          double a = 2 * eta * (sym[i] * sym[j]) - div[i] * psi[j] - psi[i] * div[j];
          if (inertia)
            a += rho * (inv_dt * (phi[i] * phi[j]) + phi[i] * (grad[j] * u_old[q]));
          if (newton)
            a += Dsym[i] * (k_gamma * Dsym[j] + 2 * eta_p * psi[j]);
          A(i, j) += a * JxW;
        }
        b(i) += rho * ((g + inv_dt * u_old[q]) * phi[i]) * JxW;
        if (newton)  // (J - A^k) x^k = (2 eta_gamma |gamma_dot| + 2 eta_p p^k) D^k : D(v)
          b(i) += 2 * (eta_gamma * gamma_dot + eta_p * p[q]) * Dsym[i] * JxW;
      }
      if (blocks)
      {
        for (const unsigned int k : p_local)
          gpsi[k] = fv[pressure].gradient(k, q);
        for (unsigned int a = 0; a < p_local.size(); ++a)
          for (unsigned int c2 = 0; c2 < p_local.size(); ++c2)
          {
            Mp(a, c2) += psi[p_local[a]] * psi[p_local[c2]] / eta * JxW;
            Kp(a, c2) += (gpsi[p_local[a]] * gpsi[p_local[c2]]) / rho * JxW;
          }
      }
    }
    // Traction-free top: the pressure Laplacian of the Schur approximation is Dirichlet there
    // (weakly, by a penalty 4/h), as B M^{-1} B^T is with free velocity on that boundary.
    if (blocks && inertia && cell->at_boundary())
      for (const unsigned int f : cell->face_indices())
      {
        if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != 3)
          continue;
        ffv.reinit(cell, f);
        fpv.reinit(pcell, f);
        fpv.get_function_values(phase, c_face);
        const double penalty = 4 / cell->face(f)->measure();
        for (unsigned int q = 0; q < nfq; ++q)
        {
          const double cq = std::clamp(c_face[q], 0.0, 1.0);
          const double rho = cq * cfg.rho_granular + (1 - cq) * cfg.rho_ambient;
          for (unsigned int a = 0; a < p_local.size(); ++a)
            for (unsigned int c2 = 0; c2 < p_local.size(); ++c2)
              Kp(a, c2) += penalty / rho * ffv[pressure].value(p_local[a], q) *
                           ffv[pressure].value(p_local[c2], q) * ffv.JxW(q);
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
    if (blocks)
    {
      for (unsigned int a = 0; a < u_local.size(); ++a)
      {
        udofs[a] = dofs[u_local[a]];
        for (unsigned int c2 = 0; c2 < u_local.size(); ++c2)
          Au(a, c2) = A(u_local[a], u_local[c2]);
      }
      for (unsigned int a = 0; a < p_local.size(); ++a)
        pdofs[a] = dofs[p_local[a]] - n_velocity;
      velocity_constraints.distribute_local_to_global(Au, udofs, velocity_matrix);
      pressure_constraints.distribute_local_to_global(Mp, pdofs, pressure_mass);
      if (inertia)
        pressure_constraints.distribute_local_to_global(Kp, pdofs, pressure_laplace);
    }
  }
  flow_matrix.compress(VectorOperation::add);
  flow_rhs.compress(VectorOperation::add);
  if (blocks)
  {
    velocity_matrix.compress(VectorOperation::add);
    pressure_mass.compress(VectorOperation::add);
    pressure_laplace.compress(VectorOperation::add);
  }
  schur_inv_dt = inv_dt;
}

void TwoPhaseSolver::solve_flow_iterative(TrilinosWrappers::MPI::Vector& x)
{
  TrilinosWrappers::PreconditionAMG amg;
  {
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    std::vector<std::vector<bool>> modes;
    DoFTools::extract_constant_modes(dof_flow, fe_flow.component_mask(FEValuesExtractors::Vector(0)),
                                     modes);
    data.constant_modes = modes;
    data.elliptic = true;
    data.higher_order_elements = true;
    data.smoother_sweeps = 2;
    data.aggregation_threshold = amg_aggregation_threshold;
    amg.initialize(velocity_matrix, data);
  }
  TrilinosWrappers::PreconditionJacobi jacobi;
  jacobi.initialize(pressure_mass);
  BlockTriangularPreconditioner P(flow_matrix, amg, pressure_mass, jacobi, velocity_owned,
                                        pressure_owned, flow_owned, comm);
  TrilinosWrappers::PreconditionAMG laplace_amg;
  if (schur_inv_dt > 0)
  {
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = true;
    data.aggregation_threshold = amg_aggregation_threshold;
    laplace_amg.initialize(pressure_laplace, data);
    P.laplace_amg = &laplace_amg;
    P.inv_dt = schur_inv_dt;
    P.zk.reinit(pressure_owned, comm);
  }
  x = solution;  // warm start from the previous iterate
  SolverControl control(flow_max_iterations, flow_tolerance * flow_rhs.l2_norm());
  SolverFGMRES<TrilinosWrappers::MPI::Vector> fgmres(
      control, SolverFGMRES<TrilinosWrappers::MPI::Vector>::AdditionalData(100));
  try
  {
    fgmres.solve(flow_matrix, x, flow_rhs, P);
  }
  catch (const SolverControl::NoConvergence& e)
  {
    throw std::runtime_error("mu_i_2d: the iterative flow solve did not converge in " +
                             std::to_string(e.last_step) + " iterations (residual " +
                             std::to_string(e.last_residual) +
                             "); use mu_i_2d/linear_solver = direct");
  }
  ++stats.solves;
  stats.iterations += control.last_step();
  stats.max_iterations = std::max<unsigned long>(stats.max_iterations, control.last_step());
}

void TwoPhaseSolver::solve_flow()
{
  TrilinosWrappers::MPI::Vector x(flow_owned, comm);
  if (cfg.iterative_solver)
    solve_flow_iterative(x);
  else
  {
    SolverControl control(1, 0);
    TrilinosWrappers::SolverDirect::AdditionalData data(false, cfg.direct_solver);
    TrilinosWrappers::SolverDirect direct(control, data);
    direct.solve(flow_matrix, x, flow_rhs);
  }
  flow_constraints.distribute(x);
  solution = x;
  have_iterate = true;
}

double TwoPhaseSolver::velocity_dot(const TrilinosWrappers::MPI::Vector& a,
                                    const TrilinosWrappers::MPI::Vector& b) const
{
  // Velocity dofs are numbered first: velocity_owned is the view [0, n_velocity) of flow_owned,
  // with the same global indices.
  double sum = 0;
  for (const types::global_dof_index i : velocity_owned)
    sum += a[i] * b[i];
  double total = 0;
  MPI_Allreduce(&sum, &total, 1, MPI_DOUBLE, MPI_SUM, comm);
  return total;
}

double TwoPhaseSolver::velocity_norm(const TrilinosWrappers::MPI::Vector& v) const
{
  return std::sqrt(velocity_dot(v, v));
}

double TwoPhaseSolver::flow_residual_norm(double dt, const TrilinosWrappers::MPI::Vector& x)
{
  // || b(x) - A(x) x || with the Picard (secant) operator at x: the residual of the nonlinear
  // system. Continuity rows are linear and met by every iterate; the momentum rows remain.
  const auto t0 = std::chrono::steady_clock::now();
  assemble_flow(dt, false);
  TrilinosWrappers::MPI::Vector r(flow_owned, comm);
  flow_matrix.vmult(r, x);
  r -= flow_rhs;
  // Constrained rows (hanging nodes, periodicity, Dirichlet) hold a_ii x_i, not an equation of
  // the distributed x: they are not part of the residual.
  flow_constraints.set_zero(r);
  residual_scale = flow_rhs.l2_norm();
  time_spent.assemble += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r.l2_norm();
}

StepInfo TwoPhaseSolver::step(double dt)
{
  return iterate_step(dt, cfg.nonlinear_iterations, cfg.nonlinear_tolerance);
}

StepInfo TwoPhaseSolver::iterate_step(double dt, unsigned int max_iterations, double tol)
{
  StepInfo info;
  old_solution = solution;
  double residual = -1;  // Newton: residual norm at the current iterate (< 0: not yet known)
  // Anderson: the last Picard solves g_j and their residuals f_j = g_j - x_j of this step.
  std::vector<TrilinosWrappers::MPI::Vector> g_history, f_history;
  double last_change = std::numeric_limits<double>::infinity();
  for (unsigned int it = 0; it < std::max(1u, max_iterations); ++it)
  {
    TrilinosWrappers::MPI::Vector previous(flow_owned, comm);
    previous = solution;
    const bool newton = cfg.newton && have_iterate;
    // The range tally sees the state at the start of the step: the step's first assembly.
    tally_weight = range_tally && dt > 0 && cfg.track_phase && it == 0 ? dt : 0.0;
    if (newton && residual < 0)
    {
      residual = flow_residual_norm(dt, previous);  // times itself as assembly
      tally_weight = 0;
    }
    const auto t0 = std::chrono::steady_clock::now();
    assemble_flow(dt, newton);
    tally_weight = 0;
    const auto t1 = std::chrono::steady_clock::now();
    solve_flow();
    const auto t2 = std::chrono::steady_clock::now();
    time_spent.assemble += std::chrono::duration<double>(t1 - t0).count();
    time_spent.solve += std::chrono::duration<double>(t2 - t1).count();
    // Norms on owned (non-ghosted) copies: Trilinos refuses them on ghosted vectors.
    TrilinosWrappers::MPI::Vector x(flow_owned, comm);
    x = solution;
    if (!std::isfinite(x.l2_norm()))
      throw std::runtime_error("mu_i_2d: the flow solve produced NaN/Inf (time step too large, "
                               "or a setting the model cannot represent)");
    TrilinosWrappers::MPI::Vector delta(flow_owned, comm);
    delta = x;
    delta -= previous;
    double lambda = 1;
    if (newton)
    {
      // Backtracking on the residual norm (Newton's direction descends on it): the full step
      // overshoots where the tangent along D is soft (mu(I) nearly flat) or the iterate crosses
      // the yield surface. After max_halvings without decrease: a Picard iterate instead.
      constexpr unsigned int max_halvings = 8;
      unsigned int halvings = 0;
      double r = flow_residual_norm(dt, x);
      // Armijo decrease, or a residual at round-off (where no decrease can be seen).
      const auto accepted = [&](double r_new) {
        return r_new <= (1 - 1e-4 * lambda) * residual || r_new <= 1e-11 * residual_scale;
      };
      while (!accepted(r) && halvings < max_halvings)
      {
        lambda *= 0.5;
        ++halvings;
        x = previous;
        x.add(lambda, delta);
        solution = x;
        r = flow_residual_norm(dt, x);
      }
      stats.halvings += halvings;
      if (!accepted(r))
      {
        ++stats.newton_fallbacks;
        solution = previous;
        const auto t3 = std::chrono::steady_clock::now();
        assemble_flow(dt, false);
        const auto t4 = std::chrono::steady_clock::now();
        solve_flow();
        time_spent.assemble += std::chrono::duration<double>(t4 - t3).count();
        time_spent.solve += std::chrono::duration<double>(std::chrono::steady_clock::now() - t4).count();
        x = solution;
        delta = x;
        delta -= previous;
        lambda = 1;
        r = -1;  // recomputed at the next iterate
      }
      residual = r;
    }
    const double norm = velocity_norm(x), change = velocity_norm(delta);
    info.picard_change = norm > 0 ? lambda * change / norm : 0;
    info.iterations = it + 1;
    if (!newton && cfg.anderson_depth > 0 && info.picard_change >= tol && it + 1 < max_iterations)
    {
      // Mix only while the iterates contract: from a rigid start the capped material's Picard
      // map is nearly linear, u -> 1.2 u, whose extrapolated fixed point is u = 0, not the
      // flow. A change that did not fall restarts the history (this solve starts the next).
      if (!(change < last_change))
      {
        g_history.clear();
        f_history.clear();
      }
      last_change = change;
      anderson_mix(x, delta, g_history, f_history);
    }
    // A damped Newton step is not a converged one.
    if (info.picard_change < tol && lambda == 1)
      break;
  }
  stats.nonlinear_iterations += info.iterations;
  ++stats.steps;
  stats.max_nonlinear_iterations = std::max(stats.max_nonlinear_iterations, info.iterations);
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

void TwoPhaseSolver::anderson_mix(TrilinosWrappers::MPI::Vector& g,
                                  const TrilinosWrappers::MPI::Vector& f,
                                  std::vector<TrilinosWrappers::MPI::Vector>& g_history,
                                  std::vector<TrilinosWrappers::MPI::Vector>& f_history)
{
  // min_gamma || f - sum_j gamma_j (f - f_j) || over the velocity coefficients, then
  // x = g - sum_j gamma_j (g - g_j): the combination sum_j alpha_j g_j (sum alpha_j = 1) of the
  // Picard solves whose residuals combine smallest (Walker & Ni 2011, in differences against the
  // newest). Differences of iterates meet the homogeneous constraints, so x meets them all.
  const unsigned int m = f_history.size();
  TrilinosWrappers::MPI::Vector mixed(g);
  if (m > 0)
  {
    std::vector<TrilinosWrappers::MPI::Vector> df(m, f), dg(m, g);
    for (unsigned int j = 0; j < m; ++j)
    {
      df[j] -= f_history[j];
      dg[j] -= g_history[j];
    }
    FullMatrix<double> M(m, m);
    Vector<double> rhs(m), gamma(m);
    double trace = 0;
    for (unsigned int i = 0; i < m; ++i)
    {
      rhs(i) = velocity_dot(df[i], f);
      for (unsigned int j = 0; j <= i; ++j)
        M(i, j) = M(j, i) = velocity_dot(df[i], df[j]);
      trace += M(i, i);
    }
    if (trace > 0)
    {
      // Normal equations with a tiny Tikhonov term against nearly parallel differences.
      for (unsigned int i = 0; i < m; ++i)
        M(i, i) += 1e-10 * trace;
      M.gauss_jordan();
      M.vmult(gamma, rhs);
      // Weights of the combination: alpha_j = gamma_j on the history, 1 - sum gamma on g.
      // A wild extrapolation (sum |alpha| > max_weight) is refused: plain Picard, new history.
      // (A linear contraction by lambda asks for 1/(1 - lambda): 8 at lambda = 0.88.)
      constexpr double max_weight = 100;
      double sum_gamma = 0, sum_abs = 0;
      for (unsigned int j = 0; j < m; ++j)
      {
        sum_gamma += gamma(j);
        sum_abs += std::abs(gamma(j));
      }
      sum_abs += std::abs(1 - sum_gamma);
      if (std::isfinite(sum_abs) && sum_abs <= max_weight)
        for (unsigned int j = 0; j < m; ++j)
          mixed.add(-gamma(j), dg[j]);
      else
      {
        g_history.clear();
        f_history.clear();
      }
    }
  }
  g_history.push_back(g);
  f_history.push_back(f);
  if (g_history.size() > cfg.anderson_depth)
  {
    g_history.erase(g_history.begin());
    f_history.erase(f_history.begin());
  }
  flow_constraints.distribute(mixed);
  solution = mixed;
  g = mixed;
}

unsigned int TwoPhaseSolver::solve_steady(double tol, unsigned int max_iterations)
{
  // One step of zero length iterated to tol (one nonlinear loop, one Anderson history).
  const StepInfo info = iterate_step(0, max_iterations, tol);
  if (info.picard_change < tol)
    return info.iterations;
  throw std::runtime_error(std::string("mu_i_2d: the steady ") + (cfg.newton ? "Newton" : "Picard") +
                           " iteration did not converge");
}

}  // namespace viscol::mu_i_2d
