#include "coupling/collapse/column.h"

namespace viscol
{
void ColumnGeometry::validate() const
{
  if (channel_length <= length)
    throw InputError("column/channel_length: must exceed column/length (the column must fit)");
}

void ColumnGeometry::declare(Parameters& prm, const std::string& s)
{
  prm.declare(s + "/length", "0.025", Pattern::real(1e-4, 100), "m", "Initial column length L0");
  prm.declare(s + "/height", "0.025", Pattern::real(1e-4, 100), "m", "Initial column height H0");
  prm.declare(s + "/channel_length", "0.125", Pattern::real(1e-4, 1000), "m",
              "Channel length from the back wall (x = 0) to the outflow end");
  prm.declare(s + "/slope", "0", Pattern::real(-45, 45), "deg",
              "Bed inclination; positive slopes down in +x");
  prm.add_check([s](const Parameters& p) { parse(p, s).validate(); });
}

ColumnGeometry ColumnGeometry::parse(const Parameters& prm, const std::string& s)
{
  ColumnGeometry g;
  g.length = prm.get_double(s + "/length");
  g.height = prm.get_double(s + "/height");
  g.channel_length = prm.get_double(s + "/channel_length");
  g.slope_deg = prm.get_double(s + "/slope");
  return g;
}

}  // namespace viscol
