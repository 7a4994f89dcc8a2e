#pragma once
// The released column of a collapse, shared by every collapse model (section `column`).
// A quasi-2-D slice: the column of length L0 and height H0 rests against the back wall at x = 0
// of a horizontal channel of length `channel_length`; the gate at x = L0 is removed at t = 0.

#include "coupling/common/parameters.h"

namespace viscol
{
struct ColumnGeometry
{
  // Default: the 25 mm FAM column, channel 5 L0: its DEM collapse runs to rest in minutes on 2
  // cores, a 40 mm column's in over 20 min (docs/dem_collapse.md).
  double length = 0.025;          // m, L0
  double height = 0.025;          // m, H0
  double channel_length = 0.125;  // m, domain length in x from the back wall
  double slope_deg = 0;          // degrees, bed inclination (positive: downhill in +x)

  double aspect_ratio() const { return height / length; }
  void validate() const;

  static void declare(Parameters& prm, const std::string& section = "column");
  static ColumnGeometry parse(const Parameters& prm, const std::string& section = "column");
};

}  // namespace viscol
