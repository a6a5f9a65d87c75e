#include <pcl_decoration/impl/template_decoration_segmentation.hpp>
#include "detail/instantiate.h"

#include <pcl/point_types.h>

#include <cmath>

namespace pcl_decoration
{
std::string
detail::invalidParameter(const TemplateSegmentationParameters& p)
{
  const auto bad = parameterOutOfRange;
  if (!std::isfinite(p.threshold))
    return bad("threshold", p.threshold, "finite");
  if (!(p.level >= 0.) || !std::isfinite(p.level))
    return bad("level", p.level, ">= 0 and finite");
  if (!(p.level_sigmas >= 0.))
    return bad("level_sigmas", p.level_sigmas, ">= 0");
  if (!(p.min_level >= 0.))
    return bad("min_level", p.min_level, ">= 0");
  if (p.level == 0. && !(p.level_sigmas > 0. || p.min_level > 0.))
    return bad("level", p.level, "> 0 where level_sigmas and min_level are 0");
  if (!(p.min_step >= 0.) || !std::isfinite(p.min_step))
    return bad("min_step", p.min_step, ">= 0 and finite");
  if (!(p.radius >= 0.))
    return bad("radius", p.radius, ">= 0");
  if (!(p.ramp_half_width >= 0.))
    return bad("ramp_half_width", p.ramp_half_width, ">= 0");
  if (!(p.window_half_width >= 0.))
    return bad("window_half_width", p.window_half_width, ">= 0");
  if (!(p.step_height >= 0.))
    return bad("step_height", p.step_height, ">= 0");
  if (p.half_samples < 1 || p.half_samples > 4096)
    return bad("half_samples", p.half_samples, "in [1, 4096]");
  if (!(p.edge_width >= 0.))
    return bad("edge_width", p.edge_width, ">= 0");
  if (!(p.max_region_length >= 0.))
    return bad("max_region_length", p.max_region_length, ">= 0");
  if (!(p.peak_fraction >= 0. && p.peak_fraction <= 1.))
    return bad("peak_fraction", p.peak_fraction, "in [0, 1]");
  if (!(p.peak_smoothing >= 0.) || !std::isfinite(p.peak_smoothing))
    return bad("peak_smoothing", p.peak_smoothing, ">= 0 and finite");
  if (!(p.peak_radius >= 0.) || !std::isfinite(p.peak_radius))
    return bad("peak_radius", p.peak_radius, ">= 0 and finite");
  return std::string();
}
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::TemplateDecorationSegmentation)
