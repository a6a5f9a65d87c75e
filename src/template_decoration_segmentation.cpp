#include <pcl_decoration/impl/template_decoration_segmentation.hpp>
#include "detail/instantiate.h"

#include <pcl/point_types.h>

PCL_DECORATION_INSTANTIATE(pcl_decoration::TemplateDecorationSegmentation)
