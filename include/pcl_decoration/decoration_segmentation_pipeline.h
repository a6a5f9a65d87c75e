#pragma once
/**
 * \file decoration_segmentation_pipeline.h
 * \brief The whole decoration segmentation (docs/design.md §1): medial axis, rectangular surface
 *        classification, differentiation graphs, template segmentation, the modification of
 *        paper §3.4 (pcl::StatisticalOutlierRemoval twice) and the decoration parts (the
 *        clusters of pcl::EuclideanClusterExtraction, found on a grid), with a timing per stage;
 *        then, on request, the hole filling and the parts' solids.
 */

#include <pcl_decoration/base_surface_hole_filling.h>
#include <pcl_decoration/bspline_surface.h>
#include <pcl_decoration/bspline_surface_fitting.h>
#include <pcl_decoration/decoration_solid.h>
#include <pcl_decoration/height_refinement.h>
#include <pcl_decoration/limb_chart.h>
#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/parameter_table.h>
#include <pcl_decoration/point_types.h>
#include <pcl_decoration/stage.h>
#include <pcl_decoration/template_decoration_segmentation.h>

#include <pcl/PointIndices.h>
#include <pcl/PolygonMesh.h>
#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace pcl_decoration
{
/** \brief The decoration method of the pipeline. */
enum class SegmentationMethod
{
  Template,  ///< the paper's template method (§3.3-3.4), TemplateDecorationSegmentation
  /** beyond the paper (docs/design.md §1, §6), the default: the template method, then a robust base surface
   *  (BSplineSurfaceFitting, the template detections masked), then HeightRefinement seeded by them */
  Refined
};

/** \brief All parameters of DecorationSegmentationPipeline beyond those of its stages. Zero
 *  lengths mean: derive from the cloud (h the median point spacing). */
struct DecorationSegmentationParameters
{
  SegmentationMethod method = SegmentationMethod::Refined;  ///< the paper's template method, or refined by height
  MedialAxisParameters axis;                                ///< MedialAxisEstimation (when no axis is given)
  int sector_count = 0;                                     ///< RectangularSurfaceClassification m; 0: strips ~4 h wide
  double point_spacing = 0.;  ///< h of the cloud; 0: estimated (a template sample estimates its own)
  /** \brief Refined only: the template stages (classification, graphs, template segmentation) see
   *  at most this many points, a spatially uniform sample (by a hash of the coordinates: the same
   *  for any order); their detections then seed the refinement and mask the base fit. 0: all.
   *  On a dense scan the noise spans several point spacings, so the profiles of all its points
   *  show no step; a sample's coarser spacing shows the steps again, in a fraction of the time
   *  (docs/design.md §3). */
  std::size_t template_sample = 1500000;
  double graph_radius = 0.;  ///< DifferentiationGraphFeature radius; 0: 12 h (8 h misses thin bands, design.md §2.4)
  TemplateSegmentationParameters segmentation;  ///< TemplateDecorationSegmentation
  bool modification = true;                     ///< the SOR modification of §3.4
  int sor_mean_k = 16;                          ///< neighbours of both SOR filters
  double sor_stddev = 3.;                       ///< standard deviation multiplier of both SOR filters
  /** \brief Euclidean clustering distance; 0: 3 h (Template), 4 h (Refined: the refinement labels
   *  a blob's whole flank, also on a sparsely scanned side where 3 h splits it; docs/design.md §1). */
  double cluster_tolerance = 0.;
  int min_cluster_size = 20;  ///< smallest decoration part (points)
  /** \brief One part per physical piece: parts closer to each other than this are one part (the
   *  beads of a row, the links of a chain, a band's pieces either side of a scan's crease); 0:
   *  0.25 R, R the median radius of the axis (a bead row's gaps are 0.15-0.2 R, distinct
   *  decorations of the presets lie 0.45 R apart or more). Below the cluster tolerance: no merge. */
  double piece_gap = 0.;
  /** \brief Beyond the paper: in each part, drop the points whose regions stand lower than this
   *  fraction of the part's peak height (90th percentile of its region heights). 0 disables (the
   *  default): the local half-peak rule of TemplateDecorationSegmentation (peak_fraction) does this
   *  job point by point, and on top of it this rule only loses true points (docs/design.md §1). */
  double part_height_fraction = 0.;
  BSplineSurfaceParameters base_surface;  ///< BSplineSurfaceFitting (Refined only)
  HeightRefinementParameters refinement;  ///< HeightRefinement (Refined only)
  /** \brief The SOR modification of §3.4 after the refinement (Refined only). Off by default: it
   *  never helps after the refinement and hurts where decoration is thin or small, since SOR on the
   *  background drops the decoration's rim points (docs/design.md §1). */
  bool refined_modification = false;
};

/** \brief The fields of DecorationSegmentationParameters (names, ranges, the tools' options), for parameterTable(). */
ParameterTable<DecorationSegmentationParameters> parameterFields(const DecorationSegmentationParameters*);

/** \brief Wall-clock seconds of each stage of the last segment(). */
struct DecorationSegmentationTimings
{
  double axis = 0.;            ///< MedialAxisEstimation (0 with a given axis)
  double classification = 0.;  ///< RectangularSurfaceClassification
  double graph = 0.;           ///< DifferentiationGraphFeature
  double segmentation = 0.;    ///< TemplateDecorationSegmentation
  double base_surface = 0.;    ///< BSplineSurfaceFitting (Refined; 0 otherwise)
  double refinement = 0.;      ///< HeightRefinement (Refined; 0 otherwise)
  double modification = 0.;    ///< the two StatisticalOutlierRemoval passes
  double clustering = 0.;      ///< the parts: EuclideanClusterExtraction's clusters (on a grid)
  double total = 0.;
};

/** \brief Label of every point of a cloud of \a point_count points: 0 background, k for the
 *  points of parts[k - 1]. */
std::vector<std::uint32_t> partLabels(const std::vector<pcl::PointIndices>& parts, std::size_t point_count);

/** \brief For each column of \a points, the limb of a forked cloud it belongs to (an index into
 *  \a axes, the limbs' axes): the limb whose axis is nearest relative to the nearest axis sample's
 *  radius, where every other limb is more than 1.2 times as far so measured; -1 at the junction,
 *  where two limbs hold it alike (docs/design.md §6.9). */
std::vector<int> limbOwnership(const std::vector<pcl::PointCloud<AxisPoint>>& axes, const Eigen::Matrix3Xf& points);

/** \brief DecorationSegmentationPipeline runs the whole segmentation of docs/design.md §1 on a limb and
 *  returns its decoration parts, largest first (paper §3, Fig. 10):
 *
 *  axis (MedialAxisEstimation, or setAxis) -> RectangularSurfaceClassification ->
 *  DifferentiationGraphFeature (signed) -> TemplateDecorationSegmentation -> the modification of
 *  §3.4: pcl::StatisticalOutlierRemoval on the background gives its outliers,
 *  pcl::StatisticalOutlierRemoval on (outliers + decoration) the modified decoration ->
 *  the clusters pcl::EuclideanClusterExtraction finds on it (finite indices only; the same sets,
 *  found on a grid of tolerance-wide cells, several times faster) give the parts; optionally,
 *  each part keeps the points whose regions reach a fraction of its peak height (part_height_fraction,
 *  off by default: the template segmentation's local half-peak rule replaces it).
 *
 *  SegmentationMethod::Refined (the default; beyond the paper, docs/design.md §1, §6) inserts two stages
 *  after the template segmentation: BSplineSurfaceFitting fits the limb's robust base surface with
 *  the template detections masked, and HeightRefinement, seeded by them, labels every point by
 *  its height above that surface (half of the blob's local peak). Its decoration then goes straight
 *  to the clustering (finite indices only): the SOR passes of §3.4 are off after
 *  the refinement by default (refined_modification, measured) and part_height_fraction is not
 *  applied (the refinement's own half-peak rule replaces it). On a cloud of more than
 *  template_sample points (default 1.5M) the Refined method runs stages 2-4 on a spatially uniform
 *  sample: their detections only seed the refinement and mask the base fit, and on a dense scan
 *  the profiles of all points are noise. SegmentationMethod::Template is the paper's method as
 *  before, on every point.
 *
 *  A forked cloud (MedialAxisEstimation finds its limbs with LevelSetSkeleton; beyond the paper,
 *  docs/design.md §6.9) is segmented limb by limb: each point goes to its limb (limbOwnership),
 *  each limb runs the stages above on its own points and axis, and the junction where two limbs
 *  meet stays background. getLimbs() gives each limb's points, axis and base surface, and
 *  getPartLimbs() each part's limb.
 *
 *  After a Refined segment() the pipeline also runs the last two stages (paper §3.4 and §5):
 *  fillHoles() fills the background's holes on each limb's base surface (BaseSurfaceHoleFilling),
 *  computeSolid() builds a part's closed solid (DecorationSolid), and getBackground() gives the
 *  points no part holds, so that no caller assembles them from the labels.
 *
 *  Every stage's parameters are in DecorationSegmentationParameters; the stage objects are
 *  inspectable after segment() (candidates, graphs, axis). Bad input (no or empty cloud, no usable
 *  axis, a nonsensical parameter) gives PCL_ERROR, no parts and getErrorMessage().
 *  Deterministic for any thread count.
 *
 * \code
 * pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
 * pipeline.setInputCloud (cloud);
 * std::vector<pcl::PointIndices> parts;
 * pipeline.segment (parts);                       // largest part first
 * auto labels = pcl_decoration::partLabels (parts, cloud->size ());
 * std::cout << pipeline.getTimings ().total << " s\n";
 * pcl::PointCloud<pcl::PointNormal> generated;    // stage 8: the background's holes filled
 * pipeline.fillHoles (generated);
 * auto completed = pcl_decoration::completedBackground (*cloud, *pipeline.getBackground (), generated);
 * pcl::PointCloud<pcl::PointNormal> solid;        // stage 9: the largest part's solid
 * pcl::PolygonMesh mesh;
 * pipeline.computeSolid (0, solid, mesh);
 * \endcode
 */
template <typename PointT>
class DecorationSegmentationPipeline : public Stage<DecorationSegmentationPipeline<PointT>, pcl::PCLBase<PointT>>,
                                       public ParameterSet<DecorationSegmentationParameters>
{
public:
  using Ptr = std::shared_ptr<DecorationSegmentationPipeline<PointT>>;
  using ConstPtr = std::shared_ptr<const DecorationSegmentationPipeline<PointT>>;
  using AxisCloud = pcl::PointCloud<AxisPoint>;

  DecorationSegmentationPipeline() = default;

  /** \brief An axis from elsewhere (skips MedialAxisEstimation); nullptr: estimate it (default). */
  void
  setAxis(const AxisCloud::ConstPtr& axis)
  {
    given_axis_ = axis;
  }
  /** \brief Called with each stage's name as the stage starts ("medial axis", "rings and strips",
   *  ..., "parts"; on a forked cloud "limb k of n: " before a limb's stages), for a progress
   *  display on long runs; none by default. It runs on the calling thread, between the stages. */
  void
  setProgressCallback(std::function<void(const std::string&)> progress)
  {
    progress_ = std::move(progress);
  }

  /** \brief Run every stage; \a parts: the decoration parts, largest first, each sorted by index. */
  void segment(std::vector<pcl::PointIndices>& parts);

  /** \brief Stage 8 after a Refined segment(): BaseSurfaceHoleFilling on every limb (getLimbs), with
   *  the limb's background (getBackground(limb)) on its base surface; of a forked cloud each limb
   *  keeps the points it generates on its own ground (limbOwnership: not inside another limb, not
   *  where the limbs meet). \a generated: those points, limb after limb. On failure (no Refined
   *  segment() before, an input cloud other than its own, or a limb's filling fails)
   *  getErrorMessage() and \a generated empty; the results of segment() stay. */
  void fillHoles(pcl::PointCloud<pcl::PointNormal>& generated,
                 const HoleFillingParameters& parameters = HoleFillingParameters());

  /** \brief Stage 9 after a Refined segment(): the closed solid of part \a part (an index into
   *  getParts()) by DecorationSolid on its limb's base surface, the limb's background around it.
   *  \a info, when given, gets what DecorationSolid measured. On failure (no such part, no Refined
   *  segment() before, an input cloud other than its own, or the solid fails) getErrorMessage()
   *  and both outputs empty. */
  void computeSolid(std::size_t part, pcl::PointCloud<pcl::PointNormal>& cloud, pcl::PolygonMesh& mesh,
                    const DecorationSolidParameters& parameters = DecorationSolidParameters(),
                    DecorationSolidInfo* info = nullptr);

  /** \brief Results of the last segment(). */
  const AxisCloud&
  getAxis() const
  {
    return axis_;
  }
  const TemplateDecorationSegmentation<PointT>&
  getTemplateSegmentation() const
  {
    return segmentation_;
  }
  /** \brief Decoration found by the template method, before the modification (ascending; among
   *  the template sample's points where the cloud exceeds template_sample, Refined). */
  const pcl::Indices&
  getTemplateDecoration() const
  {
    return template_decoration_;
  }
  /** \brief Decoration labelled by the height refinement (Refined; ascending; empty otherwise). */
  const pcl::Indices&
  getRefinedDecoration() const
  {
    return refined_decoration_;
  }
  /** \brief The base surface of the last Refined segment() (nullptr otherwise); of the main limb
   *  where the cloud forks (getLimbs). */
  BSplineSurface::ConstPtr
  getBaseSurface() const
  {
    return base_;
  }
  /** \brief One limb of the last segment(): its points (ascending), its axis and its base surface
   *  (Refined; nullptr otherwise). */
  struct SegmentedLimb
  {
    pcl::Indices points;
    AxisCloud axis;
    BSplineSurface::ConstPtr base;
    LimbChart::ConstPtr chart;  ///< its points around its axis
  };
  /** \brief The limbs of the last segment(): one (every finite point) where the cloud does not
   *  fork; for a forked cloud each limb, the points of the junction in none of them. The hole
   *  filling and the solids of a part take its limb's base surface (getPartLimbs). */
  const std::vector<SegmentedLimb>&
  getLimbs() const
  {
    return limbs_;
  }
  /** \brief For each part of the last segment(), the index of its limb in getLimbs(). */
  const std::vector<int>&
  getPartLimbs() const
  {
    return part_limbs_;
  }
  /** \brief The parts of the last segment(), as it gave them. */
  const std::vector<pcl::PointIndices>&
  getParts() const
  {
    return parts_;
  }
  /** \brief The background of the last segment(): every point of the input cloud that no part
   *  holds (ascending; with the non-finite points and those outside the indices), so that each
   *  point is in exactly one of the parts or the background. A new list each call: keep the
   *  pointer while iterating over it. */
  pcl::IndicesPtr getBackground() const;
  /** \brief The background of limb \a limb of getLimbs(): its points that no part holds (ascending);
   *  empty for no such limb. */
  pcl::IndicesPtr getBackground(std::size_t limb) const;
  /** \brief Decoration after the modification, before clustering (ascending). */
  const pcl::Indices&
  getModifiedDecoration() const
  {
    return modified_decoration_;
  }
  /** \brief Per input point, its height above its limb's base surface (HeightRefinement::getHeights)
   *  after a Refined segment(); NaN at the points that have none (non-finite, a forked cloud's
   *  junction or a side limb left unsegmented). Empty after the Template method or a failure. */
  const std::vector<float>&
  getHeights() const
  {
    return heights_;
  }
  /** \brief Median point spacing h of the cloud (the clustering's unit). */
  double
  getPointSpacing() const
  {
    return spacing_;
  }
  const DecorationSegmentationTimings&
  getTimings() const
  {
    return timings_;
  }

  static std::string
  getClassName()
  {
    return "DecorationSegmentationPipeline";
  }

protected:
  PCL_DECORATION_STAGE_USING(Stage<DecorationSegmentationPipeline<PointT>, pcl::PCLBase<PointT>>);

private:
  /** \brief segment() but for keeping the parts (parts_). */
  void segmentParts(std::vector<pcl::PointIndices>& parts);
  /** \brief Empties every result of the last segment() (the axis, the detections, the base
   *  surface, the chart, the limbs, the timings). */
  void clearResults();
  /** \brief chart_: the \a finite points charted around axis_; false (error reported) when they
   *  cannot be. */
  bool chartLimb(const pcl::Indices& finite);
  /** \brief Whether the last segment() gave the limbs their base surfaces (Refined); false with the
   *  error reported for \a call otherwise. */
  bool hasBaseSurfaces(const char* call);
  /** \brief getBackground(\a limb), computed once after each segment(). */
  const pcl::IndicesPtr& limbBackground(std::size_t limb);
  /** \brief The template stages' share of \a finite: each point with probability template_sample / n,
   *  by a hash of its coordinates (in \a finite's order). */
  pcl::IndicesPtr templateSample(const pcl::Indices& finite) const;
  /** \brief Stages 2-4, the paper's template method, on \a template_indices (all of the charted
   *  points, or a \a sampled share of them): template_decoration_ gets the detections, spacing_
   *  the cloud's point spacing. False (error reported) on failure. */
  bool detectByTemplate(const pcl::IndicesPtr& template_indices, bool sampled);
  /** \brief The modification of §3.4 on \a decoration (both SOR passes), into modified_decoration_. */
  void modify(const pcl::Indices& finite, const pcl::Indices& decoration);
  /** \brief The base surface and the height refinement seeded by the template decoration, into
   *  refined_decoration_; false (error set) on failure. */
  bool refine(const pcl::IndicesPtr& finite);
  /** \brief Euclidean clusters of the modified decoration, largest first. */
  void cluster(std::vector<pcl::PointIndices>& parts) const;
  /** \brief Merges the \a parts that lie closer than \a gap to each other into one part each (on a
   *  sample of their points about gap / 8 apart, chosen by a hash of the coordinates). */
  void mergePieces(std::vector<pcl::PointIndices>& parts, double gap) const;
  /** \brief Merges the bead-like \a parts (round, narrower than the limb's \a radius) that stand in
   *  rows of at least three, each within three of their diameters of the next, into one
   *  part per row. */
  void mergeBeadRows(std::vector<pcl::PointIndices>& parts, double radius) const;
  /** \brief Tells the progress callback, if any, that \a stage starts. */
  void
  report(const std::string& stage) const
  {
    if (progress_)
      progress_(stage);
  }
  /** \brief A forked cloud: each of its \a limbs (MedialAxisEstimation's branches of a forked
   *  cloud) segmented as a limb of its own, on the points it owns (limbOwnership), the junction left
   *  background; the results of the \a principal limb stand for the stages' results. */
  void segmentLimbs(const std::vector<AxisCloud>& limbs, int principal, const pcl::Indices& finite,
                    std::vector<pcl::PointIndices>& parts);

  AxisCloud::ConstPtr given_axis_;
  AxisCloud axis_;
  LimbChart::ConstPtr chart_;  ///< the finite points around axis_
  TemplateDecorationSegmentation<PointT> segmentation_;
  pcl::Indices template_decoration_, refined_decoration_, modified_decoration_;
  std::vector<float> heights_;
  BSplineSurface::ConstPtr base_;
  std::vector<SegmentedLimb> limbs_;
  std::vector<int> part_limbs_;
  std::vector<pcl::PointIndices> parts_;
  std::vector<pcl::IndicesPtr> limb_backgrounds_;
  std::size_t segmented_size_ = 0;  ///< the input cloud's size at the last segment()
  double spacing_ = 0.;
  DecorationSegmentationTimings timings_;
  std::function<void(const std::string&)> progress_;
};
}  // namespace pcl_decoration

// The template bodies are in impl/decoration_segmentation_pipeline.hpp, instantiated in
// src/decoration_segmentation_pipeline.cpp for pcl::PointXYZ, PointXYZI, PointXYZRGB, PointNormal
// and PointXYZL; include the .hpp for other point types.
