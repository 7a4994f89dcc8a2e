#pragma once
// Byte-level mutations for the reader fuzz tests: flips, deletions, insertions,
// duplications, truncations and odd numbers, 1-4 per input, from a seeded generator.

#include <random>
#include <string>
#include <vector>

namespace viscol::testing
{
inline std::string mutate_text(std::string s, std::mt19937& rng)
{
  static const std::string alphabet =
      " \t\n#=\\{}[]\":,/.-+eE0123456789abcdefghijklmnopqrstuvwxyz\x01\xff";
  static const std::vector<std::string> odd = {"1e400", "-0", "nan", "inf", "0x10", "1e-400",
                                               "99999999999999999999", "-1", ",,,", "\"\""};
  std::uniform_int_distribution<int> kind(0, 5);
  const int n = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < n && !s.empty(); ++k)
  {
    const std::size_t pos = rng() % s.size();
    switch (kind(rng))
    {
      case 0: s[pos] = alphabet[rng() % alphabet.size()]; break;
      case 1: s.erase(pos, 1 + rng() % 8); break;
      case 2: s.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;
      case 3: s.insert(pos, s.substr(rng() % s.size(), 1 + rng() % 20)); break;
      case 4: s.resize(pos); break;
      default: s.insert(pos, odd[rng() % odd.size()]);
    }
  }
  return s;
}

/// Binary mutations: bit flips, byte overwrites, truncation, zeroed runs.
inline std::string mutate_bytes(std::string s, std::mt19937& rng)
{
  const int n = 1 + static_cast<int>(rng() % 3);
  for (int k = 0; k < n && !s.empty(); ++k)
  {
    const std::size_t pos = rng() % s.size();
    switch (rng() % 4)
    {
      case 0: s[pos] = static_cast<char>(s[pos] ^ (1 << (rng() % 8))); break;
      case 1: s[pos] = static_cast<char>(rng()); break;
      case 2: s.resize(pos); break;
      default:
        for (std::size_t i = pos; i < std::min(s.size(), pos + 1 + rng() % 64); ++i)
          s[i] = 0;
    }
  }
  return s;
}
}  // namespace viscol::testing
