#include <pcl_decoration/impl/ball_maximum.h>
#include "detail/cell_sort.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_decoration
{
namespace detail
{
BallMaximum::BallMaximum(const Eigen::Matrix3Xf& points, const std::vector<float>& values, double radius)
{
  const Eigen::Index n = points.cols();
  limit_ = static_cast<float>(radius * radius);
  top_ = -std::numeric_limits<float>::infinity();
  if (n == 0 || static_cast<std::size_t>(n) != values.size() || !(radius > 0.) || !std::isfinite(radius))
  {
    start_.assign(2, 0);  // one empty cell
    return;
  }
  lowest_ = points.rowwise().minCoeff().cast<double>();
  const Eigen::Vector3d extent = points.rowwise().maxCoeff().cast<double>() - lowest_;
  // Cells as wide as the radius, wider where that would make more than about 4 per point (a tiny
  // radius on a large cloud): then the ball spans several cells on each side.
  side_ = radius;
  const auto cellsAt = [&](double side) { return ((extent.array() / side).floor() + 1.).prod(); };
  while (cellsAt(side_) > 4. * static_cast<double>(n) + 64.)
    side_ *= 2.;
  for (int a = 0; a < 3; ++a)
    dims_[a] = static_cast<long>(extent(a) / side_) + 1;
  reach_ = static_cast<long>(std::ceil(radius / side_ * (1. + 1e-9)));
  // Counting sort by cell, then each cell by decreasing value (NaN values last: never a maximum).
  std::vector<long> cell(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    cell[i] = (cellCoordinate(points(0, i), 0) * dims_[1] + cellCoordinate(points(1, i), 1)) * dims_[2] +
              cellCoordinate(points(2, i), 2);
  std::vector<Eigen::Index> order;
  start_ = sortByCell(cell, static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]), order);
  std::vector<float> rank(values);
  for (float& v : rank)
    if (std::isnan(v))
      v = -std::numeric_limits<float>::infinity();
  const auto larger = [&](Eigen::Index a, Eigen::Index b) {
    return rank[a] > rank[b] || (rank[a] == rank[b] && a < b);
  };
  for (std::size_t c = 0; c + 1 < start_.size(); ++c)
    std::sort(order.begin() + static_cast<std::ptrdiff_t>(start_[c]),
              order.begin() + static_cast<std::ptrdiff_t>(start_[c + 1]), larger);
  points_.resize(3, n);
  values_.resize(static_cast<std::size_t>(n));
  for (Eigen::Index m = 0; m < n; ++m)
  {
    points_.col(m) = points.col(order[m]);
    values_[m] = values[order[m]];
    if (values_[m] > top_)
      top_ = values_[m];
  }
}

long
BallMaximum::cellCoordinate(float x, int axis) const
{
  const double f = (static_cast<double>(x) - lowest_(axis)) / side_;
  return static_cast<long>(std::clamp(f, 0., static_cast<double>(dims_[axis] - 1)));
}

float
BallMaximum::maximum(const Eigen::Vector3f& query, float floor) const
{
  float best = floor;
  if (!(best < top_))
    return best;
  const long cx = cellCoordinate(query(0), 0), cy = cellCoordinate(query(1), 1), cz = cellCoordinate(query(2), 2);
  const long z0 = std::max(0L, cz - reach_), z1 = std::min(dims_[2] - 1, cz + reach_);
  for (long x = std::max(0L, cx - reach_); x <= std::min(dims_[0] - 1, cx + reach_); ++x)
    for (long y = std::max(0L, cy - reach_); y <= std::min(dims_[1] - 1, cy + reach_); ++y)
    {
      const long row = (x * dims_[1] + y) * dims_[2];
      for (long z = z0; z <= z1; ++z)
      {
        // The cell's points by decreasing value: none after one at or below the best can raise
        // it, and its first point within the radius is its largest there.
        const auto c = static_cast<std::size_t>(row + z);
        for (std::size_t m = start_[c]; m < start_[c + 1] && values_[m] > best; ++m)
        {
          const auto j = static_cast<Eigen::Index>(m);
          const float dx = query(0) - points_(0, j), dy = query(1) - points_(1, j), dz = query(2) - points_(2, j);
          if (dx * dx + dy * dy + dz * dz < limit_)
          {
            best = values_[m];
            break;
          }
        }
      }
    }
  return best;
}
}  // namespace detail
}  // namespace pcl_decoration
