#pragma once
// Surface files of the DEM column collapse, written atomically through RunOutput: h(x, t) as
// surface.csv (long format) and as a VTK XML PolyData polyline series (surface.pvd) that
// ParaView overlays on the particles (written by the core's dem/io/vtk.h).

#include "coupling/collapse/metrics.h"
#include "coupling/common/output.h"
#include "dem/particles.h"

#include <string>
#include <vector>

namespace viscol::dem
{
/// VTK XML PolyData of the profile as a polyline in the x-z plane at y = y0 (z = base + h).
std::string surface_vtp(const SurfaceProfile& s, double base_level, double y0);
/// A ParaView collection of (time, file) entries.
std::string pvd(const std::vector<std::pair<double, std::string>>& entries);
/// time_s,x_m,h_m rows for every profile.
std::string surface_csv(const std::vector<SurfaceProfile>& profiles);

/// Keeps the series of one run and writes the index files after each addition.
class CollapseWriter
{
public:
  CollapseWriter(const RunOutput& out, double base_level, double y0)
    : out(out), base(base_level), y0(y0) {}
  void surface(const SurfaceProfile& s);
  void finish(const std::vector<SurfaceProfile>& profiles) const;

private:
  const RunOutput& out;
  double base, y0;
  std::vector<std::pair<double, std::string>> surface_files;
};

}  // namespace viscol::dem
