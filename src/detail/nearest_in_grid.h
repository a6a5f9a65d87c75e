#pragma once
/**
 * \file nearest_in_grid.h
 * \brief The exact nearest points of a fixed set to any query through a grid of cubes (the search of
 *        the sampled height refinement among its sample). Private to the library: not installed.
 */

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace pcl_decoration
{
namespace detail
{
/** \brief The exact nearest points of a fixed set to any query, through a grid of cubes: a query
 *  reads the cubes within r of its own, r = 1, 2, ..., until the count-th nearest lies within r
 *  cube sides (then no point outside can be nearer). Ties by index: the same answer whatever the
 *  thread count. The set is referenced, not copied: it must outlive the search. */
class NearestInGrid
{
public:
  /** \brief The search over the columns of \a points in cubes of \a side. */
  NearestInGrid(const Eigen::Matrix3Xf& points, double side);

  /** \brief The \a count nearest points to \a q (fewer when the set is smaller), nearest first, into
   *  \a found as (squared distance, index) pairs (its memory reused between calls). */
  void nearest(const Eigen::Vector3f& q, int count, std::vector<std::pair<float, int>>& found) const;

private:
  Eigen::Vector3i
  cell(const Eigen::Vector3f& p) const
  {
    return (p / side_).array().floor().cast<int>();
  }
  static std::uint64_t
  key(const Eigen::Vector3i& c)
  {
    const auto part = [](int v) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v) & 0x1FFFFFu); };
    return part(c(0)) | part(c(1)) << 21 | part(c(2)) << 42;
  }

  const Eigen::Matrix3Xf& points_;
  float side_;
  std::vector<int> order_;
  std::unordered_map<std::uint64_t, std::pair<std::size_t, std::size_t>> cells_;
};
}  // namespace detail
}  // namespace pcl_decoration
