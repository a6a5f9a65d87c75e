#pragma once

#include <pcl_decoration/differentiation_graph_feature.h>
#include <pcl_decoration/point_spacing.h>

#include <pcl/console/print.h>

#include <cmath>
#include <limits>

namespace pcl_decoration
{
template <typename PointInT, typename PointOutT>
bool
DifferentiationGraphFeature<PointInT, PointOutT>::initCompute()
{
  ring_graphs_.clear();
  strip_graphs_.clear();
  used_radius_ = 0.;
  error_.clear();
  if (!pcl::PCLBase<PointInT>::initCompute())
    return reportError("compute", "No input cloud.");
  const auto fail = [this](const char* message) {
    pcl::PCLBase<PointInT>::deinitCompute();
    return reportError("compute", message);
  };
  if (input_->empty() || indices_->empty())
    return fail("The input cloud is empty.");
  if (!profiles_)
    return fail("No profiles: call setProfiles with a RectangularSurfaceClassification's result.");
  if (k_ != 0)
    return fail("k-nearest search is not used: the neighbours lie within a radius (setRadiusSearch).");
  if (!(search_radius_ >= 0.) || !std::isfinite(search_radius_))
    return fail("The radius must be positive, or 0 for its default.");
  for (const auto* group : {&profiles_->rings, &profiles_->strips})
    for (const Profile& profile : *group)
    {
      if (profile.indices.size() != profile.l.size() || profile.d.size() != profile.l.size())
        return fail("A profile's l, d and indices differ in size.");
      for (const auto index : profile.indices)
        if (index < 0 || static_cast<std::size_t>(index) >= input_->size())
          return fail("The profiles do not belong to the input cloud (index out of range).");
    }
  used_radius_ = search_radius_;
  if (used_radius_ == 0.)
  {
    const double spacing =
        profiles_->point_spacing > 0. ? profiles_->point_spacing : estimatePointSpacing<PointInT>(input_, *indices_);
    used_radius_ = kGraphRadiusSpacings * spacing;
    if (!(used_radius_ > 0.))
      return fail("Cannot derive the radius from the point spacing (fewer than two finite points).");
  }
  return true;
}

template <typename PointInT, typename PointOutT>
void
DifferentiationGraphFeature<PointInT, PointOutT>::computeFeature(PointCloudOut& output)
{
  const auto& rings = profiles_->rings;
  const auto& strips = profiles_->strips;
  ring_graphs_.resize(rings.size());
  strip_graphs_.resize(strips.size());
  const std::ptrdiff_t ring_count = static_cast<std::ptrdiff_t>(rings.size());
  const std::ptrdiff_t total = ring_count + static_cast<std::ptrdiff_t>(strips.size());
  // Each profile is independent: the result does not depend on the thread count.
#pragma omp parallel for schedule(dynamic)
  for (std::ptrdiff_t k = 0; k < total; ++k)
  {
    if (k < ring_count)
      ring_graphs_[k] = computeDifferentiationGraph(rings[k], used_radius_, signed_angle_);
    else
      strip_graphs_[k - ring_count] = computeDifferentiationGraph(strips[k - ring_count], used_radius_, signed_angle_);
  }

  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> alpha_u(input_->size(), nan), alpha_v(input_->size(), nan);
  const auto scatter = [](const std::vector<DifferentiationGraph>& graphs, std::vector<float>& alpha) {
    for (const auto& graph : graphs)
      for (std::size_t r = 0; r < graph.indices.size(); ++r)
        alpha[graph.indices[r]] = graph.alpha[r];
  };
  scatter(ring_graphs_, alpha_u);
  scatter(strip_graphs_, alpha_v);
  bool dense = true;
  for (std::size_t k = 0; k < indices_->size(); ++k)
  {
    output[k].alpha_u = alpha_u[(*indices_)[k]];
    output[k].alpha_v = alpha_v[(*indices_)[k]];
    dense = dense && std::isfinite(output[k].alpha_u) && std::isfinite(output[k].alpha_v);
  }
  output.is_dense = dense;
}
}  // namespace pcl_decoration
