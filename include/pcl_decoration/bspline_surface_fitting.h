#pragma once
/**
 * \file bspline_surface_fitting.h
 * \brief Robust least-squares fit of a limb's smooth base surface, a cubic B-spline of the radius
 *        over (s, theta), periodic around the limb (paper §3.4 and §4; docs/design.md §2, §6; beyond the paper).
 */

#include <pcl_decoration/bspline_surface.h>
#include <pcl_decoration/limb_chart.h>
#include <pcl_decoration/parameter_table.h>
#include <pcl_decoration/point_types.h>
#include <pcl_decoration/stage.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief All parameters of BSplineSurfaceFitting. Zero lengths mean: derive from the cloud. */
struct BSplineSurfaceParameters
{
  double knot_spacing = 0.;  ///< knot spacing along s; 0: 0.75 R
  int angular_knots =
      20;  ///< knot intervals around the limb (periodic; 0.31 R of arc: a foot's section, docs/design.md §6.3)
  double smoothness = 1e-3;  ///< second-difference penalty, relative to the mean diagonal of the normal equations
  double upper_cut =
      2.5;  ///< residuals above +upper_cut sigma get weight 0 (decoration), reached in max_rounds / 2 rounds
  double lower_cut = 6.;  ///< residuals below -lower_cut sigma get weight 0 (holes' rims, inner strays)
  int max_rounds = 10;    ///< trimmed reweighting rounds at most
};

/** \brief The fields of BSplineSurfaceParameters (names, ranges, the tools' options), for parameterTable(). */
ParameterTable<BSplineSurfaceParameters> parameterFields(const BSplineSurfaceParameters*);

namespace detail
{
/** \brief The non-template core of BSplineSurfaceFitting: the trimmed, reweighted fit of the
 *  surface's spline to the coordinates (s, theta, r) (columns; all finite), points with
 *  \a excluded set never used, nor a tail of at most 1 % of the points past a gap along s wider
 *  than the knot spacing (strays beyond the limb's ends: the grid spans the rest). Sets the grid, coefficients, radius and noise level of \a surface,
 *  the height r - rho of every point, its final weight (1 kept, 0 trimmed or excluded) and the
 *  number of rounds run. Returns false with \a error set (one line) on failure. */
bool fitBaseSurface(const Eigen::Matrix3Xd& coordinates, const std::vector<char>& excluded,
                    const BSplineSurfaceParameters& parameters, BSplineSurface& surface, Eigen::VectorXd& heights,
                    Eigen::VectorXd& weights, int& rounds, std::string& error);
}  // namespace detail

/** \brief Fits the smooth base surface of a decorated limb: the radius rho(s, theta) over the axis
 *  parameters (arc length s, angle theta in the axis' (N, B) frame) as a least-squares
 *  tensor-product cubic B-spline, open along s and periodic in theta, with a small
 *  second-difference (P-spline) penalty, solved on sparse normal equations (Eigen::SimplicialLDLT).
 *
 * The paper (§3.4, §4) fits a B-spline surface to the background to fill the holes the decoration
 * leaves (Debian's PCL has no on_nurbs, docs/design.md §2). Fitted first and robustly, the same surface
 * gives every point's height above the body (HeightRefinement). Robustness (docs/design.md §6): trimmed
 * reweighting: after each fit, points whose residual r - rho lies above +2.5 sigma (decoration) or
 * below -6 sigma get weight 0, sigma = 1.4826 MAD of the kept residuals, until at most 0.05 % of
 * the points change (or 10 rounds). The upper cut opens over the first half of the rounds (0.5,
 * 1, ... 2.5 sigma): the first fit takes every point, and on a fragment a third covered by
 * decoration it rode up so far, and sigma with it, that the full cut kept the decoration (a 2.5 R
 * thin_bands fragment: sigma 2.7 times the noise, nothing labelled). Points of the decoration mask
 * (e.g. the template method's detections) never count. Knots every 0.75 R along s and 20 around (docs/design.md §6.3); R is the median distance of
 * the points from the axis, so the defaults hold in any unit. A stiff fit could not follow an
 * elliptic section; the small default penalty only bridges the gaps (holes, masked decoration).
 *
 * The axis comes from MedialAxisEstimation (or any source: ordered samples with frames). The
 * points' coordinates (s, theta, r) around it are the limb chart's (LimbChart, setLimbChart:
 * computed once for every stage); without one the fit charts its points itself.
 *
 * Output: the surface (evaluate radius, point, normal at (s, theta); getNoiseLevel () is sigma),
 * and per entry k (input point (*indices_)[k], as in pcl::Feature) the height above the surface
 * (NaN for non-finite points).
 *
 * \code
 * pcl_decoration::BSplineSurfaceFitting<pcl::PointXYZ> fitting;
 * fitting.setInputCloud (cloud);
 * fitting.setAxis (axis);                       // from MedialAxisEstimation, or:
 * fitting.setLimbChart (chart);                 // LimbChart of the cloud around the axis
 * fitting.setDecorationMask (template_hits);    // optional
 * pcl_decoration::BSplineSurface base;
 * fitting.compute (base);                       // empty on bad input
 * const std::vector<float>& h = fitting.getHeights ();
 * double sigma = base.getNoiseLevel ();
 * \endcode
 */
template <typename PointT>
class BSplineSurfaceFitting : public Stage<BSplineSurfaceFitting<PointT>, pcl::PCLBase<PointT>>,
                              public ParameterSet<BSplineSurfaceParameters>,
                              public AxisInput
{
public:
  using Ptr = std::shared_ptr<BSplineSurfaceFitting<PointT>>;
  using ConstPtr = std::shared_ptr<const BSplineSurfaceFitting<PointT>>;
  using AxisCloud = pcl::PointCloud<AxisPoint>;
  using AxisCloudConstPtr = typename AxisCloud::ConstPtr;

  BSplineSurfaceFitting() = default;

  /** \brief Optional: input indices of known decoration, never used in the fit (default none). */
  void
  setDecorationMask(const pcl::IndicesConstPtr& mask)
  {
    mask_ = mask;
  }
  pcl::IndicesConstPtr
  getDecorationMask() const
  {
    return mask_;
  }

  /** \brief Fit the base surface. On bad input (no cloud or axis, too few usable points, a
   *  nonsensical parameter) PCL_ERROR, an empty \a surface and empty per-point results. */
  void compute(BSplineSurface& surface);

  /** \brief Per entry: height above the fitted surface (NaN for non-finite points). */
  const std::vector<float>&
  getHeights() const
  {
    return heights_;
  }
  /** \brief Input indices of the points the final fit used (not trimmed, not masked), ascending. */
  const pcl::Indices&
  getInliers() const
  {
    return inliers_;
  }
  /** \brief Reweighting rounds of the last compute (). */
  int
  getRoundCount() const
  {
    return rounds_;
  }

  static std::string
  getClassName()
  {
    return "BSplineSurfaceFitting";
  }

protected:
  PCL_DECORATION_STAGE_USING(Stage<BSplineSurfaceFitting<PointT>, pcl::PCLBase<PointT>>);

  pcl::IndicesConstPtr mask_;

  std::vector<float> heights_;
  pcl::Indices inliers_;
  int rounds_ = 0;
};
}  // namespace pcl_decoration

// The template bodies are in impl/bspline_surface_fitting.hpp, instantiated in
// src/bspline_surface_fitting.cpp for pcl::PointXYZ, PointXYZI, PointXYZRGB, PointNormal and
// PointXYZL; include the .hpp for other point types.
