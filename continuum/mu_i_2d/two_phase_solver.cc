// TwoPhaseSolver: mesh, degrees of freedom, adaptation, measurements and output.
// The flow solve is in flow.cc, the level set in phase.cc.
#include "continuum/mu_i_2d/two_phase_solver.h"

#include "continuum/mu_i_2d/channel_mesh.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace viscol::mu_i_2d
{
using namespace dealii;

namespace
{
/// c = 1/(1 + exp(-s/eps)): the equilibrium profile of the conservative level set.
double logistic(double s, double eps) { return 0.5 * (1 + std::tanh(0.5 * s / eps)); }
/// |gamma_dot| = sqrt(2 D:D).
double shear_rate(const SymmetricTensor<2, 2>& D) { return std::sqrt(2 * (D * D)); }
}  // namespace

TwoPhaseSolver::TwoPhaseSolver(const FlowConfig& config, MPI_Comm c)
    : cfg(config),
      comm(c),
      tria(c, Triangulation<2>::limit_level_difference_at_vertices),
      fe_flow(FE_Q<2>(2), 2, FE_Q<2>(1), 1),
      fe_phase(2),
      dof_flow(tria),
      dof_phase(tria)
{
}

TwoPhaseSolver::~TwoPhaseSolver()
{
  dof_flow.clear();
  dof_phase.clear();
}

unsigned long TwoPhaseSolver::n_cells() const { return tria.n_global_active_cells(); }

void TwoPhaseSolver::make_coarse_mesh()
{
  if (!cfg.mesh_file.empty())
  {
    ChannelMeshSpec spec;
    spec.file = cfg.mesh_file;
    spec.length = cfg.length;
    spec.min_height = cfg.mesh_min_height;
    spec.max_cell = cfg.mesh_max_cell;
    spec.walls_free_slip = cfg.side_walls_free_slip;
    Triangulation<2> coarse;
    cfg.height = read_channel_mesh(spec, coarse);
    tria.copy_triangulation(coarse);
    double smallest = std::numeric_limits<double>::max();
    for (const auto& cell : tria.active_cell_iterators())
      smallest = std::min({smallest, cell->extent_in_direction(0), cell->extent_in_direction(1)});
    h_fine = smallest / std::pow(2.0, cfg.adaptive_levels);
    eps = cfg.interface_width_cells * h_fine;
    return;
  }
  GridGenerator::subdivided_hyper_rectangle(tria, {cfg.coarse_nx, cfg.coarse_nz}, Point<2>(0, 0),
                                            Point<2>(cfg.length, cfg.height), true);
  if (cfg.periodic_x)
  {
    std::vector<GridTools::PeriodicFacePair<Triangulation<2>::cell_iterator>> faces;
    GridTools::collect_periodic_faces(tria, 0, 1, 0, faces);
    tria.add_periodicity(faces);
  }
  h_fine = std::min(cfg.length / cfg.coarse_nx, cfg.height / cfg.coarse_nz) /
           std::pow(2.0, cfg.adaptive_levels);
  eps = cfg.interface_width_cells * h_fine;
}

void TwoPhaseSolver::save(const std::string& prefix) const
{
  // The transfers attach u, p and c to the cells; save() writes them with the forest. Both
  // vectors are ghosted, as prepare_for_serialization wants.
  parallel::distributed::SolutionTransfer<2, TrilinosWrappers::MPI::Vector> flow_transfer(dof_flow);
  parallel::distributed::SolutionTransfer<2, TrilinosWrappers::MPI::Vector> phase_transfer(dof_phase);
  flow_transfer.prepare_for_serialization(solution);
  phase_transfer.prepare_for_serialization(phase);
  tria.save(prefix);
}

void TwoPhaseSolver::load(const std::string& prefix)
{
  make_coarse_mesh();
  tria.load(prefix);
  setup_dofs();
  TrilinosWrappers::MPI::Vector u(flow_owned, comm), c(phase_owned, comm);
  parallel::distributed::SolutionTransfer<2, TrilinosWrappers::MPI::Vector> flow_transfer(dof_flow);
  parallel::distributed::SolutionTransfer<2, TrilinosWrappers::MPI::Vector> phase_transfer(dof_phase);
  flow_transfer.deserialize(u);  // same order as in save()
  phase_transfer.deserialize(c);
  flow_constraints.distribute(u);
  phase_constraints.distribute(c);
  solution = u;
  old_solution = u;
  phase = c;
  have_iterate = true;  // the stored u, p are the last iterate: lag the viscosity from them
}

void TwoPhaseSolver::setup(const std::function<double(double, double)>& signed_distance)
{
  initial_distance = signed_distance;
  make_coarse_mesh();

  auto init_phase = [&] {
    TrilinosWrappers::MPI::Vector c(phase_owned, comm);
    const bool track = cfg.track_phase;
    const double e = eps;
    auto f = [this, track, e](const Point<2>& p) {
      return track ? logistic(initial_distance(p[0], p[1]), e) : 1.0;
    };
    VectorTools::interpolate(dof_phase, ScalarFunctionFromFunctionObject<2>(f), c);
    phase_constraints.distribute(c);
    phase = c;
  };
  setup_dofs();
  init_phase();
  for (unsigned int l = 0; l < cfg.adaptive_levels && cfg.track_phase; ++l)
  {
    flag_cells();
    tria.execute_coarsening_and_refinement();
    setup_dofs();
    init_phase();
  }
}

void TwoPhaseSolver::setup_dofs()
{
  dof_flow.distribute_dofs(fe_flow);
  // Velocity first, then pressure (each rank owns one contiguous range of each): the block
  // preconditioner splits vectors by this numbering.
  DoFRenumbering::component_wise(dof_flow, std::vector<unsigned int>{0, 0, 1});
  n_velocity = DoFTools::count_dofs_per_fe_block(dof_flow, std::vector<unsigned int>{0, 0, 1})[0];
  dof_phase.distribute_dofs(fe_phase);
  flow_owned = dof_flow.locally_owned_dofs();
  phase_owned = dof_phase.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_flow, flow_relevant);
  DoFTools::extract_locally_relevant_dofs(dof_phase, phase_relevant);
  velocity_owned = flow_owned.get_view(0, n_velocity);
  velocity_relevant = flow_relevant.get_view(0, n_velocity);
  pressure_owned = flow_owned.get_view(n_velocity, dof_flow.n_dofs());
  pressure_relevant = flow_relevant.get_view(n_velocity, dof_flow.n_dofs());

  const FEValuesExtractors::Vector velocity(0);
  flow_constraints.clear();
  flow_constraints.reinit(flow_relevant);
  DoFTools::make_hanging_node_constraints(dof_flow, flow_constraints);
  if (cfg.periodic_x)
    DoFTools::make_periodicity_constraints(dof_flow, 0, 1, 0, flow_constraints);
  const ComponentMask all = fe_flow.component_mask(velocity);
  const ComponentMask ux_only(std::vector<bool>{true, false, false});
  const ComponentMask uz_only(std::vector<bool>{false, true, false});
  const Functions::ZeroFunction<2> zero(3);
  if (!cfg.periodic_x)
    for (types::boundary_id id : {0, 1})
      VectorTools::interpolate_boundary_values(dof_flow, id, zero, flow_constraints,
                                               cfg.side_walls_free_slip ? ux_only : all);
  VectorTools::interpolate_boundary_values(
      dof_flow, 2, zero, flow_constraints,
      cfg.bottom == BottomCondition::no_slip ? all : uz_only);
  flow_constraints.close();

  phase_constraints.clear();
  phase_constraints.reinit(phase_relevant);
  DoFTools::make_hanging_node_constraints(dof_phase, phase_constraints);
  if (cfg.periodic_x)
    DoFTools::make_periodicity_constraints(dof_phase, 0, 1, 0, phase_constraints);
  phase_constraints.close();

  {
    DynamicSparsityPattern dsp(flow_relevant);
    DoFTools::make_sparsity_pattern(dof_flow, dsp, flow_constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp, flow_owned, comm, flow_relevant);
    flow_matrix.reinit(flow_owned, flow_owned, dsp, comm);
  }
  if (cfg.iterative_solver)
    setup_block_preconditioner_matrices();
  {
    DynamicSparsityPattern dsp(phase_relevant);
    DoFTools::make_sparsity_pattern(dof_phase, dsp, phase_constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp, phase_owned, comm, phase_relevant);
    phase_matrix.reinit(phase_owned, phase_owned, dsp, comm);
  }
  solution.reinit(flow_owned, flow_relevant, comm);
  old_solution.reinit(flow_owned, flow_relevant, comm);
  flow_rhs.reinit(flow_owned, comm);
  phase.reinit(phase_owned, phase_relevant, comm);
  phase_rhs.reinit(phase_owned, comm);
}

