/**
 * \file point_spacing.cpp
 * \brief The core of estimatePointSpacing (point_spacing.h), on the finite points.
 */

#include <pcl_decoration/point_spacing.h>
#include <pcl_decoration/impl/nearest_distinct_distance.h>
#include <pcl_decoration/impl/unit_hash.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace pcl_decoration
{
double
detail::medianNearestSpacing(const Eigen::Matrix3Xf& points, std::size_t sample_count)
{
  // Each point is a query with probability sample_count / n, by a hash of its coordinates' bits:
  // the same queries for the same points in any order (every point when the hash keeps none).
  const double share = static_cast<double>(sample_count) / static_cast<double>(points.cols());
  std::vector<Eigen::Index> queries;
  for (Eigen::Index c = 0; c < points.cols(); ++c)
    if (coordinateHash(points(0, c), points(1, c), points(2, c)) < share)
      queries.push_back(c);
  if (queries.empty())
    for (Eigen::Index c = 0; c < points.cols(); ++c)
      queries.push_back(c);
  // The nearest *distinct* point: exact duplicates (a point saved twice, overlapping scan passes)
  // are at distance 0 and would make h 0.
  std::vector<float> nearest;
  for (const float d : nearestDistinctSqrDistances(points, queries))
    if (d > 0.f)
      nearest.push_back(d);
  if (nearest.empty())
    return 0.;
  auto middle = nearest.begin() + nearest.size() / 2;
  std::nth_element(nearest.begin(), middle, nearest.end());
  return std::sqrt(static_cast<double>(*middle));
}
}  // namespace pcl_decoration
