#include <pcl_decoration/impl/nearest_distinct_distance.h>
#include "detail/cell_sort.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pcl_decoration
{
namespace detail
{
std::vector<float>
nearestDistinctSqrDistances(const Eigen::Matrix3Xf& points, const std::vector<Eigen::Index>& queries)
{
  std::vector<float> result(queries.size(), -1.f);
  const Eigen::Index n = points.cols();
  if (n < 2 || queries.empty())
    return result;
  const Eigen::Vector3d lowest = points.rowwise().minCoeff().cast<double>();
  const Eigen::Vector3d extent = points.rowwise().maxCoeff().cast<double>() - lowest;
  // Cells so that the box holds about n of them, whatever its shape (a flat or thin cloud too).
  const double count = static_cast<double>(n);
  double side =
      std::max({std::cbrt(extent.prod() / count),
                std::sqrt(std::max({extent(0) * extent(1), extent(1) * extent(2), extent(0) * extent(2)}) / count),
                extent.maxCoeff() / count});
  if (!(side > 0.) || !std::isfinite(side))
    return result;  // all points coincide (or the extent overflows)
  side *= 1. + 1e-9;
  std::array<long, 3> dims;
  for (int a = 0; a < 3; ++a)
    dims[a] = static_cast<long>(extent(a) / side) + 1;
  const auto cellOf = [&](Eigen::Index i, int a) {
    return std::min(dims[a] - 1, static_cast<long>((static_cast<double>(points(a, i)) - lowest(a)) / side));
  };
  const auto cellIndex = [&](long x, long y, long z) { return (x * dims[1] + y) * dims[2] + z; };
  // Counting sort of the points by cell.
  const long cells = dims[0] * dims[1] * dims[2];
  std::vector<long> cell(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    cell[i] = cellIndex(cellOf(i, 0), cellOf(i, 1), cellOf(i, 2));
  std::vector<Eigen::Index> order;
  const std::vector<std::size_t> start = sortByCell(cell, static_cast<std::size_t>(cells), order);
  const long widest = std::max({dims[0], dims[1], dims[2]});
#pragma omp parallel for schedule(dynamic, 16)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(queries.size()); ++k)
  {
    const Eigen::Index q = queries[static_cast<std::size_t>(k)];
    const long cx = cellOf(q, 0), cy = cellOf(q, 1), cz = cellOf(q, 2);
    const float qx = points(0, q), qy = points(1, q), qz = points(2, q);
    float best = -1.f;
    // Shells of cells at Chebyshev distance r: a point beyond shell r lies more than r cells away.
    for (long r = 0; r <= widest; ++r)
    {
      const auto visit = [&](long x, long y, long z) {
        const long c = cellIndex(x, y, z);
        for (std::size_t m = start[c]; m < start[c + 1]; ++m)
        {
          const Eigen::Index i = order[m];
          const float dx = qx - points(0, i), dy = qy - points(1, i), dz = qz - points(2, i);
          const float d = dx * dx + dy * dy + dz * dz;
          if (d > 0.f && (best < 0.f || d < best))
            best = d;
        }
      };
      for (long x = std::max(0L, cx - r); x <= std::min(dims[0] - 1, cx + r); ++x)
        for (long y = std::max(0L, cy - r); y <= std::min(dims[1] - 1, cy + r); ++y)
          if (std::abs(x - cx) == r || std::abs(y - cy) == r)  // on the shell's sides: every z
            for (long z = std::max(0L, cz - r); z <= std::min(dims[2] - 1, cz + r); ++z)
              visit(x, y, z);
          else  // inside them: the shell's two ends along z
          {
            if (cz - r >= 0)
              visit(x, y, cz - r);
            if (cz + r < dims[2])
              visit(x, y, cz + r);
          }
      const double cleared = static_cast<double>(r) * side;
      if (best >= 0.f && static_cast<double>(best) <= cleared * cleared)
        break;
    }
    result[static_cast<std::size_t>(k)] = best;
  }
  return result;
}
}  // namespace detail
}  // namespace pcl_decoration