void TwoPhaseSolver::setup_block_preconditioner_matrices()
{
  // Split the constraints: hanging-node, periodicity and Dirichlet lines never couple velocity
  // and pressure dofs.
  velocity_constraints.clear();
  velocity_constraints.reinit(velocity_relevant);
  pressure_constraints.clear();
  pressure_constraints.reinit(pressure_relevant);
  for (const auto& line : flow_constraints.get_lines())
  {
    const bool is_u = line.index < n_velocity;
    const types::global_dof_index shift = is_u ? 0 : n_velocity;
    AffineConstraints<double>& target = is_u ? velocity_constraints : pressure_constraints;
    target.add_line(line.index - shift);
    for (const auto& [j, w] : line.entries)
    {
      if ((j < n_velocity) != is_u)
        throw std::logic_error("mu_i_2d: a constraint couples velocity and pressure");
      target.add_entry(line.index - shift, j - shift, w);
    }
    target.set_inhomogeneity(line.index - shift, line.inhomogeneity);
  }
  velocity_constraints.close();
  pressure_constraints.close();

  DynamicSparsityPattern du(velocity_relevant), dp(pressure_relevant);
  std::vector<types::global_dof_index> dofs(fe_flow.n_dofs_per_cell()), udofs, pdofs;
  for (const auto& cell : dof_flow.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    cell->get_dof_indices(dofs);
    udofs.clear();
    pdofs.clear();
    for (unsigned int i = 0; i < dofs.size(); ++i)
      if (fe_flow.system_to_component_index(i).first < 2)
        udofs.push_back(dofs[i]);
      else
        pdofs.push_back(dofs[i] - n_velocity);
    velocity_constraints.add_entries_local_to_global(udofs, du, false);
    pressure_constraints.add_entries_local_to_global(pdofs, dp, false);
  }
  SparsityTools::distribute_sparsity_pattern(du, velocity_owned, comm, velocity_relevant);
  SparsityTools::distribute_sparsity_pattern(dp, pressure_owned, comm, pressure_relevant);
  velocity_matrix.reinit(velocity_owned, velocity_owned, du, comm);
  pressure_mass.reinit(pressure_owned, pressure_owned, dp, comm);
  pressure_laplace.reinit(pressure_owned, pressure_owned, dp, comm);
}

