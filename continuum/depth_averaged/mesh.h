#pragma once
// The 1-D channel mesh of the depth-averaged solver: a deal.II Triangulation<1> with an FE_DGQ(0)
// DoFHandler (cell averages), adaptive refinement/coarsening with SolutionTransfer, VTU output.
// All deal.II lives in mesh.cc; the solver sees the active cells as plain arrays sorted by x.

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace viscol::depth_averaged
{
class Mesh1D
{
public:
  /// A uniform mesh of n_cells on [x_min, x_max], or the 1-D mesh in `mesh_file` (read with
  /// deal.II GridIn, format by extension, e.g. .msh) when it is not empty.
  Mesh1D(double x_min, double x_max, int n_cells, const std::string& mesh_file = "");
  ~Mesh1D();
  Mesh1D(const Mesh1D&) = delete;
  Mesh1D& operator=(const Mesh1D&) = delete;

  int n_cells() const { return static_cast<int>(centre.size()); }
  const std::vector<double>& centres() const { return centre; }
  const std::vector<double>& widths() const { return width; }
  const std::vector<int>& levels() const { return level; }
  double x_min() const { return left; }
  double x_max() const { return right; }

  /// flags[k] for the k-th cell in x order: +1 refine, -1 coarsen, 0 keep; refinement stops at
  /// `max_level` above the initial mesh. Cell averages in `fields` (x order) are carried over
  /// with deal.II SolutionTransfer (DGQ0: children inherit, parents average: conservative).
  void adapt(const std::vector<int>& flags, const std::vector<std::vector<double>*>& fields,
             int max_level);

  /// Rebuilds the initial mesh and refines it into the mesh whose active cells (x order) have
  /// these centres and levels (a checkpoint of an adapted mesh; docs/checkpoints.md). Returns
  /// false, leaving the rebuilt mesh as it came out, when those cells are not a refinement of
  /// the initial mesh (another mesh or a damaged record).
  bool refine_like(const std::vector<double>& centres, const std::vector<int>& levels);

  /// A VTU file (deal.II DataOut) of cell fields (x order), with the time in its field data.
  std::string vtu(const std::vector<std::pair<std::string, const std::vector<double>*>>& fields,
                  double time) const;
  /// A PVD collection of (time, file name) records.
  static std::string pvd(const std::vector<std::pair<double, std::string>>& records);

private:
  struct Impl;
  std::unique_ptr<Impl> impl;
  std::vector<double> centre, width;
  std::vector<int> level;
  double left = 0, right = 0;
  void make_initial();  // the uniform or file mesh of the constructor
  void rebuild();
};

}  // namespace viscol::depth_averaged
