#pragma once
/**
 * \file detail/synthetic_limb_surface.h
 * \brief Private to the synthetic-limb generator (synthetic_limb.h): the analytic surface of a
 *        decorated limb in radius units, and a platform-independent random number source.
 */

#include "limb_decoration_shapes.h"
#include <pcl_decoration/synthetic_limb.h>

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

namespace pcl_decoration
{
namespace detail
{
/** \brief Uniform and normal deviates computed from std::mt19937's output, which the C++
 *  standard fixes bit for bit (std::uniform_real_distribution and std::normal_distribution are
 *  implementation-defined, so they would make a seed mean different clouds on different
 *  platforms). */
class LimbRandom
{
public:
  /** \brief A stream for (seed, stream): std::seed_seq's algorithm is fixed by the standard. */
  LimbRandom(std::uint32_t seed, std::uint32_t stream);
  /** \brief Uniform in [0, 1), 53 random bits. */
  double uniform();
  /** \brief Standard normal (Box-Muller). */
  double normal();

private:
  std::mt19937 engine_;
  bool has_spare_ = false;
  double spare_ = 0.;
};

/** \brief The frame of the centreline at arc length s: position C, tangent T, normal N (towards
 *  the centre of the bend, or a fixed direction when straight) and binormal B = N x T. */
struct LimbFrame
{
  Eigen::Vector3d C, T, N, B;
};

/** \brief What the surface is at one (s, theta): radial distance rho from the centreline,
 *  decoration height above the base, and the ground-truth label. */
struct LimbSurfaceValue
{
  double rho = 0.;
  double height = 0.;
  std::uint32_t label = 0;
};

/** \brief Position and partial derivatives of the surface P(s, theta). */
struct LimbSurfaceJet
{
  Eigen::Vector3d P, Ps, Pt;
};

/** \brief Where a tube sits: its local frame (a centreline from the origin along +z, N(0) = +x)
 *  is moved by \a rotation then \a origin, and its labels are offset by \a label_offset. The main
 *  limb is unplaced (identity, offset 0, computed without the transform); a branch is placed at
 *  its fork (branchPlacement). */
struct LimbPlacement
{
  bool placed = false;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  std::uint32_t label_offset = 0;
};

/** \brief The decorated limb of SyntheticLimbParameters in radius units (R = 1): the tube
 *  P(s, theta) = C(s) + rho(s, theta) (cos theta N(s) + sin theta B(s)), rho = r(s) e(theta) + h,
 *  with r the smoothly interpolated radius profile, e the polar radius of the elliptic section
 *  (major axis along N) and h the maximum of the decorations' heights amplitude * shape. */
class LimbSurface
{
public:
  /** \brief Throws std::invalid_argument on nonsensical parameters. */
  explicit LimbSurface(const SyntheticLimbParameters& parameters, const LimbPlacement& placement = LimbPlacement());

  double
  length() const
  {
    return length_;
  }
  std::size_t
  partCount() const
  {
    return part_count_;
  }
  /** \brief Largest base radius, for grid sizing. */
  double
  maxBaseRadius() const
  {
    return max_base_radius_;
  }
  /** \brief Smallest feature (bevel, strand or bead size) the sampling grid must resolve. */
  double
  smallestFeature() const
  {
    return smallest_feature_;
  }
  /** \brief Bound of rho: largest base radius plus the highest decoration. */
  double
  maxRho() const
  {
    return max_rho_;
  }
  /** \brief Smallest base radius of the section at s. */
  double
  minSectionRadius(double s) const
  {
    return profileRadius(s) * semi_minor_;
  }

