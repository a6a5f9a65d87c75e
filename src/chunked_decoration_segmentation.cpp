#include <pcl_decoration/impl/chunked_decoration_segmentation.hpp>
#include "detail/instantiate.h"

#include <cmath>

namespace pcl_decoration
{
std::string
detail::invalidParameter(const ChunkParameters& p)
{
  if (p.max_chunk_points < 1000)
    return parameterOutOfRange("max_chunk_points", static_cast<double>(p.max_chunk_points), ">= 1000");
  if (!(p.overlap > 0.) || !std::isfinite(p.overlap))
    return parameterOutOfRange("overlap", p.overlap, "> 0 and finite");
  return std::string();
}
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::ChunkedDecorationSegmentation)
