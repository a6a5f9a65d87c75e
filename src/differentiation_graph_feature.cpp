#include <pcl_decoration/impl/differentiation_graph_feature.hpp>
#include "detail/instantiate.h"

#include <pcl/point_types.h>

#define PCL_DECORATION_DIFFERENTIATION_GRAPH_INSTANTIATE(T, unused)                                                    \
  template class pcl::Feature<T, pcl_decoration::TangentVariation>;                                                    \
  template class pcl_decoration::DifferentiationGraphFeature<T, pcl_decoration::TangentVariation>;
PCL_DECORATION_FOR_EACH_POINT_TYPE(PCL_DECORATION_DIFFERENTIATION_GRAPH_INSTANTIATE, )
#undef PCL_DECORATION_DIFFERENTIATION_GRAPH_INSTANTIATE
