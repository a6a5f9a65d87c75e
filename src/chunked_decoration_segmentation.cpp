#include <pcl_decoration/impl/chunked_decoration_segmentation.hpp>
#include "detail/instantiate.h"

#include <cmath>

namespace pcl_decoration
{
ParameterTable<ChunkParameters>
parameterFields(const ChunkParameters*)
{
  using P = ChunkParameters;
  return {numberField("max_chunk_points", "", "", &P::max_chunk_points, atLeast(1000), "most points of one run"),
          numberField("overlap", "", "", &P::overlap, finiteIn(above(0)), "overlap on each side of a slab, in radii")};
}
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::ChunkedDecorationSegmentation)
