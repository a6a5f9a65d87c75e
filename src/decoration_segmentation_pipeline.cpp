#include <pcl_decoration/impl/decoration_segmentation_pipeline.hpp>

#include <pcl/point_types.h>

namespace pcl_decoration
{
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
}  // namespace pcl_decoration

template class pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ>;
template class pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZI>;
template class pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZRGB>;
template class pcl_decoration::DecorationSegmentationPipeline<pcl::PointNormal>;
template class pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZL>;
