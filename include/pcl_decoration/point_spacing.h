#pragma once
/**
 * \file point_spacing.h
 * \brief The point spacing h of a cloud, the unit every stage's lengths default from
 *        (docs/design.md §3): the classification's strips, the graphs' radius, the template's
 *        widths. A header of its own, so that a stage needs no other stage to get it.
 */

#include <pcl/common/point_tests.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <cstddef>

namespace pcl_decoration
{
namespace detail
{
/** \brief The median distance of about \a sample_count of the columns of \a points to their
 *  nearest distinct column (estimatePointSpacing on the finite points). */
double medianNearestSpacing(const Eigen::Matrix3Xf& points, std::size_t sample_count);
}  // namespace detail

/** \brief Median nearest-neighbour distance h of the finite points among \a indices of \a cloud,
 *  over a deterministic subset of about \a sample_count query points chosen by a hash of their
 *  positions, so the same whatever the order of the indices or of the cloud (the neighbours come
 *  from all of them, found exactly on a grid). The nearest neighbour is the
 *  nearest point at a positive distance (exact duplicates are skipped). Returns 0 when fewer than
 *  two distinct finite points exist.
 *
 * \code
 * const double h = pcl_decoration::estimatePointSpacing<pcl::PointXYZ> (cloud, indices);
 * \endcode
 */
template <typename PointT>
double
estimatePointSpacing(const typename pcl::PointCloud<PointT>::ConstPtr& cloud, const pcl::Indices& indices,
                     std::size_t sample_count = 2000)
{
  if (!cloud)
    return 0.;
  pcl::Indices finite;
  finite.reserve(indices.size());
  for (const auto index : indices)
    if (index >= 0 && static_cast<std::size_t>(index) < cloud->size() && pcl::isFinite((*cloud)[index]))
      finite.push_back(index);
  if (finite.size() < 2 || sample_count == 0)
    return 0.;
  Eigen::Matrix3Xf points(3, static_cast<Eigen::Index>(finite.size()));
  for (Eigen::Index c = 0; c < points.cols(); ++c)
    points.col(c) = (*cloud)[finite[c]].getVector3fMap();
  return detail::medianNearestSpacing(points, sample_count);
}
}  // namespace pcl_decoration
