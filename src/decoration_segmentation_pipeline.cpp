#include <pcl_decoration/impl/decoration_segmentation_pipeline.hpp>
#include "detail/instantiate.h"
#include <pcl/segmentation/extract_clusters.h>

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

PCL_DECORATION_INSTANTIATE(pcl_decoration::DecorationSegmentationPipeline)

// pcl::EuclideanClusterExtraction stays instantiated here although the pipeline clusters on its own
// grid: this library compiles PCL's templates with PCL_NO_PRECOMPILE and exports them, so a program
// that links it and PCL's precompiled segmentation (examples/segmentation_pipeline_pcl.cpp) would
// otherwise allocate a search object in PCL's extract () and free it with this library's
// destructor (AddressSanitizer: bad-free of an OrganizedNeighbor on an organized cloud).
PCL_DECORATION_INSTANTIATE(pcl::EuclideanClusterExtraction)
