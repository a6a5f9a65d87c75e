#pragma once
/**
 * \file benchmarks/pcl_reference.h
 * \brief What a PCL user would try instead of pcl_decoration, shared by the benchmarks: normals,
 *        pcl::DifferenceOfNormalsEstimation thresholding + pcl::EuclideanClusterExtraction, and
 *        pcl::RegionGrowing with its largest region taken as the background.
 *
 * Include before any pcl_decoration header (which defines PCL_NO_PRECOMPILE): these then use the
 * instantiations in PCL's libraries.
 */

#include <pcl/common/io.h>
#include <pcl/features/don.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/region_growing.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace pcl_reference
{
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Tree = pcl::search::KdTree<pcl::PointXYZ>;

/** \brief A kd-tree over \a cloud (unsorted results, as the PCL classes below need no order). */
inline Tree::Ptr
kdTree(const Cloud::ConstPtr& cloud)
{
  Tree::Ptr tree(new Tree(false));
  tree->setInputCloud(cloud);
  return tree;
}

/** \brief Normals of \a cloud over a radius (pcl::NormalEstimationOMP), not flipped to a viewpoint. */
template <typename NormalT>
typename pcl::PointCloud<NormalT>::Ptr
normalsAt(const Cloud::ConstPtr& cloud, const Tree::Ptr& tree, double radius)
{
  pcl::NormalEstimationOMP<pcl::PointXYZ, NormalT> ne;
  ne.setInputCloud(cloud);
  ne.setSearchMethod(tree);
  const float far = std::numeric_limits<float>::max();
  ne.setViewPoint(far, far, far);
  ne.setRadiusSearch(radius);
  typename pcl::PointCloud<NormalT>::Ptr normals(new pcl::PointCloud<NormalT>);
  ne.compute(*normals);
  return normals;
}

/** \brief Euclidean clusters of \a indices of \a cloud, at least \a min_size points each. */
inline std::vector<pcl::PointIndices>
euclideanClusters(const Cloud::ConstPtr& cloud, const pcl::Indices& indices, double tolerance, int min_size)
{
  std::vector<pcl::PointIndices> parts;
  if (indices.empty())
    return parts;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setInputCloud(cloud);
  ec.setIndices(pcl::IndicesPtr(new pcl::Indices(indices)));
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(min_size);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.extract(parts);
  return parts;
}

/** \brief The points whose difference of normals (between the two scales) exceeds \a threshold. */
inline pcl::Indices
differenceOfNormalsAbove(const Cloud::ConstPtr& cloud, const pcl::PointCloud<pcl::PointNormal>::Ptr& small,
                         const pcl::PointCloud<pcl::PointNormal>::Ptr& large, double threshold)
{
  pcl::DifferenceOfNormalsEstimation<pcl::PointXYZ, pcl::PointNormal, pcl::PointNormal> don;
  don.setInputCloud(cloud);
  don.setNormalScaleSmall(small);
  don.setNormalScaleLarge(large);
  pcl::Indices flagged;
  if (!don.initCompute())
    return flagged;
  // As in PCL's DoN tutorial: the output is a copy of the input, filled in by computeFeature.
  pcl::PointCloud<pcl::PointNormal> result;
  pcl::copyPointCloud(*cloud, result);
  don.computeFeature(result);
  for (std::size_t k = 0; k < result.size(); ++k)
    if (std::isfinite(result[k].curvature) && result[k].curvature > threshold)
      flagged.push_back(static_cast<pcl::index_t>(k));
  return flagged;
}

/** \brief pcl::RegionGrowing: 1 for every point outside its largest region (the background), 0 inside. */
inline std::vector<std::uint32_t>
regionGrowingLabels(const Cloud::ConstPtr& cloud, const Tree::Ptr& tree,
                    const pcl::PointCloud<pcl::Normal>::Ptr& normals, double angle_degrees, double curvature)
{
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setInputCloud(cloud);
  rg.setInputNormals(normals);
  rg.setSearchMethod(tree);
  rg.setNumberOfNeighbours(16);
  rg.setMinClusterSize(20);
  rg.setSmoothnessThreshold(static_cast<float>(angle_degrees / 180. * M_PI));
  rg.setCurvatureThreshold(static_cast<float>(curvature));
  std::vector<pcl::PointIndices> regions;
  rg.extract(regions);
  std::vector<std::uint32_t> labels(cloud->size(), 1);
  std::size_t largest = 0;
  for (std::size_t k = 1; k < regions.size(); ++k)
    if (regions[k].indices.size() > regions[largest].indices.size())
      largest = k;
  if (!regions.empty())
    for (const auto index : regions[largest].indices)
      labels[index] = 0;
  return labels;
}
}  // namespace pcl_reference
