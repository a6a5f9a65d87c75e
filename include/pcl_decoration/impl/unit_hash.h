#pragma once
/**
 * \file unit_hash.h
 * \brief A deterministic uniform number in [0, 1) from integers (the splitmix64 finaliser), for
 *        jitter that is the same for any thread count and order of work.
 */

#include <cstdint>
#include <cstring>

namespace pcl_decoration
{
namespace detail
{
/** \brief Uniform in [0, 1) from \a a, \a b and an optional \a salt (e.g. a seed and a counter). */
inline double
unitHash(std::uint64_t a, std::uint64_t b, std::uint64_t salt = 0)
{
  std::uint64_t x =
      a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full ^ salt * 0x165667B19E3779F9ull;
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * (1. / 9007199254740992.);
}

/** \brief Uniform in [0, 1) from the bits of a point's coordinates (-0 and +0 alike): the same for
 *  the same point whatever its place in a cloud, for samples that do not depend on the order. */
inline double
coordinateHash(float x, float y, float z, std::uint64_t salt = 0)
{
  std::uint32_t bits[3];
  const float coordinates[3] = {x == 0.f ? 0.f : x, y == 0.f ? 0.f : y, z == 0.f ? 0.f : z};
  std::memcpy(bits, coordinates, sizeof(bits));
  return unitHash(std::uint64_t(bits[0]) << 32 | bits[1], bits[2], salt);
}
}  // namespace detail
}  // namespace pcl_decoration
