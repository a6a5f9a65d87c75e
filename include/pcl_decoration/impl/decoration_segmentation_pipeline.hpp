#pragma once

#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/differentiation_graph_feature.h>
#include <pcl_decoration/rectangular_surface_classification.h>
#include <pcl_decoration/impl/euclidean_clusters.h>
#include <pcl_decoration/impl/part_order.h>
#include <pcl_decoration/impl/union_find.h>
#include <pcl_decoration/impl/unit_hash.h>
#include <pcl_decoration/impl/template_decoration_segmentation.hpp>

#include <Eigen/Eigenvalues>

#include <pcl/common/io.h>
#include <pcl/common/time.h>
#include <pcl/console/print.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>

namespace pcl_decoration
{
namespace detail
{
/** \brief Replaces \a parts by one part per tree of \a parent (each in the order of its first
 *  member, the members' indices appended in their order). */
inline void
joinParts(std::vector<int>& parent, std::vector<pcl::PointIndices>& parts)
{
  std::vector<int> joined(parts.size(), -1);
  std::vector<pcl::PointIndices> merged;
  for (std::size_t k = 0; k < parts.size(); ++k)
  {
    int& target = joined[findRoot(parent, static_cast<int>(k))];
    if (target < 0)
    {
      target = static_cast<int>(merged.size());
      merged.emplace_back();
    }
    auto& into = merged[target].indices;
    into.insert(into.end(), parts[k].indices.begin(), parts[k].indices.end());
  }
  parts.swap(merged);
}
}  // namespace detail

template <typename PointT>
pcl::IndicesPtr
DecorationSegmentationPipeline<PointT>::templateSample(const pcl::Indices& finite) const
{
  const double share = static_cast<double>(parameters_.template_sample) / static_cast<double>(finite.size());
  const pcl::IndicesPtr sample(new pcl::Indices);
  sample->reserve(parameters_.template_sample + parameters_.template_sample / 8);
  for (const auto index : finite)
  {
    const PointT& point = (*input_)[index];
    if (detail::coordinateHash(point.x, point.y, point.z, 1) < share)
      sample->push_back(index);
  }
  return sample;
}

template <typename PointT>
void
DecorationSegmentationPipeline<PointT>::segment(std::vector<pcl::PointIndices>& parts)
{
  parts_.clear();
  limb_backgrounds_.clear();
  segmentParts(parts);
  parts_ = parts;
  segmented_size_ = input_ ? input_->size() : 0;
}

template <typename PointT>
pcl::IndicesPtr
DecorationSegmentationPipeline<PointT>::getBackground() const
{
  const std::size_t n = input_ ? input_->size() : 0;
  const std::vector<std::uint32_t> labels = partLabels(parts_, n);
  pcl::IndicesPtr background(new pcl::Indices);
  for (std::size_t k = 0; k < n; ++k)
    if (labels[k] == 0)
      background->push_back(static_cast<pcl::index_t>(k));
  return background;
}

template <typename PointT>
pcl::IndicesPtr
DecorationSegmentationPipeline<PointT>::getBackground(std::size_t limb) const
{
  pcl::IndicesPtr background(new pcl::Indices);
  if (limb >= limbs_.size())
    return background;
  const std::vector<std::uint32_t> labels = partLabels(parts_, input_ ? input_->size() : 0);
  for (const auto k : limbs_[limb].points)
    if (static_cast<std::size_t>(k) < labels.size() && labels[k] == 0)
      background->push_back(k);
  return background;
}

template <typename PointT>
bool
DecorationSegmentationPipeline<PointT>::hasBaseSurfaces(const char* call)
{
  error_.clear();
  if (limbs_.empty())
    return reportError(call, "No segment() before it, or it failed.");
  if (!limbs_.front().base)
    return reportError(call, "No base surface: the refined method's segment() gives one.");
  if (!input_ || input_->size() != segmented_size_)
    return reportError(call, "The input cloud is not the one segment() ran on.");
  return true;
}

template <typename PointT>
const pcl::IndicesPtr&
DecorationSegmentationPipeline<PointT>::limbBackground(std::size_t limb)
{
  if (limb_backgrounds_.size() != limbs_.size())
    limb_backgrounds_.assign(limbs_.size(), nullptr);
  if (!limb_backgrounds_[limb])
    limb_backgrounds_[limb] = getBackground(limb);
  return limb_backgrounds_[limb];
}

template <typename PointT>
void
DecorationSegmentationPipeline<PointT>::fillHoles(pcl::PointCloud<pcl::PointNormal>& generated,
                                                  const HoleFillingParameters& parameters)
{
  generated.clear();
  if (!hasBaseSurfaces("fillHoles"))
    return;
  std::vector<AxisCloud> axes;
  for (const auto& limb : limbs_)
    axes.push_back(limb.axis);
  for (std::size_t b = 0; b < limbs_.size(); ++b)
  {
    BaseSurfaceHoleFilling<PointT> filling;
    filling.setInputCloud(input_);
    filling.setIndices(limbBackground(b));
    filling.setBaseSurface(limbs_[b].base);
    filling.setLimbChart(limbs_[b].chart);
    filling.setParameters(parameters);
    pcl::PointCloud<pcl::PointNormal> on_limb;
    filling.fill(on_limb);
    if (!filling.getErrorMessage().empty())
    {
      reportError("fillHoles", "Limb " + std::to_string(b + 1) + ": " + filling.getErrorMessage());
      generated.clear();
      return;
    }
    if (limbs_.size() > 1)
    {
      Eigen::Matrix3Xf positions(3, static_cast<Eigen::Index>(on_limb.size()));
      for (std::size_t k = 0; k < on_limb.size(); ++k)
        positions.col(static_cast<Eigen::Index>(k)) = on_limb[k].getVector3fMap();
      const std::vector<int> owner = limbOwnership(axes, positions);
      pcl::PointCloud<pcl::PointNormal> own;
      for (std::size_t k = 0; k < on_limb.size(); ++k)
        if (owner[k] == static_cast<int>(b))
          own.push_back(on_limb[k]);
      on_limb.swap(own);
    }
    generated += on_limb;
  }
}

template <typename PointT>
void
DecorationSegmentationPipeline<PointT>::computeSolid(std::size_t part, pcl::PointCloud<pcl::PointNormal>& cloud,
                                                     pcl::PolygonMesh& mesh,
                                                     const DecorationSolidParameters& parameters,
                                                     DecorationSolidInfo* info)
{
  cloud.clear();
  mesh = pcl::PolygonMesh();
  if (info)
    *info = DecorationSolidInfo();
  if (!hasBaseSurfaces("computeSolid"))
    return;
  if (part >= parts_.size())
  {
    reportError("computeSolid", "No part " + std::to_string(part + 1) + ": the last segment() gave " +
                                    std::to_string(parts_.size()) + ".");
    return;
  }
  const std::size_t limb = static_cast<std::size_t>(part_limbs_[part]);
  DecorationSolid<PointT> solid;
  solid.setInputCloud(input_);
  solid.setIndices(pcl::IndicesPtr(new pcl::Indices(parts_[part].indices)));
  solid.setSurroundingIndices(limbBackground(limb));
  solid.setBaseSurface(limbs_[limb].base);
  solid.setLimbChart(limbs_[limb].chart);
  solid.setParameters(parameters);
  solid.compute(cloud, mesh);
  if (!solid.getErrorMessage().empty())
    reportError("computeSolid", "Part " + std::to_string(part + 1) + ": " + solid.getErrorMessage());
  if (info)
    *info = solid.getInfo();
}

template <typename PointT>
void
DecorationSegmentationPipeline<PointT>::clearResults()
{
  axis_.clear();
  template_decoration_.clear();
  refined_decoration_.clear();
  modified_decoration_.clear();
  heights_.clear();
  base_.reset();
  chart_.reset();
  limbs_.clear();
  part_limbs_.clear();
  timings_ = DecorationSegmentationTimings();
  spacing_ = 0.;
}

template <typename PointT>
bool
DecorationSegmentationPipeline<PointT>::chartLimb(const pcl::Indices& finite)
{
  const LimbChart::Ptr chart(new LimbChart);
  if (!chart->compute(*input_, finite, AxisCloud::ConstPtr(new AxisCloud(axis_))))
  {
    reportError("segment", "The points cannot be charted around the axis: " + chart->getErrorMessage());
    return false;
  }
  chart_ = chart;
  return true;
}

template <typename PointT>
void
DecorationSegmentationPipeline<PointT>::segmentParts(std::vector<pcl::PointIndices>& parts)
{
  parts.clear();
  clearResults();
  if (!startCall("segment"))
    return;
  const DecorationSegmentationParameters& p = parameters_;
  const std::string invalid = detail::firstOutOfRange(p);
  if (!invalid.empty())
  {
    reportError("segment", invalid);
    deinitCompute();
    return;
  }
  const pcl::Indices finite = finiteIndices();
  if (finite.size() < 10)
  {
    reportError("segment", "Too few finite points (" + std::to_string(finite.size()) + ").");
    deinitCompute();
    return;
  }
  const pcl::IndicesPtr finite_ptr(new pcl::Indices(finite));
  pcl::StopWatch total_watch, watch;

  // 1. The medial axis.
  if (given_axis_)
    axis_ = *given_axis_;
  else
  {
    report("medial axis");
    MedialAxisEstimation<PointT> mae;
    mae.setInputCloud(input_);
    mae.setIndices(finite_ptr);
    mae.setParameters(p.axis);
    mae.compute(axis_);
    if (axis_.size() < 2)
    {
      reportError("segment", "No usable medial axis: " + mae.getErrorMessage());
      deinitCompute();
      return;
    }
    if (mae.getStatistics().limbs > 1)
    {
      timings_.axis = watch.getTimeSeconds();
      segmentLimbs(mae.getBranches(), mae.getPrincipalBranch(), finite, parts);
      timings_.total = total_watch.getTimeSeconds();
      deinitCompute();
      return;
    }
  }
  timings_.axis = watch.getTimeSeconds();

  // The limb chart, which every later stage reads (timed with the classification).
  watch.reset();
  if (!chartLimb(finite))
  {
    deinitCompute();
    return;
  }
  timings_.classification = watch.getTimeSeconds();

  // 2-4. The paper's template method (Refined, of a dense cloud: on a sample).
  const bool sampled =
      p.method == SegmentationMethod::Refined && p.template_sample > 0 && finite.size() > p.template_sample;
  if (!detectByTemplate(sampled ? templateSample(finite) : finite_ptr, sampled))
  {
    deinitCompute();
    return;
  }

  // 5. Refined: the base surface and the height refinement (timed inside).
  if (p.method == SegmentationMethod::Refined && !refine(finite_ptr))
  {
    deinitCompute();
    return;
  }

  // 6. The modification of §3.4, then the parts.
  report("parts");
  watch.reset();
  const bool refined = p.method == SegmentationMethod::Refined;
  const pcl::Indices& decoration = refined ? refined_decoration_ : template_decoration_;
  if (refined ? p.refined_modification : p.modification)
    modify(finite, decoration);
  else
    modified_decoration_ = decoration;
  timings_.modification = watch.getTimeSeconds();
  watch.reset();
  cluster(parts);
  timings_.clustering = watch.getTimeSeconds();
  timings_.total = total_watch.getTimeSeconds();
  limbs_.push_back(SegmentedLimb{finite, axis_, base_, chart_});
  part_limbs_.assign(parts.size(), 0);
  deinitCompute();
}

template <typename PointT>
bool
DecorationSegmentationPipeline<PointT>::detectByTemplate(const pcl::IndicesPtr& template_indices, bool sampled)
{
  const DecorationSegmentationParameters& p = parameters_;
  // 2. Rings, strips and their expanded profiles.
  report("rings and strips");
  pcl::StopWatch watch;
  RectangularSurfaceClassification<PointT> rsc;
  rsc.setInputCloud(input_);
  rsc.setIndices(template_indices);
  rsc.setLimbChart(chart_);
  rsc.setSectorCount(p.sector_count);
  // (A sample's spacing is its own.)
  const double spacing = p.point_spacing > 0. ? p.point_spacing : chart_->getPointSpacing();
  rsc.setPointSpacing(sampled ? 0. : spacing);
  pcl::PointCloud<RectangularSurfacePoint> surface;
  rsc.compute(surface);
  if (surface.size() != template_indices->size() || !rsc.getProfiles())
    return reportError("segment", "The points cannot be classified around the axis.");
  const double template_spacing = rsc.getProfiles()->point_spacing;
  spacing_ = sampled ? spacing : template_spacing;
  timings_.classification += watch.getTimeSeconds();

  // 3. The signed differentiation graphs.
  report("differentiation graphs");
  watch.reset();
  DifferentiationGraphFeature<PointT, TangentVariation> dg;
  dg.setInputCloud(input_);
  dg.setIndices(template_indices);
  dg.setProfiles(rsc.getProfiles());
  dg.setRadiusSearch(p.graph_radius > 0. ? p.graph_radius : kGraphRadiusSpacings * template_spacing);
  dg.setSignedAngle(true);
  pcl::PointCloud<TangentVariation> alpha;
  dg.compute(alpha);
  if (alpha.size() != template_indices->size())
    return reportError("segment", "The differentiation graphs cannot be computed.");
  timings_.graph = watch.getTimeSeconds();

  // 4. The template segmentation (paper §3.3).
  report("template");
  watch.reset();
  segmentation_.setInputCloud(input_);
  segmentation_.setIndices(template_indices);
  segmentation_.setParameters(p.segmentation);
  segmentation_.setDifferentiationGraphs(dg.getRingGraphs(), dg.getStripGraphs(), dg.getUsedRadius(), template_spacing);
  segmentation_.setNegative(false);
  segmentation_.filter(template_decoration_);
  if (!segmentation_.getErrorMessage().empty())
    return reportError("segment", segmentation_.getErrorMessage());
  std::sort(template_decoration_.begin(), template_decoration_.end());
  timings_.segmentation = watch.getTimeSeconds();

  return true;
}

namespace detail
{
/** \brief pcl::StatisticalOutlierRemoval on the sub-cloud \a subset of \a cloud (its own
 *  neighbourhoods): the input indices of its inliers and of its outliers. */
template <typename PointT>
void
statisticalOutliers(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& subset, int mean_k, double stddev,
                    pcl::Indices& inliers, pcl::Indices& outliers)
{
  inliers.clear();
  outliers.clear();
  if (subset.size() <= static_cast<std::size_t>(mean_k))
  {
    inliers = subset;  // too few points for statistics: nothing is an outlier
    return;
  }
  typename pcl::PointCloud<PointT>::Ptr part(new pcl::PointCloud<PointT>);
  pcl::copyPointCloud(cloud, subset, *part);
  pcl::StatisticalOutlierRemoval<PointT> sor(true);
  sor.setInputCloud(part);
  sor.setMeanK(mean_k);
  sor.setStddevMulThresh(stddev);
  pcl::Indices kept;
  sor.filter(kept);
  for (const auto k : kept)
    inliers.push_back(subset[k]);
  for (const auto k : *sor.getRemovedIndices())
    outliers.push_back(subset[k]);
  std::sort(inliers.begin(), inliers.end());
  std::sort(outliers.begin(), outliers.end());
}
}  // namespace detail

template <typename PointT>
bool
DecorationSegmentationPipeline<PointT>::refine(const pcl::IndicesPtr& finite)
{
  report("base surface");
  pcl::StopWatch watch;
  const pcl::IndicesConstPtr seeds(new pcl::Indices(template_decoration_));
  BSplineSurfaceFitting<PointT> fitting;
  fitting.setInputCloud(input_);
  fitting.setIndices(finite);
  fitting.setLimbChart(chart_);
  fitting.setDecorationMask(seeds);
  fitting.setParameters(parameters_.base_surface);
  const BSplineSurface::Ptr base(new BSplineSurface);
  fitting.compute(*base);
  if (!fitting.getErrorMessage().empty())
    return reportError("segment", "No base surface: " + fitting.getErrorMessage());
  base_ = base;
  timings_.base_surface = watch.getTimeSeconds();

  report("height refinement");
  watch.reset();
  HeightRefinement<PointT> refinement;
  refinement.setInputCloud(input_);
  refinement.setIndices(finite);
  refinement.setBaseSurface(base_);
  refinement.setLimbChart(chart_);
  refinement.setSeeds(seeds);
  refinement.setParameters(parameters_.refinement);
  refinement.segment(refined_decoration_);
  if (!refinement.getErrorMessage().empty())
    return reportError("segment", "No height refinement: " + refinement.getErrorMessage());
  const std::vector<float>& heights = refinement.getHeights();
  heights_.assign(input_->size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t e = 0; e < finite->size(); ++e)
    heights_[(*finite)[e]] = heights[e];
  std::sort(refined_decoration_.begin(), refined_decoration_.end());
  timings_.refinement = watch.getTimeSeconds();
  return true;
}

template <typename PointT>
void
DecorationSegmentationPipeline<PointT>::segmentLimbs(const std::vector<AxisCloud>& limbs, int principal,
                                                     const pcl::Indices& finite, std::vector<pcl::PointIndices>& parts)
{
  // Each limb is segmented as a limb of its own, on its own points with its own axis; the junction
  // stays background.
  Eigen::Matrix3Xf positions(3, static_cast<Eigen::Index>(finite.size()));
  for (Eigen::Index k = 0; k < positions.cols(); ++k)
    positions.col(k) = (*input_)[finite[static_cast<std::size_t>(k)]].getVector3fMap();
  const std::vector<int> owner = limbOwnership(limbs, positions);
  std::vector<pcl::Indices> members(limbs.size());
  for (std::size_t k = 0; k < finite.size(); ++k)
    if (owner[k] >= 0)
      members[owner[k]].push_back(finite[k]);
  for (std::size_t b = 0; b < limbs.size(); ++b)
  {
    DecorationSegmentationPipeline<PointT> limb;
    limb.setInputCloud(input_);
    limb.setIndices(pcl::IndicesPtr(new pcl::Indices(members[b])));
    limb.setParameters(parameters_);
    limb.setAxis(typename AxisCloud::ConstPtr(new AxisCloud(limbs[b])));
    if (progress_)
      limb.setProgressCallback([this, b, n = limbs.size()](const std::string& stage) {
        report("limb " + std::to_string(b + 1) + " of " + std::to_string(n) + ": " + stage);
      });
    std::vector<pcl::PointIndices> limb_parts;
    limb.segment(limb_parts);
    if (!limb.getErrorMessage().empty())
    {
      if (static_cast<int>(b) == principal)
      {
        reportError("segment", "The main limb of a forked cloud: " + limb.getErrorMessage());
        parts.clear();
        limbs_.clear();
        part_limbs_.clear();
        heights_.clear();
        return;
      }
      continue;  // a side limb too short or too thin to segment stays background
    }
    parts.insert(parts.end(), limb_parts.begin(), limb_parts.end());
    part_limbs_.insert(part_limbs_.end(), limb_parts.size(), static_cast<int>(limbs_.size()));
    limbs_.push_back(SegmentedLimb{members[b], limbs[b], limb.getBaseSurface(), limb.getLimbs().front().chart});
    const auto gather = [](pcl::Indices& into, const pcl::Indices& from) {
      into.insert(into.end(), from.begin(), from.end());
    };
    gather(template_decoration_, limb.getTemplateDecoration());
    gather(refined_decoration_, limb.getRefinedDecoration());
    gather(modified_decoration_, limb.getModifiedDecoration());
    if (!limb.getHeights().empty())
    {
      if (heights_.empty())
        heights_.assign(input_->size(), std::numeric_limits<float>::quiet_NaN());
      for (const auto index : members[b])
        heights_[index] = limb.getHeights()[index];
    }
    const DecorationSegmentationTimings& t = limb.getTimings();
    timings_.classification += t.classification;
    timings_.graph += t.graph;
    timings_.segmentation += t.segmentation;
    timings_.base_surface += t.base_surface;
    timings_.refinement += t.refinement;
    timings_.modification += t.modification;
    timings_.clustering += t.clustering;
    if (static_cast<int>(b) == principal)
    {
      axis_ = limbs[b];
      base_ = limb.getBaseSurface();
      spacing_ = limb.getPointSpacing();
      segmentation_ = limb.getTemplateSegmentation();
    }
  }
  for (pcl::Indices* list : {&template_decoration_, &refined_decoration_, &modified_decoration_})
    std::sort(list->begin(), list->end());
  // Largest first, as on one limb; each part keeps its limb.
  std::vector<std::size_t> order(parts.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&parts](std::size_t x, std::size_t y) { return detail::largerPart(parts[x], parts[y]); });
  std::vector<pcl::PointIndices> sorted;
  std::vector<int> limb_of;
  for (const std::size_t k : order)
  {
    sorted.push_back(std::move(parts[k]));
    limb_of.push_back(part_limbs_[k]);
  }
  parts.swap(sorted);
  part_limbs_.swap(limb_of);
}

