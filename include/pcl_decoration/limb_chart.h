#pragma once
/**
 * \file limb_chart.h
 * \brief LimbChart: where each point of a limb lies around its medial axis, computed once after
 *        the axis (stage 1) and read by every stage after it; ChartInput and AxisInput, the
 *        stages' inputs of it.
 */

#include <pcl_decoration/bspline_surface.h>
#include <pcl_decoration/point_types.h>

#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief The chart of a limb: for every point of a cloud among the given indices, its nearest
 *  sample of the limb's medial axis (the ring of paper §3.1) and its coordinates (s, theta, r)
 *  around the axis (arc length of its foot on the axis, angle in the (N, B) frame there, distance
 *  from the axis; BSplineSurface::project), and the cloud's point spacing h (estimatePointSpacing).
 *
 * Every stage after the axis needs where the points lie around it: the classification its rings,
 * the base surface fit, the height refinement, the hole filling and the solids the coordinates.
 * Computed once and passed on by pointer (ChartInput::setLimbChart), the chart spares each stage
 * its own search and projection, and all of them see the same coordinates
 * (docs/design.md §1). A stage given none charts its points itself.
 *
 * The nearest sample is exact (ties to the lower index), found with bounding spheres of runs of
 * consecutive samples; each point is charted on its own, so any thread count gives the same
 * chart. The coordinates need the axis' frames (tangents and normals); without them the chart
 * holds the nearest samples alone (hasCoordinates () false).
 *
 * \code
 * pcl_decoration::LimbChart::Ptr chart (new pcl_decoration::LimbChart);
 * if (!chart->compute (*cloud, indices, axis))          // axis: from MedialAxisEstimation
 *   std::cerr << chart->getErrorMessage () << "\n";
 * fitting.setLimbChart (chart);                         // BSplineSurfaceFitting
 * refinement.setLimbChart (chart);                      // HeightRefinement
 * const Eigen::Vector3f c = chart->getCoordinates (indices[0]);  // (s, theta, r)
 * \endcode
 */
class LimbChart
{
public:
  using Ptr = std::shared_ptr<LimbChart>;
  using ConstPtr = std::shared_ptr<const LimbChart>;
  using AxisCloud = pcl::PointCloud<AxisPoint>;

  /** \brief Charts the finite points among \a indices of \a cloud around \a axis. False, the
   *  chart empty and the error kept (getErrorMessage), when the axis has fewer than two samples
   *  or a non-finite one. */
  template <typename PointT>
  bool compute(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices, const AxisCloud::ConstPtr& axis);
  /** \brief compute () on every point of \a cloud. */
  template <typename PointT>
  bool compute(const pcl::PointCloud<PointT>& cloud, const AxisCloud::ConstPtr& axis);

  /** \brief The axis of the last compute () (null before the first). */
  AxisCloud::ConstPtr
  getAxis() const
  {
    return axis_;
  }
  /** \brief The size of the cloud charted (0 before compute (), and after one that failed). */
  std::size_t
  getCloudSize() const
  {
    return nearest_.size();
  }
  /** \brief Whether point \a index of the cloud is charted: finite and among the indices. */
  bool
  contains(pcl::index_t index) const
  {
    return index >= 0 && static_cast<std::size_t>(index) < nearest_.size() && nearest_[index] >= 0;
  }
  /** \brief Whether the chart holds coordinates (the axis has frames). */
  bool
  hasCoordinates() const
  {
    return frames_.getAxisSize() > 0;
  }
  /** \brief The nearest axis sample of point \a index of the cloud; -1 where it is not charted. */
  int
  getNearestSample(pcl::index_t index) const
  {
    return contains(index) ? nearest_[index] : -1;
  }
  /** \brief (s, theta, r) of point \a index of the cloud, theta in [0, 2 pi); NaN where it is not
   *  charted or the chart has no coordinates. */
  Eigen::Vector3f getCoordinates(pcl::index_t index) const;
  /** \brief The median point spacing h of the charted points (estimatePointSpacing; 0 with fewer
   *  than two distinct points). */
  double
  getPointSpacing() const
  {
    return spacing_;
  }
  /** \brief One line naming the problem of the last compute () that failed (empty otherwise). */
  const std::string&
  getErrorMessage() const
  {
    return error_;
  }

private:
  /** \brief The core of compute (): charts \a positions (the finite indexed points, of the cloud's
   *  points \a charted, a cloud of \a cloud_size points) around axis_, and measures spacing_. */
  bool chartPoints(const Eigen::Matrix3Xf& positions, const pcl::Indices& charted, std::size_t cloud_size);
  /** \brief The axis sample nearest to \a p: the lowest index among the nearest. */
  int nearestSample(const Eigen::Vector3d& p, std::vector<double>& bounds) const;
  /** \brief The chart emptied, \a message kept; returns false. */
  bool fail(const std::string& message);

