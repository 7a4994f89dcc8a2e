#pragma once
// Calibration uncertainty of a rheology.json law: its fitted parameters as a multivariate normal
// (the fit's covariance s^2 (J^T W J)^-1, docs/calibration.md), and an ensemble of laws drawn from
// it. A draw that makes no law (rheology_from_json refuses it: a negative I_c0, mu_2c < mu_1c,
// phi_m >= 1, ...) is rejected and counted, never clamped. The random numbers come from a seed
// and are the same on every platform (std::mt19937_64, 53-bit uniforms, Box-Muller).
// docs/closed_loop.md, "Calibration uncertainty".

#include "coupling/rheology/rheology_json.h"

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace viscol::rheology
{
/// Standard normal numbers from a seed: mt19937_64 (its output is fixed by the C++ standard),
/// uniforms u = (k + 1/2) 2^-53 from its top 53 bits, pairs by Box-Muller.
class NormalSource
{
public:
  explicit NormalSource(std::uint64_t seed) : engine(seed) {}
  double next();

private:
  std::mt19937_64 engine;
  bool have_spare = false;
  double spare = 0;
};

/// x = mean + L z with z ~ N(0, I) and L L^T = covariance (Eigen's LLT). A covariance that is
/// only semi-definite (a zero or round-off-negative eigenvalue) falls back to the symmetric
/// eigendecomposition with the negative eigenvalues set to 0 (factorisation() says which).
class MultivariateNormal
{
public:
  /// covariance: row-major, mean.size()^2, symmetric. Throws std::invalid_argument otherwise.
  MultivariateNormal(std::vector<double> mean, const std::vector<double>& covariance);
  std::size_t dimension() const { return mu.size(); }
  std::vector<double> draw(NormalSource& normal) const;
  const std::string& factorisation() const { return how; }

private:
  std::vector<double> mu, L;  // L row-major, lower triangular for LLT
  std::string how;
};

/// The distribution of a record's fitted parameters: its covariance (the parameters listed there
/// with a variance > 0), or without one its errors as independent normals. Empty when the record
/// has neither (the paper's published law).
struct ParameterDistribution
{
  std::vector<std::string> names;  // as in RheologyRecord::errors
  std::vector<double> mean;        // the record's values
  std::vector<double> covariance;  // row-major
  std::string source;              // "covariance" | "independent errors" | "" (empty)
  bool empty() const { return names.empty(); }
};
ParameterDistribution parameter_distribution(const RheologyRecord& record);

struct LawEnsemble
{
  ParameterDistribution distribution;
  std::string factorisation;
  std::vector<RheologyRecord> members;
  std::vector<std::vector<double>> draws;  // each member's parameter values, distribution order
  long n_draws = 0;                        // accepted + rejected
  long n_rejected = 0;
  std::map<std::string, long> rejected_because;  // the refusal's message -> count
};

/// At most max_draw_factor x n draws in all: an ensemble that runs out has fewer members.
inline constexpr long max_draw_factor = 20;

/// n laws drawn from the record's parameter distribution with `seed`; the same seed gives the
/// same laws. No members when the distribution is empty or n = 0.
LawEnsemble draw_laws(const RheologyRecord& record, int n, std::uint64_t seed);

}  // namespace viscol::rheology
