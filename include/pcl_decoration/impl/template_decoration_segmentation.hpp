#pragma once

#include <pcl_decoration/template_decoration_segmentation.h>
#include <pcl_decoration/impl/ball_maximum.h>
#include <pcl_decoration/point_spacing.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace pcl_decoration
{
template <typename PointT>
bool
TemplateDecorationSegmentation<PointT>::prepare()
{
  const auto fail = [this](const std::string& message) { return reportError("filter", message); };
  const TemplateSegmentationParameters& p = parameters_;
  if (input_->empty() || indices_->empty())
    return fail("The input cloud is empty.");
  if (!profiles_ && !given_rings_)
    return fail("No profiles: call setProfiles or setDifferentiationGraphs.");
  const std::string invalid = detail::invalidParameter(p);
  if (!invalid.empty())
    return fail(invalid);

  // The profiles or graphs must belong to the input cloud.
  const auto valid = [this](const auto& group) {
    for (const Profile& profile : group)
    {
      if (profile.d.size() != profile.l.size() || profile.indices.size() != profile.l.size())
        return false;
      for (const auto index : profile.indices)
        if (index < 0 || static_cast<std::size_t>(index) >= input_->size())
          return false;
    }
    return true;
  };
  if (profiles_ ? !(valid(profiles_->rings) && valid(profiles_->strips))
                : !(valid(*given_rings_) && valid(*given_strips_)))
    return fail("The profiles do not belong to the input cloud (size or index out of range).");
  if (given_rings_)
    for (const auto* group : {given_rings_.get(), given_strips_.get()})
      for (const DifferentiationGraph& graph : *group)
      {
        if (graph.alpha.size() != graph.l.size())
          return fail("A differentiation graph has no angle for every sample.");
        if (!graph.signed_angle && !graph.l.empty() && parameters_.rule == CandidateRule::FootAndTop)
          return fail("The differentiation graphs are unsigned, and the foot-top candidate rule needs signed "
                      "angles: compute them with DifferentiationGraphFeature::setSignedAngle(true).");
      }

  // The scale: h, then r, then the standard form.
  scale_ = TemplateSegmentationScale();
  double h = profiles_ ? profiles_->point_spacing : given_spacing_;
  if (!(h > 0.))
    h = estimatePointSpacing<PointT>(input_, *indices_);
  if (!(h > 0.) || !std::isfinite(h))
    return fail("Cannot derive the point spacing (fewer than two finite points).");
  scale_.spacing = h;
  scale_.radius = given_rings_ ? given_radius_ : (p.radius > 0. ? p.radius : kGraphRadiusSpacings * h);
  if (!(scale_.radius > 0.) || !std::isfinite(scale_.radius))
    return fail("The graphs' radius must be positive.");
  const double r = scale_.radius;
  scale_.form.a = p.ramp_half_width > 0. ? p.ramp_half_width : 2. * h;
  scale_.form.b = p.window_half_width > 0. ? p.window_half_width : scale_.form.a + 2. * r;
  scale_.form.level = p.step_height > 0. ? p.step_height : 4. * h;
  scale_.form.half_samples = p.half_samples;
  scale_.edge_width = p.edge_width > 0. ? p.edge_width : 2. * r;
  scale_.min_step = p.min_step > 0. ? p.min_step : 1.5 * h;
  scale_.peak_smoothing = p.peak_smoothing > 0. ? p.peak_smoothing : 6. * h;
  scale_.peak_radius = p.peak_radius > 0. ? p.peak_radius : r;
  if (!(scale_.form.b > scale_.form.a))
    return fail("The template window b must be wider than the ramp a.");
  return true;
}

template <typename PointT>
void
TemplateDecorationSegmentation<PointT>::detect(const DifferentiationGraph& graph, double level,
                                               std::vector<DecorationCandidate>& candidates,
                                               std::vector<DecorationRegion>& regions) const
{
  CandidateParameters cp;
  cp.rule = parameters_.rule;
  cp.level = level;
  cp.min_step = scale_.min_step;
  cp.edge_width = scale_.edge_width;
  cp.radius = scale_.radius;
  cp.spacing = scale_.spacing;
  cp.form = scale_.form;
  candidates = decorationCandidates(graph, cp, rising_, falling_);
  double max_length = parameters_.max_region_length;
  if (max_length == 0. && graph.size() > 0)
  {
    // R, the profile's median d (its distance from the axis).
    std::vector<float> d = graph.d;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    max_length = 1.0 * d[d.size() / 2];
  }
  regions =
      decorationRegions(candidates, parameters_.threshold, graph.period, max_length, parameters_.extend_to_minimum);
}

template <typename PointT>
double
TemplateDecorationSegmentation<PointT>::levelOf(const Graphs& graphs) const
{
  if (parameters_.level > 0.)
    return parameters_.level;
  // The robust deviation of the signed angle: most samples lie on the smooth background.
  std::vector<float> alpha;
  for (const DifferentiationGraph& graph : graphs)
    for (const float a : graph.alpha)
      if (std::isfinite(a))
        alpha.push_back(a);
  double sigma = 0.;
  if (!alpha.empty())
  {
    const auto middle = alpha.begin() + alpha.size() / 2;
    std::nth_element(alpha.begin(), middle, alpha.end());
    const float median = *middle;
    for (float& a : alpha)
      a = std::abs(a - median);
    std::nth_element(alpha.begin(), middle, alpha.end());
    sigma = 1.4826 * *middle;
  }
  return std::max(parameters_.min_level, parameters_.level_sigmas * sigma);
}

template <typename PointT>
void
TemplateDecorationSegmentation<PointT>::applyPeakRule(std::vector<unsigned char>& decoration)
{
  const std::size_t n = input_->size();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  point_heights_.assign(n, nan);
  local_peaks_.assign(n, 0.f);
  // Per point: its largest height, the largest peak of its ring and of its strip regions, and
  // which directions hold it (bit 0 rings, bit 1 strips).
  std::vector<float> peaks[2] = {std::vector<float>(n, 0.f), std::vector<float>(n, 0.f)};
  std::vector<unsigned char> directions(n, 0);
  const auto measure = [&](const Graphs& graphs, const std::vector<std::vector<DecorationRegion>>& regions, int group) {
    for (std::size_t g = 0; g < graphs.size(); ++g)
      for (const DecorationRegion& region : regions[g])
      {
        const RegionHeights rh = regionHeights(graphs[g], region, scale_.radius, scale_.peak_smoothing);
        if (!rh.measured)
          continue;  // too little background to judge: its points stay decoration
        for (std::size_t t = 0; t < rh.samples.size(); ++t)
        {
          const auto index = graphs[g].indices[rh.samples[t]];
          directions[index] |= static_cast<unsigned char>(1 << group);
          peaks[group][index] = std::max(peaks[group][index], rh.peak);
          if (!(point_heights_[index] >= rh.heights[t]))
            point_heights_[index] = rh.heights[t];
        }
      }
  };
  measure(*rings_, ring_regions_, 0);
  measure(*strips_, strip_regions_, 1);

  // The finite marked points, and per direction the largest peak within the peak radius of a
  // point (over the points the direction holds).
  pcl::Indices marked, held_by[2];
  for (std::size_t i = 0; i < n; ++i)
  {
    const PointT& point = (*input_)[i];
    if (!decoration[i] || !directions[i] || !std::isfinite(point.x) || !std::isfinite(point.y) ||
        !std::isfinite(point.z))
      continue;
    marked.push_back(static_cast<pcl::index_t>(i));
    for (int group = 0; group < 2; ++group)
      if (directions[i] & (1 << group))
        held_by[group].push_back(static_cast<pcl::index_t>(i));
  }
  if (marked.empty())
    return;
  std::unique_ptr<detail::BallMaximum> around[2];
  for (int group = 0; group < 2; ++group)
  {
    Eigen::Matrix3Xf points(3, static_cast<Eigen::Index>(held_by[group].size()));
    std::vector<float> values(held_by[group].size());
    for (std::size_t j = 0; j < held_by[group].size(); ++j)
    {
      points.col(static_cast<Eigen::Index>(j)) = (*input_)[held_by[group][j]].getVector3fMap();
      values[j] = peaks[group][held_by[group][j]];
    }
    around[group] = std::make_unique<detail::BallMaximum>(points, values, scale_.peak_radius);
  }
  std::vector<unsigned char> keep(marked.size(), 1);
  const auto count = static_cast<std::ptrdiff_t>(marked.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t m = 0; m < count; ++m)
  {
    const auto index = marked[m];
    float peak = std::max(peaks[0][index], peaks[1][index]);
    const int held = directions[index];
    const int other = held == 1 ? 1 : 0;
    // Held by one direction only: the other direction's regions nearby may cross the blob
    // through its crest, where this profile only cut its flank.
    if (held != 3)
      peak = around[other]->maximum((*input_)[index].getVector3fMap(), peak);
    local_peaks_[index] = peak;
    keep[m] = point_heights_[index] >= parameters_.peak_fraction * peak ? 1 : 0;
  }
  for (std::size_t m = 0; m < marked.size(); ++m)
    if (!keep[m])
      decoration[marked[m]] = 0;
}

template <typename PointT>
void
TemplateDecorationSegmentation<PointT>::applyFilter(pcl::Indices& indices)
{
  indices.clear();
  removed_indices_->clear();
  error_.clear();
  ring_candidates_.clear();
  strip_candidates_.clear();
  ring_regions_.clear();
  strip_regions_.clear();
  rings_.reset();
  strips_.reset();
  heights_.clear();
  point_heights_.clear();
  local_peaks_.clear();
  if (!prepare())
    return;

  // The signed graphs (given, or computed here by the same code as DifferentiationGraphFeature).
  if (given_rings_)
  {
    rings_ = given_rings_;
    strips_ = given_strips_;
  }
  else
  {
    auto rings = std::make_shared<Graphs>(profiles_->rings.size());
    auto strips = std::make_shared<Graphs>(profiles_->strips.size());
    const auto ring_count = static_cast<std::ptrdiff_t>(rings->size());
    const auto total = ring_count + static_cast<std::ptrdiff_t>(strips->size());
#pragma omp parallel for schedule(dynamic)
    for (std::ptrdiff_t k = 0; k < total; ++k)
    {
      if (k < ring_count)
        (*rings)[k] = computeDifferentiationGraph(profiles_->rings[k], scale_.radius, true);
      else
        (*strips)[k - ring_count] = computeDifferentiationGraph(profiles_->strips[k - ring_count], scale_.radius, true);
    }
    rings_ = rings;
    strips_ = strips;
  }

  // The standard form's graph s_i, rising (start) and falling (end); the paper's unsigned graph
  // is symmetric, so the literal rule uses one template for both.
  const bool signed_angle = parameters_.rule == CandidateRule::FootAndTop;
  const double template_spacing = 0.25 * scale_.spacing;
  rising_ = standardFormTemplate(scale_.form, scale_.radius, template_spacing, signed_angle, true);
  falling_ = standardFormTemplate(scale_.form, scale_.radius, template_spacing, signed_angle, false);
  if (rising_.empty() || falling_.empty())
  {
    reportError("filter", "The standard form is degenerate (check a, b and d_l).");
    return;
  }

  scale_.ring_level = levelOf(*rings_);
  scale_.strip_level = levelOf(*strips_);

  // Candidates and regions of every profile, independently (thread-count independent).
  ring_candidates_.resize(rings_->size());
  ring_regions_.resize(rings_->size());
  strip_candidates_.resize(strips_->size());
  strip_regions_.resize(strips_->size());
  const auto ring_count = static_cast<std::ptrdiff_t>(rings_->size());
  const auto total = ring_count + static_cast<std::ptrdiff_t>(strips_->size());
#pragma omp parallel for schedule(dynamic)
  for (std::ptrdiff_t k = 0; k < total; ++k)
  {
    if (k < ring_count)
    {
      if (parameters_.use_rings)
        detect((*rings_)[k], scale_.ring_level, ring_candidates_[k], ring_regions_[k]);
    }
    else if (parameters_.use_strips)
      detect((*strips_)[k - ring_count], scale_.strip_level, strip_candidates_[k - ring_count],
             strip_regions_[k - ring_count]);
  }

  // The union of the u- and v-direction regions (§3.4).
  std::vector<unsigned char> decoration(input_->size(), 0);
  heights_.assign(input_->size(), 0.f);
  for (std::size_t i = 0; i < rings_->size(); ++i)
    markRegions((*rings_)[i], ring_regions_[i], decoration, &heights_);
  for (std::size_t j = 0; j < strips_->size(); ++j)
    markRegions((*strips_)[j], strip_regions_[j], decoration, &heights_);
  if (parameters_.peak_fraction > 0.)
    applyPeakRule(decoration);

  indices.reserve(indices_->size());
  for (const auto index : *indices_)
  {
    const PointT& point = (*input_)[index];
    const bool is_decoration =
        decoration[index] && std::isfinite(point.x) && std::isfinite(point.y) && std::isfinite(point.z);
    if (is_decoration != negative_)
      indices.push_back(index);
    else if (extract_removed_indices_)
      removed_indices_->push_back(index);
  }
}
}  // namespace pcl_decoration
