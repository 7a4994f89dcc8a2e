#include "coupling/rheology/law_sampler.h"

#include "coupling/common/parameters.h"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace viscol::rheology
{
namespace
{
constexpr double two_pi = 6.283185307179586476925286766559005768;
constexpr double two_pow_minus_53 = 1.0 / 9007199254740992.0;  // 2^-53
}  // namespace

double NormalSource::next()
{
  if (have_spare)
  {
    have_spare = false;
    return spare;
  }
  // Uniforms in (0, 1): never 0, so the logarithm is finite.
  const double u1 = (static_cast<double>(engine() >> 11) + 0.5) * two_pow_minus_53;
  const double u2 = (static_cast<double>(engine() >> 11) + 0.5) * two_pow_minus_53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare = r * std::sin(two_pi * u2);
  have_spare = true;
  return r * std::cos(two_pi * u2);
}

MultivariateNormal::MultivariateNormal(std::vector<double> mean, const std::vector<double>& covariance)
    : mu(std::move(mean))
{
  const std::size_t n = mu.size();
  if (covariance.size() != n * n)
    throw std::invalid_argument("MultivariateNormal: covariance must be n x n");
  Eigen::MatrixXd C(n, n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      C(a, b) = covariance[a * n + b];
  if (!C.allFinite() || (C - C.transpose()).cwiseAbs().maxCoeff() > 1e-9 * C.diagonal().cwiseAbs().maxCoeff())
    throw std::invalid_argument("MultivariateNormal: covariance must be finite and symmetric");
  Eigen::MatrixXd F;
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() == Eigen::Success)
  {
    F = llt.matrixL();
    how = "cholesky";
  }
  else
  {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
    F = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    how = "eigendecomposition (semi-definite covariance, negative eigenvalues set to 0)";
  }
  L.resize(n * n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      L[a * n + b] = F(a, b);
}

std::vector<double> MultivariateNormal::draw(NormalSource& normal) const
{
  const std::size_t n = mu.size();
  std::vector<double> z(n), x = mu;
  for (double& v : z)
    v = normal.next();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      x[a] += L[a * n + b] * z[b];
  return x;
}

ParameterDistribution parameter_distribution(const RheologyRecord& record)
{
  ParameterDistribution d;
  if (!record.covariance.empty())
  {
    // Exact (zero-variance) entries stay at their value: the rest must be positive definite.
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < record.covariance.names.size(); ++i)
      if (record.covariance(i, i) > 0)
        keep.push_back(i);
    for (const std::size_t i : keep)
    {
      d.names.push_back(record.covariance.names[i]);
      d.mean.push_back(parameter_value(record, record.covariance.names[i]));
      for (const std::size_t j : keep)
        d.covariance.push_back(record.covariance(i, j));
    }
    d.source = "covariance";
  }
  else
  {
    for (const auto& [name, se] : record.errors)
      if (se > 0)
      {
        d.names.push_back(name);
        d.mean.push_back(parameter_value(record, name));
      }
    const std::size_t n = d.names.size();
    d.covariance.assign(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      d.covariance[i * n + i] = record.errors.at(d.names[i]) * record.errors.at(d.names[i]);
    d.source = "independent errors";
  }
  if (d.names.empty())
    d.source.clear();
  return d;
}

LawEnsemble draw_laws(const RheologyRecord& record, int n, std::uint64_t seed)
{
  LawEnsemble e;
  e.distribution = parameter_distribution(record);
  if (e.distribution.empty() || n <= 0)
    return e;
  const MultivariateNormal normal(e.distribution.mean, e.distribution.covariance);
  e.factorisation = normal.factorisation();
  NormalSource source(seed);
  const std::string prefix = "drawn law: ";
  while (static_cast<int>(e.members.size()) < n && e.n_draws < max_draw_factor * n)
  {
    std::vector<double> x = normal.draw(source);
    ++e.n_draws;
    try
    {
      e.members.push_back(with_parameters(record, e.distribution.names, x));
      e.draws.push_back(std::move(x));
    }
    catch (const InputError& error)
    {
      std::string why = error.what();
      if (why.rfind(prefix, 0) == 0)
        why = why.substr(prefix.size());
      ++e.n_rejected;
      ++e.rejected_because[why];
    }
  }
  return e;
}

}  // namespace viscol::rheology
