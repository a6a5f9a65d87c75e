#include <pcl_decoration/impl/template_decoration_segmentation.hpp>

#include <pcl/point_types.h>

template class pcl_decoration::TemplateDecorationSegmentation<pcl::PointXYZ>;
template class pcl_decoration::TemplateDecorationSegmentation<pcl::PointXYZI>;
template class pcl_decoration::TemplateDecorationSegmentation<pcl::PointXYZRGB>;
template class pcl_decoration::TemplateDecorationSegmentation<pcl::PointNormal>;
template class pcl_decoration::TemplateDecorationSegmentation<pcl::PointXYZL>;
