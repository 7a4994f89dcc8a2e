#include "dem/contact/hertz_mindlin.h"
#include "dem/contact/lubrication.h"

#include <stdexcept>

namespace viscol::dem
{
void ContactModel::validate() const
{
  if (!(youngs_modulus > 0))
    throw std::invalid_argument("contact: youngs_modulus must be > 0");
  if (!(poisson_ratio >= 0 && poisson_ratio < 0.5))
    throw std::invalid_argument("contact: poisson_ratio must be in [0, 0.5)");
  if (!(mu_p >= 0))
    throw std::invalid_argument("contact: mu_p must be >= 0");
  if (!(alpha >= 0))
    throw std::invalid_argument("contact: alpha must be >= 0");
}

void Lubrication::validate() const
{
  if (!(eta_f >= 0))
    throw std::invalid_argument("lubrication: eta_f must be >= 0");
  if (!(gap_min > 0 && gap_max > gap_min))
    throw std::invalid_argument("lubrication: need 0 < gap_min < gap_max");
  if (far_interval < 1)
    throw std::invalid_argument("lubrication: far_interval must be >= 1");
  if (!(far_geometry_accuracy >= 0 && far_geometry_accuracy <= 0.1))
    throw std::invalid_argument("lubrication: far_geometry_accuracy must lie in [0, 0.1]");
}

}  // namespace viscol::dem
