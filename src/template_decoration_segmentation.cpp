#include <pcl_decoration/impl/template_decoration_segmentation.hpp>
#include "detail/instantiate.h"

#include <pcl/point_types.h>

#include <cmath>

namespace pcl_decoration
{
ParameterTable<TemplateSegmentationParameters>
parameterFields(const TemplateSegmentationParameters*)
{
  using P = TemplateSegmentationParameters;
  using R = CandidateRule;
  return {
      numberField("threshold", "threshold", "T", &P::threshold, finiteIn(ParameterRange()),
                  "smallest similarity mu_k of a start or an end"),
      choiceField<P, R>("rule", "rule", "R", &P::rule, {{"foot-top", R::FootAndTop}, {"literal", R::EveryAreaEdge}},
                        "foot-top: a concave foot next to a convex top; literal: both edges\n"
                        "of every concave area"),
      switchField<P>("extend_to_minimum", "extend-to-minimum", &P::extend_to_minimum, true,
                     "extend start and end to the nearest E_min (paper §3.4; default off)"),
      numberField("level", "level", "L", &P::level, finiteIn(atLeast(0)), "smallest bend |alpha| in radians",
                  "from the noise"),
      numberField("level_sigmas", "level-sigmas", "K", &P::level_sigmas, atLeast(0),
                  "default level = K robust deviations of alpha"),
      numberField("min_level", "min-level", "L", &P::min_level, atLeast(0), "default level at least L radians"),
      numberField("min_step", "min-step", "D", &P::min_step, finiteIn(atLeast(0)),
                  "smallest level difference across an edge", "1.5 h"),
      numberField("radius", "", "", &P::radius, atLeast(0), "graph neighbour radius r", "12 h"),
      numberField("ramp_half_width", "ramp-half-width", "A", &P::ramp_half_width, atLeast(0), "standard form a", "2 h"),
      numberField("window_half_width", "window-half-width", "B", &P::window_half_width, atLeast(0), "standard form b",
                  "a + 2 r"),
      numberField("step_height", "step-height", "D", &P::step_height, atLeast(0), "standard form d_l", "4 h"),
      numberField("half_samples", "half-samples", "N", &P::half_samples, between(1, 4096), "template samples 2N+1"),
      numberField("edge_width", "edge-width", "W", &P::edge_width, atLeast(0), "largest foot-to-top distance", "2 r"),
      numberField("max_region_length", "max-region-length", "L", &P::max_region_length, atLeast(0),
                  "longest region along a profile", "R"),
      switchField<P>("use_rings", "no-rings", &P::use_rings, false, "no detection in the u-direction (rings)"),
      switchField<P>("use_strips", "no-strips", &P::use_strips, false, "no detection in the v-direction (strips)"),
      numberField("peak_fraction", "template-peak-fraction", "F", &P::peak_fraction, between(0, 1),
                  "beyond the paper: keep a detected point at F of its local peak\nheight (0: off, the plain union)"),
      numberField("peak_smoothing", "template-peak-smoothing", "W", &P::peak_smoothing, finiteIn(atLeast(0)),
                  "window of a region's peak height", "6 h"),
      numberField("peak_radius", "template-peak-radius", "D", &P::peak_radius, finiteIn(atLeast(0)),
                  "radius for the other direction's peaks", "r")};
}

std::string
detail::invalidParameter(const TemplateSegmentationParameters& p)
{
  const std::string bad = firstOutOfRange(parameterTable<TemplateSegmentationParameters>(), p);
  if (bad.empty() && p.level == 0. && !(p.level_sigmas > 0. || p.min_level > 0.))
    return parameterOutOfRange("level", p.level, "> 0 where level_sigmas and min_level are 0");
  return bad;
}
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::TemplateDecorationSegmentation)
