#include <pcl_decoration/impl/chunked_decoration_segmentation.hpp>
#include "detail/instantiate.h"

#include <cmath>

namespace pcl_decoration
{
std::string
detail::invalidParameter(const ChunkParameters& p)
{
  const std::string bad = firstOutOfRange(
      {{"max_chunk_points", p.max_chunk_points, atLeast(1000)}, {"overlap", p.overlap, finiteIn(above(0))}});
  return bad;
}
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::ChunkedDecorationSegmentation)