template <typename PointT>
void
DecorationSegmentationPipeline<PointT>::modify(const pcl::Indices& finite, const pcl::Indices& decoration)
{
  // The background: the finite points that are not decoration (both lists ascending).
  pcl::Indices background;
  std::set_difference(finite.begin(), finite.end(), decoration.begin(), decoration.end(),
                      std::back_inserter(background));
  pcl::Indices kept, outliers;
  detail::statisticalOutliers(*input_, background, parameters_.sor_mean_k, parameters_.sor_stddev, kept, outliers);
  // SOR on the union of the outliers and the decoration: the modified decoration.
  pcl::Indices candidates, removed;
  std::set_union(outliers.begin(), outliers.end(), decoration.begin(), decoration.end(),
                 std::back_inserter(candidates));
  detail::statisticalOutliers(*input_, candidates, parameters_.sor_mean_k, parameters_.sor_stddev, modified_decoration_,
                              removed);
}

template <typename PointT>
void
DecorationSegmentationPipeline<PointT>::cluster(std::vector<pcl::PointIndices>& parts) const
{
  parts.clear();
  if (modified_decoration_.empty())
    return;
  const bool refined = parameters_.method == SegmentationMethod::Refined;
  const double tolerance =
      parameters_.cluster_tolerance > 0. ? parameters_.cluster_tolerance : (refined ? 4. : 3.) * spacing_;
  // The clusters of pcl::EuclideanClusterExtraction (the same sets), found on a grid.
  Eigen::Matrix3Xf points(3, static_cast<Eigen::Index>(modified_decoration_.size()));
  for (Eigen::Index c = 0; c < points.cols(); ++c)
    points.col(c) = (*input_)[modified_decoration_[c]].getVector3fMap();
  parts = detail::euclideanClusters(points, modified_decoration_, tolerance,
                                    static_cast<std::size_t>(parameters_.min_cluster_size),
                                    std::numeric_limits<std::size_t>::max());
  // Each part keeps the points standing at least part_height_fraction of its peak (points the SOR
  // added, with no region, are kept).
  const double fraction = refined ? 0. : parameters_.part_height_fraction;
  const std::vector<float>& heights = segmentation_.getRegionHeights();
  if (fraction > 0. && heights.size() == input_->size())
  {
    std::vector<pcl::PointIndices> kept;
    for (auto& part : parts)
    {
      std::vector<float> h;
      for (const auto i : part.indices)
        if (heights[i] > 0.f)
          h.push_back(heights[i]);
      if (!h.empty())
      {
        const auto q = h.begin() + static_cast<std::ptrdiff_t>(0.9 * (h.size() - 1));
        std::nth_element(h.begin(), q, h.end());
        const double bar = fraction * *q;
        pcl::Indices high;
        for (const auto i : part.indices)
          if (!(heights[i] > 0.f) || heights[i] >= bar)
            high.push_back(i);
        part.indices.swap(high);
      }
      if (part.indices.size() >= static_cast<std::size_t>(parameters_.min_cluster_size))
        kept.push_back(std::move(part));
    }
    parts.swap(kept);
  }
  std::vector<float> radii;
  for (const auto& a : axis_)
    if (std::isfinite(a.radius))
      radii.push_back(a.radius);
  if (!radii.empty())
  {
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    const double gap = parameters_.piece_gap > 0. ? parameters_.piece_gap : 0.25 * radii[radii.size() / 2];
    if (gap > tolerance && parts.size() > 1)
      mergePieces(parts, gap);
    if (parts.size() >= 3)
      mergeBeadRows(parts, radii[radii.size() / 2]);
  }
  // Largest first; equal sizes by their smallest index, so the order never depends on the sort.
  for (auto& part : parts)
    std::sort(part.indices.begin(), part.indices.end());
  std::sort(parts.begin(), parts.end(), detail::largerPart);
}

