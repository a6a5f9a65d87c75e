#pragma once
/**
 * \file unit_hash.h
 * \brief A deterministic uniform number in [0, 1) from integers (the splitmix64 finaliser), for
 *        jitter that is the same for any thread count and order of work.
 */

#include <cstdint>

namespace pcl_decoration
{
namespace detail
{
/** \brief Uniform in [0, 1) from \a a, \a b and an optional \a salt (e.g. a seed and a counter). */
inline double
unitHash (std::uint64_t a, std::uint64_t b, std::uint64_t salt = 0)
{
  std::uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full ^
                    salt * 0x165667B19E3779F9ull;
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return static_cast<double> (x >> 11) * (1. / 9007199254740992.);
}
}  // namespace detail
}  // namespace pcl_decoration