void TwoPhaseSolver::flag_cells()
{
  const QGauss<2> centre(1);
  FEValues<2> fv(fe_flow, centre, update_gradients);
  FEValues<2> pv(fe_phase, centre, update_values);
  Vector<double> c_local(fe_phase.n_dofs_per_cell());
  std::vector<SymmetricTensor<2, 2>> D(1);
  std::vector<double> c(1);
  const FEValuesExtractors::Vector velocity(0);
  const unsigned int max_level = cfg.adaptive_levels;
  constexpr double band = 1e-3;  // cells holding 1e-3 < c < 1 - 1e-3 are in the interface band
  for (const auto& cell : dof_phase.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    cell->get_dof_values(phase, c_local);
    const double cmin = *std::min_element(c_local.begin(), c_local.end());
    const double cmax = *std::max_element(c_local.begin(), c_local.end());
    const bool interface = cfg.track_phase && cmax > band && cmin < 1 - band;
    const DoFHandler<2>::active_cell_iterator fcell(&tria, cell->level(), cell->index(), &dof_flow);
    fv.reinit(fcell);
    pv.reinit(cell);
    fv[velocity].get_function_symmetric_gradients(solution, D);
    pv.get_function_values(phase, c);
    const bool flowing = c[0] > 0.5 && shear_rate(D[0]) > cfg.flowing_shear_rate;
    const unsigned int level = cell->level();
    if ((interface || flowing) && level < max_level)
      cell->set_refine_flag();
    else if (!interface && !flowing && level > 0)
      cell->set_coarsen_flag();
  }
}

