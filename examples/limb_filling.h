/**
 * \file limb_filling.h
 * \brief What the tools that fill the background and build the parts' solids share (segment,
 *        fill_holes): each limb of a segmented cloud filled on its own base surface, the filled
 *        points kept on the limb's own ground (docs/design.md §6.9).
 *
 * Header-only, for the example programs only (include it as "limb_filling.h").
 */

#pragma once

#include <pcl_decoration/base_surface_hole_filling.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>

#include <string>
#include <vector>

namespace pcl_decoration_tools
{
using SegmentedLimbs = std::vector<pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ>::SegmentedLimb>;

/** \brief The background points (label 0) of \a limb. */
inline pcl::IndicesPtr
limbBackground(const SegmentedLimbs::value_type& limb, const std::vector<std::uint32_t>& labels)
{
  pcl::IndicesPtr background(new pcl::Indices);
  for (const auto k : limb.points)
    if (labels[k] == 0)
      background->push_back(k);
  return background;
}

/** \brief Stage 8 on every limb: the points BaseSurfaceHoleFilling generates on each limb's base
 *  surface where decoration was removed or the scan has holes; of a forked cloud each limb keeps
 *  those on its own ground (limbOwnership: not inside another limb, not where the limbs meet).
 *  False with \a error (one line) when the filling fails. */
inline bool
fillLimbs(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const std::vector<std::uint32_t>& labels,
          const SegmentedLimbs& limbs, pcl::PointCloud<pcl::PointNormal>& generated, std::string& error)
{
  generated.clear();
  std::vector<pcl::PointCloud<pcl_decoration::AxisPoint>> axes;
  for (const auto& limb : limbs)
    axes.push_back(limb.axis);
  for (std::size_t b = 0; b < limbs.size(); ++b)
  {
    pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;
    filling.setInputCloud(cloud);
    filling.setIndices(limbBackground(limbs[b], labels));
    filling.setBaseSurface(limbs[b].base);
    pcl::PointCloud<pcl::PointNormal> on_limb;
    filling.fill(on_limb);
    if (!filling.getErrorMessage().empty())
    {
      error = filling.getErrorMessage();
      generated.clear();
      return false;
    }
    if (limbs.size() > 1)
    {
      Eigen::Matrix3Xf positions(3, static_cast<Eigen::Index>(on_limb.size()));
      for (std::size_t k = 0; k < on_limb.size(); ++k)
        positions.col(static_cast<Eigen::Index>(k)) = on_limb[k].getVector3fMap();
      const std::vector<int> owner = pcl_decoration::limbOwnership(axes, positions);
      pcl::PointCloud<pcl::PointNormal> own;
      for (std::size_t k = 0; k < on_limb.size(); ++k)
        if (owner[k] == static_cast<int>(b))
          own.push_back(on_limb[k]);
      on_limb.swap(own);
    }
    generated += on_limb;
  }
  return true;
}
}  // namespace pcl_decoration_tools
