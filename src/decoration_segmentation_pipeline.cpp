#include <pcl_decoration/impl/decoration_segmentation_pipeline.hpp>
#include "detail/instantiate.h"
#include <pcl/segmentation/extract_clusters.h>

#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <limits>

namespace pcl_decoration
{
ParameterTable<DecorationSegmentationParameters>
parameterFields(const DecorationSegmentationParameters*)
{
  using P = DecorationSegmentationParameters;
  using S = SegmentationMethod;
  return {
      choiceField<P, S>("method", "method", "NAME", &P::method, {{"refined", S::Refined}, {"template", S::Template}},
                        "refined: template, base surface, height refinement (beyond the\n"
                        "paper); template: the paper's method"),
      numberField("sector_count", "sectors", "M", &P::sector_count, atLeast(0), "radial lines m",
                  "strips about 4 h wide"),
      numberField("point_spacing", "spacing", "H", &P::point_spacing, finiteIn(atLeast(0)), "median point spacing h",
                  "estimated"),
      numberField("template_sample", "template-sample", "N", &P::template_sample, atLeast(0),
                  "refined: the template stages see at most N points, a uniform\nsample (0: all)"),
      numberField("graph_radius", "graph-radius", "R", &P::graph_radius, finiteIn(atLeast(0)),
                  "neighbour radius of the graph", "12 h"),
      switchField<P>("modification", "no-modification", &P::modification, false,
                     "skip the two SOR passes of §3.4 (template method)"),
      numberField("sor_mean_k", "sor-k", "K", &P::sor_mean_k, atLeast(1), "SOR neighbours"),
      numberField("sor_stddev", "sor-stddev", "S", &P::sor_stddev, finiteIn(above(0)),
                  "SOR standard deviation multiplier"),
      numberField("cluster_tolerance", "cluster-tolerance", "D", &P::cluster_tolerance, finiteIn(atLeast(0)),
                  "clustering distance", "3 h; refined 4 h"),
      numberField("min_cluster_size", "min-cluster-size", "N", &P::min_cluster_size, atLeast(1),
                  "smallest part in points"),
      numberField("piece_gap", "piece-gap", "D", &P::piece_gap, finiteIn(atLeast(0)),
                  "parts closer than D are one piece", "0.25 R"),
      numberField("part_height_fraction", "part-height-fraction", "F", &P::part_height_fraction,
                  between(0, 1, false, true),
                  "beyond the paper: a part keeps the points whose regions reach F\nof its peak height (0: off; "
                  "refined: not used)"),
      switchField<P>("refined_modification", "refined-modification", &P::refined_modification, true,
                     "run the SOR passes of §3.4 after the refinement too (default off:\nmeasured, they cost accuracy "
                     "there)")};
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