  AxisCloud::ConstPtr axis_;
  BSplineSurface frames_;
  Eigen::Matrix3Xd centres_;  ///< the axis samples' positions
  std::size_t run_ = 1;       ///< samples per bounding sphere
  std::vector<Eigen::Vector4d> spheres_;
  std::vector<std::int32_t> nearest_;         ///< per point of the cloud; -1: not charted
  std::vector<Eigen::Vector3f> coordinates_;  ///< per point of the cloud (empty without frames)
  double spacing_ = 0.;
  std::string error_;
};

/** \brief The limb chart a stage reads (beside its PCL base and its ParameterSet): optional; a
 *  stage given none charts or projects its own points. The chart must be of the stage's input
 *  cloud and hold its finite indexed points. */
class ChartInput
{
public:
  /** \brief The chart of the input cloud's limb (LimbChart::compute), e.g. the pipeline's. */
  void
  setLimbChart(const LimbChart::ConstPtr& chart)
  {
    limb_chart_ = chart;
  }
  LimbChart::ConstPtr
  getLimbChart() const
  {
    return limb_chart_;
  }

protected:
  LimbChart::ConstPtr limb_chart_;
};

/** \brief The input of a stage that works around a medial axis (the classification, the base
 *  surface fit): the axis, or a limb chart, whose axis it then is. */
class AxisInput : public ChartInput
{
public:
  /** \brief The medial axis: ordered samples with frames, at least two (default none: the limb
   *  chart's). */
  void
  setAxis(const LimbChart::AxisCloud::ConstPtr& axis)
  {
    axis_ = axis;
  }
  LimbChart::AxisCloud::ConstPtr
  getAxis() const
  {
    return axis_;
  }

protected:
  /** \brief The axis of a call: the one set, else the limb chart's (null with neither). */
  LimbChart::AxisCloud::ConstPtr
  stageAxis() const
  {
    return axis_ ? axis_ : (limb_chart_ ? limb_chart_->getAxis() : nullptr);
  }

  LimbChart::AxisCloud::ConstPtr axis_;
};

/** \brief (s, theta, r) of point \a index of a cloud, at \a p: \a chart's where it holds the point,
 *  else \a p projected around \a surface's axis (BSplineSurface::project), which should be the
 *  chart's. */
inline Eigen::Vector3d
chartCoordinates(const LimbChart::ConstPtr& chart, const BSplineSurface& surface, pcl::index_t index,
                 const Eigen::Vector3d& p)
{
  if (chart && chart->contains(index) && chart->hasCoordinates())
    return chart->getCoordinates(index).cast<double>();
  return surface.project(p);
}

/** \brief The chart a stage works with: \a given where set (it must be of \a cloud, hold every
 *  finite point of \a indices, and be of \a axis where one is set too), else a new chart of those
 *  points around \a axis. Null, with \a error set to one line, where neither will do. */
template <typename PointT>
LimbChart::ConstPtr stageChart(const LimbChart::ConstPtr& given, const pcl::PointCloud<PointT>& cloud,
                               const pcl::Indices& indices, const LimbChart::AxisCloud::ConstPtr& axis,
                               std::string& error);
}  // namespace pcl_decoration

#include <pcl_decoration/impl/limb_chart.hpp>
