#pragma once
/**
 * \file decoration_segmentation_pipeline.h
 * \brief The whole decoration segmentation (SPEC §1): medial axis, rectangular surface
 *        classification, differentiation graphs, template segmentation, the modification of
 *        paper §3.4 (pcl::StatisticalOutlierRemoval twice) and the decoration parts
 *        (pcl::EuclideanClusterExtraction), with a timing per stage.
 */

#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/point_types.h>
#include <pcl_decoration/template_decoration_segmentation.h>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief The decoration method of the pipeline. */
enum class SegmentationMethod
{
  Template  ///< the paper's template method (§3.3-3.4), TemplateDecorationSegmentation
  // Refined: the robust base-surface refinement (SPEC §1, next issue) plugs in here: a stage
  // after the template segmentation that relabels by height above a fitted base surface.
};

/** \brief All parameters of DecorationSegmentationPipeline beyond those of its stages. Zero
 *  lengths mean: derive from the cloud (h the median point spacing). */
struct DecorationSegmentationParameters
{
  SegmentationMethod method = SegmentationMethod::Template;
  MedialAxisParameters axis;                 ///< MedialAxisEstimation (when no axis is given)
  int sector_count = 0;                      ///< RectangularSurfaceClassification m; 0: strips ~4 h wide
  double point_spacing = 0.;                 ///< h; 0: estimated
  double graph_radius = 0.;                  ///< DifferentiationGraphFeature radius; 0: 12 h (measured: 8 h misses thin bands)
  TemplateSegmentationParameters segmentation;///< TemplateDecorationSegmentation
  bool modification = true;                  ///< the SOR modification of §3.4
  int sor_mean_k = 16;                       ///< neighbours of both SOR filters
  double sor_stddev = 3.;                    ///< standard deviation multiplier of both SOR filters
  double cluster_tolerance = 0.;             ///< Euclidean clustering distance; 0: 3 h
  int min_cluster_size = 20;                 ///< smallest decoration part (points)
  /** \brief Beyond the paper: in each part, drop the points whose regions stand lower than this
   *  fraction of the part's peak height (90th percentile of its region heights). A ring or strip
   *  that cuts a bead's flank sees a low bump and would label its upper half; the ground truth is
   *  the half height of the bead itself. 0 disables. */
  double part_height_fraction = 0.3;
};

/** \brief Wall-clock seconds of each stage of the last segment(). */
struct DecorationSegmentationTimings
{
  double axis = 0.;            ///< MedialAxisEstimation (0 with a given axis)
  double classification = 0.;  ///< RectangularSurfaceClassification
  double graph = 0.;           ///< DifferentiationGraphFeature
  double segmentation = 0.;    ///< TemplateDecorationSegmentation
  double modification = 0.;    ///< the two StatisticalOutlierRemoval passes
  double clustering = 0.;      ///< EuclideanClusterExtraction
  double total = 0.;
};

/** \brief Label of every point of a cloud of \a point_count points: 0 background, k for the
 *  points of parts[k - 1]. */
std::vector<std::uint32_t>
partLabels(const std::vector<pcl::PointIndices>& parts, std::size_t point_count);

/** \brief DecorationSegmentationPipeline runs the whole segmentation of SPEC §1 on a limb and
 *  returns its decoration parts, largest first (paper §3, Fig. 10):
 *
 *  axis (MedialAxisEstimation, or setAxis) -> RectangularSurfaceClassification ->
 *  DifferentiationGraphFeature (signed) -> TemplateDecorationSegmentation -> the modification of
 *  §3.4: pcl::StatisticalOutlierRemoval on the background gives its outliers,
 *  pcl::StatisticalOutlierRemoval on (outliers + decoration) the modified decoration ->
 *  pcl::EuclideanClusterExtraction on it (finite indices only) gives the parts; beyond the paper,
 *  each part keeps the points whose regions reach half its peak height (part_height_fraction).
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
 * \endcode
 */
template <typename PointT>
class DecorationSegmentationPipeline : public pcl::PCLBase<PointT>
{
public:
  using AxisCloud = pcl::PointCloud<AxisPoint>;