  LimbFrame frame(double s) const;
  /** \brief r(s): the radius profile. */
  double profileRadius(double s) const;
  /** \brief r(s) times the mean polar radius of the section. */
  double
  meanSectionRadius(double s) const
  {
    return profileRadius(s) * mean_ellipse_radius_;
  }
  double
  baseRadius(double s, double theta) const
  {
    return profileRadius(s) * ellipseRadius(theta);
  }
  /** \brief The decorated surface's value at (s, theta) (theta any real). */
  LimbSurfaceValue value(double s, double theta) const;
  /** \brief rho of the decorated (or background-only) surface. */
  double rho(double s, double theta, bool decorated) const;
  Eigen::Vector3d point(double s, double theta, bool decorated) const;
  /** \brief P, dP/ds, dP/dtheta (rho's derivatives by central differences). */
  LimbSurfaceJet jet(double s, double theta, bool decorated) const;
  /** \brief Area element |dP/ds x dP/dtheta| of the decorated surface; the surface's value
   *  there goes to \a at when given. */
  double areaElement(double s, double theta, LimbSurfaceValue* at = nullptr) const;
  /** \brief An upper bound of the area element near decorations: the largest bound of the
   *  decorations whose support comes within \a margin (radius units on the surface) of
   *  (s, theta), from their maximum slopes; 0 where no decoration is that near. Sampling needs
   *  it because the steep flanks of strands and beads are narrower than a grid cell. */
  double areaElementBound(double s, double theta, double margin) const;
  /** \brief The point of the decorated surface whose value at (s, theta) is \a v. */
  Eigen::Vector3d point(double s, double theta, const LimbSurfaceValue& v) const;
  /** \brief Outward unit normal of the decorated surface. */
  Eigen::Vector3d normal(double s, double theta) const;

  /** \brief (s, theta) of p's projection on the centreline and its angle around it. */
  Eigen::Vector2d cylindricalCoordinates(const Eigen::Vector3d& p) const;
  /** \brief Whether p lies strictly inside the tube: its cross-section plane cuts the
   *  centreline within (0, length) and p is nearer the centreline than rho there. */
  bool contains(const Eigen::Vector3d& p, bool decorated) const;
  /** \brief Damped Gauss-Newton on (s, theta) from \a start towards the foot of p on the
   *  surface; returns the refined (s, theta), theta in [0, 2 pi). */
  Eigen::Vector2d refineFoot(const Eigen::Vector3d& p, const Eigen::Vector2d& start, bool decorated) const;
  /** \brief refineFoot on the decorated surface, then, near decorations, a ring of probes around
   *  the foot (at 1/2, 1 and 3/2 of its distance) to leave the wrong side of a concave corner
   *  (a decoration's foot meeting the background has two local minima); a few rounds. */
  Eigen::Vector2d decoratedFoot(const Eigen::Vector3d& p, const Eigen::Vector2d& start) const;

private:
  double ellipseRadius(double theta) const;
  /** \brief Arc length of the cross-section plane through p (not clamped to the limb). */
  double axialParameter(const Eigen::Vector3d& p) const;
  /** \brief sqrt(a^2 (rho^2 + rho_theta^2) + rho^2 rho_s^2) at the largest rho, a and slopes. */
  double areaBound(double slope_s, double slope_theta) const;

  double length_;
  double curvature_;
  std::vector<double> profile_;
  double semi_major_, semi_minor_;
  double mean_ellipse_radius_;
  double max_base_radius_;
  double min_base_radius_;
  double max_rho_;           ///< largest base radius plus decoration height
  double base_slope_s_;      ///< bound of |d base / ds|
  double base_slope_theta_;  ///< bound of |d base / d theta|
  double smallest_feature_;
  DecorationShapes decorations_;  ///< bands, strands, bead rows (detail/limb_decoration_shapes.h)
  std::size_t part_count_;
  LimbPlacement placement_;
};

/** \brief The parameters of \a branch's own tube: the main limb's scan (noise, density drop,
 *  second pass, seed, units) on a straight, circular tube with the branch's length, radius and
 *  decorations, no holes and no branches. */
SyntheticLimbParameters branchTubeParameters(const SyntheticLimbParameters& main, const BranchParameters& branch);
/** \brief Where \a branch's tube sits on \a main (unplaced): it starts on the main centreline at
 *  its position, heads at its angle to the main tangent towards its azimuth, and its theta = 0
 *  faces the main tangent (the crotch). Throws std::invalid_argument naming the problem when the
 *  branch is nonsense or could not be a clean fork (thicker than the main limb there, not leaving
 *  it, or its junction running off the main limb's ends). */
LimbPlacement branchPlacement(const LimbSurface& main, const BranchParameters& branch, const LimbSurface& tube,
                              std::uint32_t label_offset);

}  // namespace detail
}  // namespace pcl_decoration
