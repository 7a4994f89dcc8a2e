#include "continuum/depth_averaged/mesh.h"

#include "coupling/common/parameters.h"

#include <deal.II/base/data_out_base.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/solution_transfer.h>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <sstream>

namespace viscol::depth_averaged
{
using namespace dealii;

struct Mesh1D::Impl
{
  // 2:1 grading between neighbours keeps the MUSCL slopes on smoothly varying cells.
  Triangulation<1> tria{Triangulation<1>::limit_level_difference_at_vertices};
  FE_DGQ<1> fe{0};
  DoFHandler<1> dof;
  std::vector<DoFHandler<1>::active_cell_iterator> cells;  // x order
  std::vector<types::global_dof_index> dof_of;              // x order -> DoF index
  double x_min = 0, x_max = 0;  // the initial mesh (constructor arguments)
  int n_cells = 0;
  std::string mesh_file;
};

Mesh1D::Mesh1D(double x_min, double x_max, int n_cells, const std::string& mesh_file)
    : impl(std::make_unique<Impl>())
{
  impl->x_min = x_min;
  impl->x_max = x_max;
  impl->n_cells = n_cells;
  impl->mesh_file = mesh_file;
  make_initial();
  impl->dof.reinit(impl->tria);
  rebuild();
}

void Mesh1D::make_initial()
{
  const std::string& mesh_file = impl->mesh_file;
  if (mesh_file.empty())
  {
    if (!(impl->x_max > impl->x_min) || impl->n_cells < 1)
      throw InputError("depth_averaged/n_cells: need at least one cell on a non-empty channel");
    GridGenerator::subdivided_hyper_rectangle(
        impl->tria, std::vector<unsigned int>{static_cast<unsigned>(impl->n_cells)},
        Point<1>(impl->x_min), Point<1>(impl->x_max));
  }
  else
  {
    std::ifstream in(mesh_file);
    if (!in)
      throw InputError("depth_averaged/mesh_file: cannot open '" + mesh_file + "'");
    GridIn<1> grid_in;
    grid_in.attach_triangulation(impl->tria);
    try
    {
      const std::string ext = mesh_file.substr(mesh_file.find_last_of('.') + 1);
      grid_in.read(in, GridIn<1>::parse_format(ext));
    }
    catch (const std::exception& e)
    {
      throw InputError("depth_averaged/mesh_file: cannot read '" + mesh_file + "' as a 1-D mesh");
    }
  }
}

bool Mesh1D::refine_like(const std::vector<double>& centres, const std::vector<int>& levels)
{
  if (centres.size() != levels.size() || centres.empty())
    return false;
  {
    auto fresh = std::make_unique<Impl>();  // a new triangulation (and DoFHandler on it)
    fresh->x_min = impl->x_min;
    fresh->x_max = impl->x_max;
    fresh->n_cells = impl->n_cells;
    fresh->mesh_file = impl->mesh_file;
    impl = std::move(fresh);
  }
  make_initial();
  impl->dof.reinit(impl->tria);
  rebuild();
  const int top = *std::max_element(levels.begin(), levels.end());
  if (top > 30)
    return false;
  // Level by level: refine every active cell that holds a recorded cell of a finer level (the
  // record is x-sorted; a cell holds the recorded centres inside it).
  for (int pass = 0; pass < top; ++pass)
  {
    bool any = false;
    std::size_t j = 0;
    for (const auto& cell : impl->cells)
    {
      const double a = std::min(cell->vertex(0)[0], cell->vertex(1)[0]);
      const double b = std::max(cell->vertex(0)[0], cell->vertex(1)[0]);
      while (j < centres.size() && centres[j] < a)
        ++j;
      for (std::size_t i = j; i < centres.size() && centres[i] < b; ++i)
        if (levels[i] > cell->level())
        {
          cell->set_refine_flag();
          any = true;
          break;
        }
    }
    if (!any)
      break;
    impl->tria.prepare_coarsening_and_refinement();
    impl->tria.execute_coarsening_and_refinement();
    rebuild();
  }
  return centre == centres && level == levels;
}

Mesh1D::~Mesh1D() = default;

void Mesh1D::rebuild()
{
  impl->dof.distribute_dofs(impl->fe);
  auto& cells = impl->cells;
  cells.clear();
  for (const auto& cell : impl->dof.active_cell_iterators())
    cells.push_back(cell);
  std::sort(cells.begin(), cells.end(),
            [](const auto& a, const auto& b) { return a->center()[0] < b->center()[0]; });
  const std::size_t n = cells.size();
  centre.resize(n);
  width.resize(n);
  level.resize(n);
  impl->dof_of.resize(n);
  std::vector<types::global_dof_index> index(1);
  for (std::size_t k = 0; k < n; ++k)
  {
    centre[k] = cells[k]->center()[0];
    width[k] = cells[k]->measure();
    level[k] = cells[k]->level();
    cells[k]->get_dof_indices(index);
    impl->dof_of[k] = index[0];
  }
  left = cells.front()->vertex(0)[0];
  right = cells.back()->vertex(1)[0];
}

void Mesh1D::adapt(const std::vector<int>& flags, const std::vector<std::vector<double>*>& fields,
                   int max_level)
{
  auto& cells = impl->cells;
  bool any = false;
  for (std::size_t k = 0; k < cells.size(); ++k)
  {
    if (flags[k] > 0 && cells[k]->level() < max_level)
    {
      cells[k]->set_refine_flag();
      any = true;
    }
    else if (flags[k] < 0 && cells[k]->level() > 0)
    {
      cells[k]->set_coarsen_flag();
      any = true;
    }
  }
  if (!any)
    return;
  std::vector<Vector<double>> in(fields.size(), Vector<double>(impl->dof.n_dofs()));
  for (std::size_t f = 0; f < fields.size(); ++f)
    for (std::size_t k = 0; k < cells.size(); ++k)
      in[f][impl->dof_of[k]] = (*fields[f])[k];
  SolutionTransfer<1, Vector<double>> transfer(impl->dof);
  impl->tria.prepare_coarsening_and_refinement();
  transfer.prepare_for_coarsening_and_refinement(in);
  impl->tria.execute_coarsening_and_refinement();
  impl->dof.distribute_dofs(impl->fe);
  std::vector<Vector<double>> out(fields.size(), Vector<double>(impl->dof.n_dofs()));
  transfer.interpolate(in, out);
  rebuild();
  for (std::size_t f = 0; f < fields.size(); ++f)
  {
    fields[f]->resize(cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k)
      (*fields[f])[k] = out[f][impl->dof_of[k]];
  }
}

std::string Mesh1D::vtu(const std::vector<std::pair<std::string, const std::vector<double>*>>& fields,
                        double time) const
{
  std::vector<Vector<double>> data(fields.size(), Vector<double>(impl->dof.n_dofs()));
  DataOut<1> data_out;
  data_out.attach_dof_handler(impl->dof);
  for (std::size_t f = 0; f < fields.size(); ++f)
  {
    for (std::size_t k = 0; k < impl->cells.size(); ++k)
      data[f][impl->dof_of[k]] = (*fields[f].second)[k];
    data_out.add_data_vector(data[f], fields[f].first, DataOut<1>::type_dof_data);
  }
  data_out.build_patches();
  DataOutBase::VtkFlags flags;
  flags.time = time;
  data_out.set_flags(flags);
  std::ostringstream s;
  data_out.write_vtu(s);
  return s.str();
}

std::string Mesh1D::pvd(const std::vector<std::pair<double, std::string>>& records)
{
  std::ostringstream s;
  DataOutBase::write_pvd_record(s, records);
  return s.str();
}

}  // namespace viscol::depth_averaged
