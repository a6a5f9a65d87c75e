#pragma once
/**
 * \file nearest_distinct_distance.h
 * \brief The squared distance from query points to their nearest point at a positive distance,
 *        found exactly on a uniform grid (for estimatePointSpacing: a few thousand queries do not
 *        repay building a kd-tree of the whole cloud).
 */

#include <Eigen/Core>

#include <vector>

namespace pcl_decoration
{
namespace detail
{
/** \brief For each column q of \a points listed in \a queries, the smallest squared distance to a
 *  column of \a points at a positive distance from it, computed in float as (dx^2 + dy^2) + dz^2
 *  (as FLANN's L2 distance); -1 where every point coincides with q. \a points must be finite. */
std::vector<float> nearestDistinctSqrDistances(const Eigen::Matrix3Xf& points,
                                               const std::vector<Eigen::Index>& queries);
}  // namespace detail
}  // namespace pcl_decoration