  DecorationSegmentationPipeline() = default;

  /** \brief All parameters at once. */
  void setParameters(const DecorationSegmentationParameters& parameters) { parameters_ = parameters; }
  const DecorationSegmentationParameters& getParameters() const { return parameters_; }
  /** \brief The method (default SegmentationMethod::Template). */
  void setMethod(SegmentationMethod method) { parameters_.method = method; }
  SegmentationMethod getMethod() const { return parameters_.method; }
  /** \brief An axis from elsewhere (skips MedialAxisEstimation); nullptr: estimate it (default). */
  void setAxis(const AxisCloud::ConstPtr& axis) { given_axis_ = axis; }
  /** \brief The SOR modification of §3.4 (default true). */
  void setModification(bool modification) { parameters_.modification = modification; }
  bool getModification() const { return parameters_.modification; }
  /** \brief Neighbours of the SOR filters (default 16). */
  void setSORMeanK(int k) { parameters_.sor_mean_k = k; }
  int getSORMeanK() const { return parameters_.sor_mean_k; }
  /** \brief Standard deviation multiplier of the SOR filters (default 3). */
  void setSORStddevMul(double multiplier) { parameters_.sor_stddev = multiplier; }
  double getSORStddevMul() const { return parameters_.sor_stddev; }
  /** \brief Euclidean clustering distance (default 0: 3 h). */
  void setClusterTolerance(double tolerance) { parameters_.cluster_tolerance = tolerance; }
  double getClusterTolerance() const { return parameters_.cluster_tolerance; }
  /** \brief Smallest decoration part in points (default 20). */
  void setMinClusterSize(int size) { parameters_.min_cluster_size = size; }
  int getMinClusterSize() const { return parameters_.min_cluster_size; }

  /** \brief Fraction of a part's peak height its points must reach (default 0.3; 0: off). */
  void setPartHeightFraction(double fraction) { parameters_.part_height_fraction = fraction; }
  double getPartHeightFraction() const { return parameters_.part_height_fraction; }

  /** \brief Run every stage; \a parts: the decoration parts, largest first, each sorted by index. */
  void segment(std::vector<pcl::PointIndices>& parts);

  /** \brief Results of the last segment(). */
  const AxisCloud& getAxis() const { return axis_; }
  const TemplateDecorationSegmentation<PointT>& getTemplateSegmentation() const { return segmentation_; }
  /** \brief Decoration found by the template method, before the modification (ascending). */
  const pcl::Indices& getTemplateDecoration() const { return template_decoration_; }
  /** \brief Decoration after the modification, before clustering (ascending). */
  const pcl::Indices& getModifiedDecoration() const { return modified_decoration_; }
  /** \brief Median point spacing h used. */
  double getPointSpacing() const { return spacing_; }
  const DecorationSegmentationTimings& getTimings() const { return timings_; }
  /** \brief One line naming the problem of the last failed segment() (empty after success). */
  const std::string& getErrorMessage() const { return error_; }

  static std::string getClassName() { return "DecorationSegmentationPipeline"; }

protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::initCompute;
  using pcl::PCLBase<PointT>::deinitCompute;

private:
  /** \brief The modification of §3.4 on the template decoration (both SOR passes). */
  void modify(const pcl::Indices& finite);
  /** \brief Euclidean clusters of the modified decoration, largest first. */
  void cluster(std::vector<pcl::PointIndices>& parts) const;
  bool fail(const std::string& message);

  DecorationSegmentationParameters parameters_;
  AxisCloud::ConstPtr given_axis_;
  AxisCloud axis_;
  TemplateDecorationSegmentation<PointT> segmentation_;
  pcl::Indices template_decoration_, modified_decoration_;
  double spacing_ = 0.;
  DecorationSegmentationTimings timings_;
  std::string error_;
};
}  // namespace pcl_decoration

// The template bodies are in impl/decoration_segmentation_pipeline.hpp, instantiated in
// src/decoration_segmentation_pipeline.cpp for pcl::PointXYZ, PointXYZI, PointXYZRGB, PointNormal
// and PointXYZL; include the .hpp for other point types.
