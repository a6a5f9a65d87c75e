#pragma once
/**
 * \file euclidean_clusters.h
 * \brief The clusters pcl::EuclideanClusterExtraction finds, found on a grid of cells as wide as
 *        the tolerance with a union-find instead of one tree search per point.
 */

#include <pcl/PointIndices.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace pcl_decoration
{
namespace detail
{
/** \brief The connected components of the points \a ids (columns of \a points, in the same order)
 *  under "closer than \a tolerance": two points are linked when their squared distance, computed in
 *  float as (dx^2 + dy^2) + dz^2, is below the float square of the float tolerance -- the relation
 *  pcl::EuclideanClusterExtraction gets from pcl::KdTreeFLANN, so the clusters are the same sets.
 *  Components with fewer than \a min_size or more than \a max_size points are dropped; each
 *  cluster's ids ascending, the clusters in the order of their smallest id. A tolerance that is not
 *  positive links nothing (every point its own component), nor does a point that is not finite;
 *  no cluster at all when \a points has not one column per id. */
std::vector<pcl::PointIndices> euclideanClusters(const Eigen::Matrix3Xf& points, const pcl::Indices& ids,
                                                 double tolerance, std::size_t min_size, std::size_t max_size);
}  // namespace detail
}  // namespace pcl_decoration
