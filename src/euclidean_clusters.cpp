#include <pcl_decoration/impl/euclidean_clusters.h>
#include <pcl_decoration/impl/union_find.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

namespace pcl_decoration
{
namespace detail
{
namespace
{
using Cell = std::array<std::int64_t, 3>;

/** \brief Joins in \a parent (a union-find forest, the smaller index the root) every two of the
 *  finite \a points closer than sqrt(\a radius2), found in grid cells a little wider than
 *  \a tolerance (linked points lie in the same or adjacent cells). */
void
linkNeighbours(const Eigen::Matrix3Xf& points, float tolerance, float radius2, std::vector<int>& parent)
{
  const Eigen::Index n = points.cols();
  const double side = 1.0001 * static_cast<double>(tolerance);
  const Eigen::Array<bool, 1, Eigen::Dynamic> finite = points.array().isFinite().colwise().all();
  Eigen::Vector3f lowest = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  for (Eigen::Index i = 0; i < n; ++i)
    if (finite(i))
      lowest = lowest.cwiseMin(points.col(i));
  // The finite points sorted by cell (far cells clamped together: that only costs distance checks).
  std::vector<std::pair<Cell, int>> keyed;
  keyed.reserve(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    if (finite(i))
    {
      Cell c;
      for (int a = 0; a < 3; ++a)
        c[a] = static_cast<std::int64_t>(
            std::min(std::floor((static_cast<double>(points(a, i)) - lowest(a)) / side), 1e18));
      keyed.emplace_back(c, static_cast<int>(i));
    }
  std::sort(keyed.begin(), keyed.end());
  // Each occupied cell against itself and the 13 of its 26 neighbours that come after it.
  const auto linkCells = [&](std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1, bool same) {
    for (std::size_t a = a0; a < a1; ++a)
    {
      const int i = keyed[a].second;
      const Eigen::Vector3f p = points.col(i);
      for (std::size_t b = same ? a + 1 : b0; b < b1; ++b)
      {
        const int j = keyed[b].second;
        const float dx = points(0, j) - p(0), dy = points(1, j) - p(1), dz = points(2, j) - p(2);
        if (dx * dx + dy * dy + dz * dz < radius2)
        {
          const int ri = findRoot(parent, i), rj = findRoot(parent, j);
          if (ri != rj)
            parent[std::max(ri, rj)] = std::min(ri, rj);
        }
      }
    }
  };
  const auto cellRange = [&keyed](const Cell& key) {
    const auto first = std::lower_bound(keyed.begin(), keyed.end(), std::make_pair(key, 0));
    auto last = first;
    while (last != keyed.end() && last->first == key)
      ++last;
    return std::make_pair(static_cast<std::size_t>(first - keyed.begin()),
                          static_cast<std::size_t>(last - keyed.begin()));
  };
  for (std::size_t a0 = 0; a0 < keyed.size();)
  {
    std::size_t a1 = a0 + 1;
    while (a1 < keyed.size() && keyed[a1].first == keyed[a0].first)
      ++a1;
    linkCells(a0, a1, a0, a1, true);
    const Cell& c = keyed[a0].first;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
        {
          const Cell key{c[0] + dx, c[1] + dy, c[2] + dz};
          if (key <= c)  // each pair of cells once, from the smaller
            continue;
          const auto [b0, b1] = cellRange(key);
          linkCells(a0, a1, b0, b1, false);
        }
    a0 = a1;
  }
}

/** \brief The components of \a parent as clusters of \a ids, those of \a min_size to
 *  \a max_size points, each sorted, in the order of their smallest index. */
std::vector<pcl::PointIndices>
componentsOf(std::vector<int>& parent, const pcl::Indices& ids, std::size_t min_size, std::size_t max_size)
{
  const auto n = static_cast<Eigen::Index>(ids.size());
  // Components in the order of their smallest member (the root: unions keep the smaller index).
  std::vector<int> component(static_cast<std::size_t>(n), -1);
  std::vector<pcl::PointIndices> all;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const int root = findRoot(parent, static_cast<int>(i));
    if (component[root] < 0)
    {
      component[root] = static_cast<int>(all.size());
      all.emplace_back();
    }
    all[component[root]].indices.push_back(ids[i]);
  }
  std::vector<pcl::PointIndices> clusters;
  for (pcl::PointIndices& c : all)
    if (c.indices.size() >= min_size && c.indices.size() <= max_size)
    {
      std::sort(c.indices.begin(), c.indices.end());
      clusters.push_back(std::move(c));
    }
  std::sort(clusters.begin(), clusters.end(), [](const pcl::PointIndices& x, const pcl::PointIndices& y) {
    return x.indices.front() < y.indices.front();
  });
  return clusters;
}
}  // namespace

std::vector<pcl::PointIndices>
euclideanClusters(const Eigen::Matrix3Xf& points, const pcl::Indices& ids, double tolerance, std::size_t min_size,
                  std::size_t max_size)
{
  const auto n = static_cast<Eigen::Index>(ids.size());
  if (points.cols() != n)
    return {};
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  // pcl::EuclideanClusterExtraction passes the tolerance as a float, KdTreeFLANN squares it in
  // double and rounds the square to float; FLANN keeps distances below it.
  const auto tolerance_f = static_cast<float>(tolerance);
  const auto radius2 = static_cast<float>(static_cast<double>(tolerance_f) * static_cast<double>(tolerance_f));
  if (n > 1 && tolerance_f > 0.f)
    linkNeighbours(points, tolerance_f, radius2, parent);
  return componentsOf(parent, ids, min_size, max_size);
}
}  // namespace detail
}  // namespace pcl_decoration
