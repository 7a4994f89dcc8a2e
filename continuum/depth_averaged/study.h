#pragma once
// Verification of the depth-averaged solver against references that do not come from one of its
// own runs: the Coulomb collapse of a column on a flat bed stops at the exact time
// t* = 2 / mu sqrt(H0 / g) (the front of the frictional dam break, Mangeney et al. 2000, decelerates
// at mu g from 2 sqrt(g H0)); its runouts are Richardson-extrapolated from a sequence of meshes
// (1x to 2^(levels-1) x). Used by `viscol bench --target depth-averaged` (docs/depth_averaged.md).

#include "continuum/depth_averaged/solver.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace viscol::depth_averaged
{
/// A rectangular column of height H0 and length L0 = H0 / aspect at the back wall of a flat
/// channel, Coulomb friction mu, released at rest.
struct CoulombColumn
{
  double aspect = 1;      // a = H0 / L0
  double mu = 0.3;        // tan(delta)
  double H0 = 0.025;      // m
  double gravity = 9.81;  // m/s^2
  double channel = 0.3;   // m, long enough for the deposit
  double L0() const { return H0 / aspect; }
  /// The exact stopping time 2 / mu sqrt(H0 / g).
  double exact_stop_time() const;
  ShallowProblem problem(int n_cells) const;
};

/// One run: to rest (every cell's q = 0) or the time cap.
struct CoulombRun
{
  int n_cells = 0;
  long n_steps = 0;
  long cell_steps = 0;          // sum over the steps of the cells of the mesh
  double stop_time = 0;         // s, first time all cells are at rest
  bool stopped = false;
  double runout_1e2 = 0;        // m, front at h = 1e-2 H0 of the deposit
  double runout_1e3 = 0;        // m, front at h = 1e-3 H0
  double wall_s = 0, cpu_s = 0;  // solver time (wall clock, this thread's CPU)
};

/// Runs the column on a uniform mesh of n_cells with the scheme; stops at rest or at 3 t*.
CoulombRun run_coulomb_column(const CoulombColumn& c, int n_cells, const SchemeSettings& scheme);

/// Richardson extrapolation of a sequence on meshes refined by 2: from the last three values,
/// the observed order p and the limit. When the last differences do not shrink (p not in
/// [0.3, 4]), p = 1 is assumed (first order: the wet-dry front).
struct Richardson
{
  double limit = 0, order = 1;
  bool observed = false;  // p came from the data
};
Richardson richardson(const std::vector<double>& values);

/// This thread's CPU time (s).
double thread_cpu_seconds();

/// The convergence study: for each aspect ratio and mu, meshes base_cells_per_L0 x 2^i
/// (i < levels, cells counted over L0 = H0 of the a = 1 column, i.e. dx = H0 / base), for each
/// scheme. Returns the JSON table; `markdown` receives the table of docs/depth_averaged.md.
struct StudyScheme
{
  std::string name;
  SchemeSettings scheme;
};
nlohmann::ordered_json coulomb_study(const std::vector<double>& aspects, const std::vector<double>& mus,
                                     const std::vector<StudyScheme>& schemes, int base_cells_per_H0,
                                     int levels, std::string& markdown);

}  // namespace viscol::depth_averaged