template <typename PointT>
void
DecorationSegmentationPipeline<PointT>::mergePieces(std::vector<pcl::PointIndices>& parts, double gap) const
{
  // A sample of the parts' points about gap / 8 apart (h: the point spacing), each with its part.
  const double keep = spacing_ > 0. ? std::min(1., std::pow(8. * spacing_ / gap, 2)) : 1.;
  std::vector<int> owner;
  std::vector<Eigen::Vector3f, Eigen::aligned_allocator<Eigen::Vector3f>> kept;
  for (std::size_t k = 0; k < parts.size(); ++k)
    for (const auto i : parts[k].indices)
    {
      const PointT& point = (*input_)[i];
      if (keep >= 1. || detail::coordinateHash(point.x, point.y, point.z, 2) < keep)
      {
        owner.push_back(static_cast<int>(k));
        kept.push_back(point.getVector3fMap());
      }
    }
  pcl::Indices sample(owner.size());
  std::iota(sample.begin(), sample.end(), 0);
  Eigen::Matrix3Xf points(3, static_cast<Eigen::Index>(kept.size()));
  for (Eigen::Index c = 0; c < points.cols(); ++c)
    points.col(c) = kept[static_cast<std::size_t>(c)];
  const std::vector<pcl::PointIndices> pieces =
      detail::euclideanClusters(points, sample, gap, 1, std::numeric_limits<std::size_t>::max());
  // Each part joins the piece of its sampled points (a part with no sampled point stays alone).
  std::vector<int> parent(parts.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& piece : pieces)
    for (const auto s : piece.indices)
      detail::unite(parent, owner[piece.indices.front()], owner[s]);
  detail::joinParts(parent, parts);
}

