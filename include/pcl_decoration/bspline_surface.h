#pragma once
/**
 * \file bspline_surface.h
 * \brief A limb's smooth base surface: the radius over the axis parameters (s, theta) as a
 *        tensor-product cubic B-spline, periodic in theta (paper §3.4 and §4, hole filling; docs/design.md §2, §6).
 */

#include <pcl_decoration/point_types.h>

#include <pcl/point_cloud.h>

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace pcl_decoration
{
/** \brief The base surface of a limb around its medial axis:
 *  P(s, theta) = C(s) + rho(s, theta) (cos theta N(s) + sin theta B(s)),
 *  with C, T, N, B the axis and its frame linearly interpolated by arc length s (continued
 *  straight along the end tangents beyond the ends, as RectangularSurfaceClassification does) and
 *  rho a uniform tensor-product cubic B-spline: open along s over [s_min, s_max] (clamped
 *  outside), periodic in theta with its angular knots evenly spaced over [0, 2 pi).
 *
 * A point's coordinates (s, theta, r) are those of RectangularSurfaceClassification: s the arc
 * length of its foot point on the axis (v_l), r its distance from the foot (v_d), theta its angle
 * in the interpolated (N, B) frame. Its height above the base is r - rho(s, theta).
 *
 * Fitted by BSplineSurfaceFitting; usable alone (a surface of given coefficients), e.g. to fill
 * holes with points on the background (paper §3.4).
 *
 * \code
 * pcl_decoration::BSplineSurface base;        // from BSplineSurfaceFitting::compute
 * const Eigen::Vector3d c = base.project (p); // (s, theta, r)
 * double h = c[2] - base.radius (c[0], c[1]); // height above the base
 * Eigen::Vector3d q = base.point (c[0], c[1]), n = base.normal (c[0], c[1]);
 * \endcode
 */
class BSplineSurface
{
public:
  using Ptr = std::shared_ptr<BSplineSurface>;
  using ConstPtr = std::shared_ptr<const BSplineSurface>;

  /** \brief The axis (at least two samples with finite positions, tangents and normals). Returns
   *  false (PCL_ERROR, surface untouched) otherwise. Clears the spline. */
  bool setAxis(const pcl::PointCloud<AxisPoint>& axis);
  /** \brief Number of axis samples (0: no axis). */
  std::size_t
  getAxisSize() const
  {
    return frames_.size();
  }

  /** \brief (s, theta, r) of \a p, theta in [0, 2 pi). \a nearest: index of the nearest axis sample
   *  if known (e.g. the classification's ring), -1 to search. NaN for a non-finite point or no axis. */
  Eigen::Vector3d project(const Eigen::Vector3d& p, int nearest = -1) const;
  /** \brief Index of the axis sample nearest to \a p. */
  int nearestSample(const Eigen::Vector3d& p) const;
  /** \brief Centre C(s) and frame (T, N, B) at arc length s (columns of \a frame). */
  Eigen::Vector3d centre(double s, Eigen::Matrix3d& frame) const;

  /** \brief Set the spline grid: \a intervals_s uniform intervals over [s_min, s_max] and
   *  \a intervals_theta periodic intervals (at least 3 each); coefficients reset to \a radius. */
  void setGrid(double s_min, double s_max, int intervals_s, int intervals_theta, double radius);
  int
  getIntervalsS() const
  {
    return intervals_s_;
  }
  int
  getIntervalsTheta() const
  {
    return intervals_theta_;
  }
  double
  getMinS() const
  {
    return s_min_;
  }
  double
  getMaxS() const
  {
    return s_max_;
  }
  /** \brief Control radii, (intervals_s + 3) x intervals_theta, index i_s * intervals_theta + i_theta. */
  const Eigen::VectorXd&
  getCoefficients() const
  {
    return coefficients_;
  }
  void setCoefficients(const Eigen::VectorXd& coefficients);
  /** \brief True when the surface has an axis and a spline. */
  bool
  empty() const
  {
    return frames_.empty() || coefficients_.size() == 0;
  }

  /** \brief The tensor-product factors of the basis at (s, theta): the four non-zero cubic basis
   *  values along s (\a along, for coefficient rows i_s .. i_s + 3) and around theta (\a around,
   *  columns i_theta .. i_theta + 3, periodic). Returns the cell i_s * intervals_theta + i_theta. */
  int basisFactors(double s, double theta, Eigen::Vector4d& along, Eigen::Vector4d& around) const;
  /** \brief The 16 non-zero basis functions at (s, theta): their coefficient indices and values. */
  void basis(double s, double theta, Eigen::Matrix<int, 16, 1>& index, Eigen::Matrix<double, 16, 1>& value) const;
  /** \brief Base radius rho(s, theta). */
  double radius(double s, double theta) const;
  /** \brief Point P(s, theta) of the base surface. */
  Eigen::Vector3d point(double s, double theta) const;
  /** \brief Outward unit normal of the base surface at (s, theta). */
  Eigen::Vector3d normal(double s, double theta) const;
  /** \brief Height of \a p above the base: r - rho(s, theta) of its coordinates (NaN if non-finite). */
  double height(const Eigen::Vector3d& p) const;

  /** \brief Robust noise level sigma of the points about the surface (set by the fitting). */
  double
  getNoiseLevel() const
  {
    return noise_level_;
  }
  void
  setNoiseLevel(double sigma)
  {
    noise_level_ = sigma;
  }
  /** \brief Typical radius R of the limb (median base radius; set by the fitting). */
  double
  getRadius() const
  {
    return radius_;
  }
  void
  setRadius(double radius)
  {
    radius_ = radius;
  }

private:
  struct Frame
  {
    Eigen::Vector3d c, t, n, b;
    double s = 0.;
  };
  /** \brief Foot of \a p on the axis next to sample \a i: arc length and segment (a, tau). */
  double footArcLength(const Eigen::Vector3d& p, std::size_t i) const;

  std::vector<Frame> frames_;
  Eigen::Matrix3Xd centres_;  ///< frames_[i].c as columns, for the nearest-sample search
  double s_min_ = 0., s_max_ = 1.;
  int intervals_s_ = 0, intervals_theta_ = 0;
  Eigen::VectorXd coefficients_;
  double noise_level_ = 0.;
  double radius_ = 0.;
};
}  // namespace pcl_decoration
