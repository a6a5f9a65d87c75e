#include "nearest_in_grid.h"

#include <algorithm>

namespace pcl_decoration
{
namespace detail
{
NearestInGrid::NearestInGrid(const Eigen::Matrix3Xf& points, double side)
  : points_(points), side_(static_cast<float>(side))
{
  const auto n = static_cast<std::size_t>(points.cols());
  std::vector<std::pair<std::uint64_t, int>> keyed(n);
  for (std::size_t i = 0; i < n; ++i)
    keyed[i] = {key(cell(points.col(static_cast<Eigen::Index>(i)))), static_cast<int>(i)};
  std::sort(keyed.begin(), keyed.end());
  order_.resize(n);
  for (std::size_t a = 0; a < n; ++a)
  {
    order_[a] = keyed[a].second;
    if (a == 0 || keyed[a].first != keyed[a - 1].first)
      cells_[keyed[a].first] = {a, a};
    cells_[keyed[a].first].second = a + 1;
  }
}

void
NearestInGrid::nearest(const Eigen::Vector3f& q, int count, std::vector<std::pair<float, int>>& found) const
{
  found.clear();
  const Eigen::Vector3i c = cell(q);
  const auto wanted = static_cast<std::size_t>(count);
  for (int r = 1;; ++r)
  {
    found.clear();
    for (int dx = -r; dx <= r; ++dx)
      for (int dy = -r; dy <= r; ++dy)
        for (int dz = -r; dz <= r; ++dz)
        {
          const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end())
            continue;
          for (std::size_t a = it->second.first; a < it->second.second; ++a)
            found.push_back({(points_.col(order_[a]) - q).squaredNorm(), order_[a]});
        }
    const std::size_t kept = std::min(wanted, found.size());
    std::partial_sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(kept), found.end());
    found.resize(kept);
    const float reach = static_cast<float>(r) * side_;
    if (found.size() == static_cast<std::size_t>(points_.cols()) ||
        (kept == wanted && found.back().first <= reach * reach))
      return;
  }
}
}  // namespace detail
}  // namespace pcl_decoration
