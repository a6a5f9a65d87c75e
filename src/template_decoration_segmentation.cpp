#include <pcl_decoration/impl/template_decoration_segmentation.hpp>
#include "detail/instantiate.h"

#include <pcl/point_types.h>

#include <cmath>

namespace pcl_decoration
{
std::string
detail::invalidParameter(const TemplateSegmentationParameters& p)
{
  const std::string bad = firstOutOfRange({{"threshold", p.threshold, finiteIn(ParameterRange())},
                                           {"level", p.level, finiteIn(atLeast(0))},
                                           {"level_sigmas", p.level_sigmas, atLeast(0)},
                                           {"min_level", p.min_level, atLeast(0)},
                                           {"min_step", p.min_step, finiteIn(atLeast(0))},
                                           {"radius", p.radius, atLeast(0)},
                                           {"ramp_half_width", p.ramp_half_width, atLeast(0)},
                                           {"window_half_width", p.window_half_width, atLeast(0)},
                                           {"step_height", p.step_height, atLeast(0)},
                                           {"half_samples", p.half_samples, between(1, 4096)},
                                           {"edge_width", p.edge_width, atLeast(0)},
                                           {"max_region_length", p.max_region_length, atLeast(0)},
                                           {"peak_fraction", p.peak_fraction, between(0, 1)},
                                           {"peak_smoothing", p.peak_smoothing, finiteIn(atLeast(0))},
                                           {"peak_radius", p.peak_radius, finiteIn(atLeast(0))}});
  if (bad.empty() && p.level == 0. && !(p.level_sigmas > 0. || p.min_level > 0.))
    return parameterOutOfRange("level", p.level, "> 0 where level_sigmas and min_level are 0");
  return bad;
}
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::TemplateDecorationSegmentation)
