#include "dem/measure/steady_state.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace viscol::dem::measure
{
MeanError block_average(const std::vector<double>& x, std::size_t begin, std::size_t end,
                        std::size_t min_blocks)
{
  MeanError r;
  if (end <= begin)
    return r;
  std::vector<double> b(x.begin() + static_cast<long>(begin), x.begin() + static_cast<long>(end));
  r.n = b.size();
  double sum = 0;
  for (double v : b)
    sum += v;
  r.mean = sum / static_cast<double>(b.size());
  double best = 0;
  while (b.size() >= std::max<std::size_t>(min_blocks, 2))
  {
    const double m = static_cast<double>(b.size());
    double var = 0;
    for (double v : b)
      var += (v - r.mean) * (v - r.mean);
    var /= (m - 1);
    best = std::max(best, std::sqrt(var / m));
    std::vector<double> h(b.size() / 2);
    for (std::size_t k = 0; k < h.size(); ++k)
      h[k] = 0.5 * (b[2 * k] + b[2 * k + 1]);
    b.swap(h);
  }
  if (r.n == 1)
    best = std::numeric_limits<double>::infinity();
  r.error = best;
  return r;
}

std::size_t mser_truncation(const std::vector<double>& x, std::size_t batch)
{
  const std::size_t nb = x.size() / batch;
  if (nb < 4)
    return 0;
  std::vector<double> y(nb);
  for (std::size_t k = 0; k < nb; ++k)
  {
    double s = 0;
    for (std::size_t i = 0; i < batch; ++i)
      s += x[k * batch + i];
    y[k] = s / static_cast<double>(batch);
  }
  // Suffix sums give every candidate's variance in O(n).
  std::vector<double> s1(nb + 1, 0.0), s2(nb + 1, 0.0);
  for (std::size_t k = nb; k-- > 0;)
  {
    s1[k] = s1[k + 1] + y[k];
    s2[k] = s2[k + 1] + y[k] * y[k];
  }
  std::size_t best_d = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d <= nb / 2; ++d)
  {
    const double m = static_cast<double>(nb - d);
    const double mean = s1[d] / m;
    const double ss = std::max(s2[d] - m * mean * mean, 0.0);
    const double score = ss / (m * m);
    if (score < best)
    {
      best = score;
      best_d = d;
    }
  }
  return best_d * batch;
}

SteadyWindow detect_steady(const std::vector<const std::vector<double>*>& series,
                           std::size_t min_samples, double z_max)
{
  SteadyWindow w;
  if (series.empty())
    return w;
  const std::size_t n = series.front()->size();
  for (const auto* s : series)
    w.start = std::max(w.start, mser_truncation(*s));
  if (n < w.start + std::max<std::size_t>(min_samples, 8))
    return w;
  const std::size_t len = n - w.start;
  const std::size_t mid = w.start + len / 2;
  const std::size_t t1 = w.start + len / 3, t2 = w.start + 2 * len / 3;
  w.steady = true;
  const auto test = [&](const MeanError& a, const MeanError& b) {
    const double e = std::sqrt(a.error * a.error + b.error * b.error);
    const double z = e > 0 ? std::abs(a.mean - b.mean) / e : 0;
    w.max_z = std::max(w.max_z, z);
    if (!(z <= z_max))
      w.steady = false;
  };
  std::vector<double> outer;
  outer.reserve(len);
  for (const auto* s : series)
  {
    // A drift: the two halves differ.
    test(block_average(*s, w.start, mid, 4), block_average(*s, mid, n, 4));
    // A hump or a trough (a slow breathing of the bed with the window inside one swing): the
    // middle third differs from the outer two joined, while the halves agree.
    outer.assign(s->begin() + static_cast<long>(w.start), s->begin() + static_cast<long>(t1));
    outer.insert(outer.end(), s->begin() + static_cast<long>(t2), s->begin() + static_cast<long>(n));
    test(block_average(*s, t1, t2, 4), block_average(outer, 0, outer.size(), 4));
  }
  return w;
}

}  // namespace viscol::dem::measure