template <typename PointT>
void
DecorationSegmentationPipeline<PointT>::mergeBeadRows(std::vector<pcl::PointIndices>& parts, double radius) const
{
  // A bead: a round part (its two largest spreads within kRound of each other) narrower than the
  // limb's radius; its diameter 4 sigma (a uniform disc's). Two beads of like size (diameters within
  // a factor kLike) are neighbours in a row when their centres lie within kSpacing mean diameters:
  // strung beads touch or stand apart by at most twice their own size, which is wider than the gap
  // between pieces (piece_gap) when the beads are large.
  constexpr double kRound = 3., kLike = 2., kSpacing = 3.;
  constexpr std::size_t kMinRow = 3;
  std::vector<Eigen::Vector3d> centres(parts.size());
  std::vector<double> diameters(parts.size(), 0.);
  for (std::size_t k = 0; k < parts.size(); ++k)
  {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto i : parts[k].indices)
      sum += (*input_)[i].getVector3fMap().template cast<double>();
    centres[k] = sum / static_cast<double>(parts[k].indices.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const auto i : parts[k].indices)
    {
      const Eigen::Vector3d d = (*input_)[i].getVector3fMap().template cast<double>() - centres[k];
      covariance += d * d.transpose();
    }
    covariance /= static_cast<double>(parts[k].indices.size());
    const Eigen::Vector3d spread =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance, Eigen::EigenvaluesOnly).eigenvalues();
    const double diameter = 4. * std::sqrt(std::max(spread(2), 0.));
    if (spread(2) <= kRound * spread(1) && diameter < radius)
      diameters[k] = diameter;
  }
  std::vector<int> parent(parts.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t a = 0; a < parts.size(); ++a)
    for (std::size_t b = a + 1; b < parts.size(); ++b)
    {
      const double da = diameters[a], db = diameters[b];
      if (da > 0. && db > 0. && std::max(da, db) <= kLike * std::min(da, db) &&
          (centres[a] - centres[b]).norm() <= kSpacing * 0.5 * (da + db))
        detail::unite(parent, static_cast<int>(a), static_cast<int>(b));
    }
  // Only rows join: a pair of like blobs side by side stays two parts.
  std::vector<std::size_t> members(parts.size(), 0);
  for (std::size_t k = 0; k < parts.size(); ++k)
    ++members[detail::findRoot(parent, static_cast<int>(k))];
  for (std::size_t k = 0; k < parts.size(); ++k)
    if (members[detail::findRoot(parent, static_cast<int>(k))] < kMinRow)
      parent[k] = static_cast<int>(k);
  detail::joinParts(parent, parts);
}
}  // namespace pcl_decoration
