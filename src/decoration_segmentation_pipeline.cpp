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
  const std::string bad =
      firstOutOfRange({{"sector_count", p.sector_count, atLeast(0)},
                       {"point_spacing", p.point_spacing, finiteIn(atLeast(0))},
                       {"graph_radius", p.graph_radius, finiteIn(atLeast(0))},
                       {"sor_mean_k", p.sor_mean_k, atLeast(1)},
                       {"sor_stddev", p.sor_stddev, finiteIn(above(0))},
                       {"cluster_tolerance", p.cluster_tolerance, finiteIn(atLeast(0))},
                       {"min_cluster_size", p.min_cluster_size, atLeast(1)},
                       {"piece_gap", p.piece_gap, finiteIn(atLeast(0))},
                       {"part_height_fraction", p.part_height_fraction, between(0, 1, false, true)}});
  return bad;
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