void TwoPhaseSolver::adapt_mesh()
{
  if (cfg.adaptive_levels == 0)
    return;
  const auto t0 = std::chrono::steady_clock::now();
  flag_cells();
  tria.prepare_coarsening_and_refinement();
  parallel::distributed::SolutionTransfer<2, TrilinosWrappers::MPI::Vector> flow_transfer(dof_flow);
  parallel::distributed::SolutionTransfer<2, TrilinosWrappers::MPI::Vector> phase_transfer(dof_phase);
  flow_transfer.prepare_for_coarsening_and_refinement(solution);
  phase_transfer.prepare_for_coarsening_and_refinement(phase);
  tria.execute_coarsening_and_refinement();
  setup_dofs();
  TrilinosWrappers::MPI::Vector u(flow_owned, comm), c(phase_owned, comm);
  flow_transfer.interpolate(u);
  phase_transfer.interpolate(c);
  flow_constraints.distribute(u);
  phase_constraints.distribute(c);
  solution = u;
  old_solution = u;
  phase = c;
  time_spent.adapt += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double TwoPhaseSolver::advective_time_step(double cfl) const
{
  const QGauss<2> quad(2);
  FEValues<2> fv(fe_flow, quad, update_values);
  std::vector<Tensor<1, 2>> u(quad.size());
  const FEValuesExtractors::Vector velocity(0);
  double rate = 0;  // max |u| / h
  for (const auto& cell : dof_flow.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    fv.reinit(cell);
    fv[velocity].get_function_values(solution, u);
    const double h = std::min(cell->extent_in_direction(0), cell->extent_in_direction(1));
    for (const auto& v : u)
      rate = std::max(rate, v.norm() / h);
  }
  rate = Utilities::MPI::max(rate, comm);
  return rate > 0 ? cfl / rate : std::numeric_limits<double>::infinity();
}

double TwoPhaseSolver::phase_volume() const
{
  const QGauss<2> quad(3);
  FEValues<2> pv(fe_phase, quad, update_values | update_JxW_values);
  std::vector<double> c(quad.size());
  double v = 0;
  for (const auto& cell : dof_phase.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      pv.reinit(cell);
      pv.get_function_values(phase, c);
      for (unsigned int q = 0; q < quad.size(); ++q)
        v += c[q] * pv.JxW(q);
    }
  return Utilities::MPI::sum(v, comm);
}

double TwoPhaseSolver::max_granular_speed() const
{
  const QGauss<2> quad(3);
  FEValues<2> fv(fe_flow, quad, update_values);
  FEValues<2> pv(fe_phase, quad, update_values);
  std::vector<Tensor<1, 2>> u(quad.size());
  std::vector<double> c(quad.size());
  const FEValuesExtractors::Vector velocity(0);
  double m = 0;
  for (const auto& cell : dof_flow.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fv.reinit(cell);
      pv.reinit(DoFHandler<2>::active_cell_iterator(&tria, cell->level(), cell->index(), &dof_phase));
      fv[velocity].get_function_values(solution, u);
      pv.get_function_values(phase, c);
      for (unsigned int q = 0; q < quad.size(); ++q)
        if (c[q] >= 0.5)
          m = std::max(m, u[q].norm());
    }
  return Utilities::MPI::max(m, comm);
}

bool TwoPhaseSolver::finite() const
{
  TrilinosWrappers::MPI::Vector u(flow_owned, comm), c(phase_owned, comm);
  u = solution;
  c = phase;
  return std::isfinite(u.l2_norm()) && std::isfinite(c.l2_norm());
}

SurfaceProfile TwoPhaseSolver::surface_profile(unsigned int n, double time, ProfileMethod method) const
{
  // contour: c sampled at samples_per_cell + 1 heights per cell, the c = 1/2 crossing by linear
  // interpolation. depth_integral: m_j = sum over the cells crossed by x = x_j of
  // int c(x_j, z) dz; the cells are axis-aligned rectangles, so at fixed x the Q2 phase is a
  // quadratic in z and the 2-point Gauss rule (3 here, for safety) integrates it exactly.
  // thickness: the equilibrium profile of the re-initialisation on the bed (z = 0) under a
  // surface at z = t is c = 1/(1 + exp((z - t)/eps)), whose integral over z >= 0 is
  // m = eps ln(1 + exp(t/eps)); inverted, t = eps ln(exp(m/eps) - 1)
  //   = m + eps ln(1 - exp(-m/eps)), and t = 0 for m <= eps ln 2 (a halo, no layer).
  // t -> m for m >> eps; a film of sharp thickness 0 still holds m = eps ln 2 (docs/mu_i_2d.md).
  constexpr unsigned int samples_per_cell = 4;  // z samples inside each cell (Q2 phase)
  const QGauss<1> z_rule(3);
  const bool integral = method != ProfileMethod::contour;
  std::vector<double> h(n, 0.0);
  const double dx = cfg.length / n;
  Vector<double> c_local(fe_phase.n_dofs_per_cell());
  double c_z[samples_per_cell + 1];
  const auto c_at = [&](double xi, double eta) {
    const Point<2> unit(xi, eta);
    double v = 0;
    for (unsigned int i = 0; i < c_local.size(); ++i)
      v += c_local[i] * fe_phase.shape_value(i, unit);
    return v;
  };
  for (const auto& cell : dof_phase.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    const Point<2> lo = cell->vertex(0), hi = cell->vertex(3);
    const long j0 = std::max(0L, static_cast<long>(std::ceil(lo[0] / dx - 0.5)));
    const long j1 = std::min(static_cast<long>(n) - 1, static_cast<long>(std::ceil(hi[0] / dx - 0.5)) - 1);
    if (j1 < j0)
      continue;
    cell->get_dof_values(phase, c_local);
    for (long j = j0; j <= j1; ++j)
    {
      const double xi = ((j + 0.5) * dx - lo[0]) / (hi[0] - lo[0]);
      if (integral)
      {
        double v = 0;
        for (unsigned int q = 0; q < z_rule.size(); ++q)
          v += z_rule.weight(q) * c_at(xi, z_rule.point(q)[0]);
        h[j] += v * (hi[1] - lo[1]);
        continue;
      }
      for (unsigned int k = 0; k <= samples_per_cell; ++k)
        c_z[k] = c_at(xi, double(k) / samples_per_cell);
      // Highest sample with c >= 1/2, then the crossing above it by linear interpolation.
      for (int k = samples_per_cell; k >= 0; --k)
        if (c_z[k] >= 0.5)
        {
          const double dz = (hi[1] - lo[1]) / samples_per_cell;
          double z = lo[1] + k * dz;
          if (k < int(samples_per_cell))
            z += dz * (c_z[k] - 0.5) / (c_z[k] - c_z[k + 1]);
          h[j] = std::max(h[j], z);
          break;
        }
    }
  }
  SurfaceProfile p;
  p.time = time;
  // Each column point lies in exactly one cell of each layer (x_j in [lo, hi)): the thickness
  // is the sum of the ranks' parts, the contour their maximum.
  MPI_Allreduce(MPI_IN_PLACE, h.data(), static_cast<int>(n), MPI_DOUBLE, integral ? MPI_SUM : MPI_MAX,
                comm);
  if (method == ProfileMethod::thickness)
  {
    const double m_min = eps * std::log(2.0);
    for (double& m : h)
      m = m > m_min ? m + eps * std::log(-std::expm1(-m / eps)) : 0.0;
  }
  p.h = h;
  p.x.resize(n);
  for (unsigned int j = 0; j < n; ++j)
    p.x[j] = (j + 0.5) * dx;
  return p;
}

double TwoPhaseSolver::relative_l2_error_ux(const std::function<double(double)>& exact) const
{
  const QGauss<2> quad(4);
  FEValues<2> fv(fe_flow, quad, update_values | update_quadrature_points | update_JxW_values);
  std::vector<Tensor<1, 2>> u(quad.size());
  const FEValuesExtractors::Vector velocity(0);
  double err[2] = {0, 0};
  for (const auto& cell : dof_flow.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fv.reinit(cell);
      fv[velocity].get_function_values(solution, u);
      for (unsigned int q = 0; q < quad.size(); ++q)
      {
        const double e = exact(fv.quadrature_point(q)[1]);
        err[0] += (u[q][0] - e) * (u[q][0] - e) * fv.JxW(q);
        err[1] += e * e * fv.JxW(q);
      }
    }
  Utilities::MPI::sum(err, comm, err);
  return std::sqrt(err[0] / err[1]);
}

double TwoPhaseSolver::velocity_x_at(double x, double z) const
{
  Vector<double> local(fe_flow.n_dofs_per_cell());
  double value = -std::numeric_limits<double>::max();
  const double tol = 1e-12 * std::max(cfg.length, cfg.height);
  for (const auto& cell : dof_flow.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    const Point<2> lo = cell->vertex(0), hi = cell->vertex(3);
    if (x < lo[0] - tol || x > hi[0] + tol || z < lo[1] - tol || z > hi[1] + tol)
      continue;
    const Point<2> unit(std::clamp((x - lo[0]) / (hi[0] - lo[0]), 0.0, 1.0),
                        std::clamp((z - lo[1]) / (hi[1] - lo[1]), 0.0, 1.0));
    cell->get_dof_values(solution, local);
    double v = 0;
    for (unsigned int i = 0; i < local.size(); ++i)
      if (fe_flow.system_to_component_index(i).first == 0)
        v += local[i] * fe_flow.shape_value_component(i, unit, 0);
    value = std::max(value, v);
  }
  return Utilities::MPI::max(value, comm);
}

std::string TwoPhaseSolver::write_vtu(const std::string& directory, unsigned int index) const
{
  // Cell data at the cell centre: mixture viscosity, I_c, I_v of the granular phase, rank.
  Vector<float> eta(tria.n_active_cells()), Ic(tria.n_active_cells()), Iv(tria.n_active_cells()),
      rank(tria.n_active_cells());
  {
    const QGauss<2> centre(1);
    FEValues<2> fv(fe_flow, centre, update_values | update_gradients);
    FEValues<2> pv(fe_phase, centre, update_values);
    std::vector<SymmetricTensor<2, 2>> D(1);
    std::vector<double> p(1), c(1);
    const FEValuesExtractors::Vector velocity(0);
    const FEValuesExtractors::Scalar pressure(2);
    const double my_rank = Utilities::MPI::this_mpi_process(comm);
    for (const auto& cell : dof_flow.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        fv.reinit(cell);
        pv.reinit(DoFHandler<2>::active_cell_iterator(&tria, cell->level(), cell->index(), &dof_phase));
        fv[velocity].get_function_symmetric_gradients(solution, D);
        fv[pressure].get_function_values(solution, p);
        pv.get_function_values(phase, c);
        const double cc = std::clamp(c[0], 0.0, 1.0);
        const LocalRheology r = granular_viscosity(cfg.law, cfg.granular, shear_rate(D[0]),
                                                   granular_pressure(p[0], cc));
        const auto i = cell->active_cell_index();
        eta[i] = cc * r.eta + (1 - cc) * cfg.eta_ambient;
        Ic[i] = r.Ic;
        Iv[i] = r.Iv;
        rank[i] = my_rank;
      }
  }
  DataOut<2> out;
  out.attach_triangulation(tria);
  std::vector<std::string> names{"velocity", "velocity", "pressure"};
  std::vector<DataComponentInterpretation::DataComponentInterpretation> kinds{
      DataComponentInterpretation::component_is_part_of_vector,
      DataComponentInterpretation::component_is_part_of_vector,
      DataComponentInterpretation::component_is_scalar};
  out.add_data_vector(dof_flow, solution, names, kinds);
  out.add_data_vector(dof_phase, phase, "phase");
  out.add_data_vector(eta, "viscosity", DataOut<2>::type_cell_data);
  out.add_data_vector(Ic, "I_c", DataOut<2>::type_cell_data);
  out.add_data_vector(Iv, "I_v", DataOut<2>::type_cell_data);
  out.add_data_vector(rank, "rank", DataOut<2>::type_cell_data);
  out.build_patches(2);
  return out.write_vtu_with_pvtu_record(directory + "/", "mu_i_2d", index, comm, 4, 0);
}

}  // namespace viscol::mu_i_2d
