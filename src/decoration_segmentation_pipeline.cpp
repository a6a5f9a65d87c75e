#include <pcl_decoration/impl/decoration_segmentation_pipeline.hpp>
#include "detail/instantiate.h"
#include <pcl/segmentation/extract_clusters.h>

#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <limits>

namespace pcl_decoration
{
std::string
detail::invalidParameter(const DecorationSegmentationParameters& p)
{
  const auto bad = parameterOutOfRange;
  if (p.sector_count < 0)
    return bad("sector_count", p.sector_count, ">= 0");
  if (!(p.point_spacing >= 0.) || !std::isfinite(p.point_spacing))
    return bad("point_spacing", p.point_spacing, ">= 0 and finite");
  if (!(p.graph_radius >= 0.) || !std::isfinite(p.graph_radius))
    return bad("graph_radius", p.graph_radius, ">= 0 and finite");
  if (p.sor_mean_k < 1)
    return bad("sor_mean_k", p.sor_mean_k, ">= 1");
  if (!(p.sor_stddev > 0.) || !std::isfinite(p.sor_stddev))
    return bad("sor_stddev", p.sor_stddev, "> 0 and finite");
  if (!(p.cluster_tolerance >= 0.) || !std::isfinite(p.cluster_tolerance))
    return bad("cluster_tolerance", p.cluster_tolerance, ">= 0 and finite");
  if (p.min_cluster_size < 1)
    return bad("min_cluster_size", p.min_cluster_size, ">= 1");
  if (!(p.piece_gap >= 0.) || !std::isfinite(p.piece_gap))
    return bad("piece_gap", p.piece_gap, ">= 0 and finite");
  if (!(p.part_height_fraction >= 0. && p.part_height_fraction < 1.))
    return bad("part_height_fraction", p.part_height_fraction, "in [0, 1)");
  return std::string();
}

std::vector<std::uint32_t>
partLabels(const std::vector<pcl::PointIndices>& parts, std::size_t point_count)
{
  std::vector<std::uint32_t> labels(point_count, 0);
  for (std::size_t k = 0; k < parts.size(); ++k)
    for (const auto index : parts[k].indices)
      if (index >= 0 && static_cast<std::size_t>(index) < point_count)
        labels[index] = static_cast<std::uint32_t>(k + 1);
  return labels;
}

std::vector<int>
limbOwnership(const std::vector<pcl::PointCloud<AxisPoint>>& axes, const Eigen::Matrix3Xf& points)
{
  // Distance to the nearest axis sample of each limb over that sample's radius: near 1 on the
  // limb's own surface, below 1 inside its tube.
  constexpr float kJunction = 1.2f;
  std::vector<pcl::search::KdTree<pcl::PointXYZ>> trees(axes.size());
  for (std::size_t b = 0; b < axes.size(); ++b)
  {
    const pcl::PointCloud<pcl::PointXYZ>::Ptr samples(new pcl::PointCloud<pcl::PointXYZ>);
    for (const AxisPoint& a : axes[b])
      samples->push_back(pcl::PointXYZ(a.x, a.y, a.z));
    if (!samples->empty())
      trees[b].setInputCloud(samples);
  }
  std::vector<int> owner(static_cast<std::size_t>(points.cols()), -1);
#pragma omp parallel for schedule(static)
  for (Eigen::Index k = 0; k < points.cols(); ++k)
  {
    const pcl::PointXYZ query(points(0, k), points(1, k), points(2, k));
    pcl::Indices nearest(1);
    std::vector<float> squared(1);
    float best = std::numeric_limits<float>::max(), second = best;
    int best_limb = -1;
    for (std::size_t b = 0; b < axes.size(); ++b)
    {
      if (axes[b].empty() || trees[b].nearestKSearch(query, 1, nearest, squared) < 1)
        continue;
      const float radius = axes[b][nearest[0]].radius;
      const float relative = std::sqrt(squared[0]) / (radius > 0.f ? radius : 1.f);
      if (relative < best)
      {
        second = best;
        best = relative;
        best_limb = static_cast<int>(b);
      }
      else
        second = std::min(second, relative);
    }
    owner[static_cast<std::size_t>(k)] = second > kJunction * best ? best_limb : -1;
  }
  return owner;
}
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::DecorationSegmentationPipeline)

// pcl::EuclideanClusterExtraction stays instantiated here although the pipeline clusters on its own
// grid: this library compiles PCL's templates with PCL_NO_PRECOMPILE and exports them, so a program
// that links it and PCL's precompiled segmentation (examples/segmentation_pipeline_pcl.cpp) would
// otherwise allocate a search object in PCL's extract () and free it with this library's
// destructor (AddressSanitizer: bad-free of an OrganizedNeighbor on an organized cloud).
PCL_DECORATION_INSTANTIATE(pcl::EuclideanClusterExtraction)
