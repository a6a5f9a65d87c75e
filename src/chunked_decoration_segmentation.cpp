#include <pcl_decoration/impl/chunked_decoration_segmentation.hpp>
#include "detail/instantiate.h"

PCL_DECORATION_INSTANTIATE(pcl_decoration::ChunkedDecorationSegmentation)
