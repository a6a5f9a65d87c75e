#pragma once
/**
 * \file detail/limb_decoration_shapes.h
 * \brief Private to the generators of labelled limbs (synthetic_limb.h, limb_graft.h): the
 *        decorations of SyntheticLimbParameters compiled to a limb's chart (s, theta), their
 *        height profiles and the labelling rule, shared so that every generator draws the same
 *        bands, strands and beads and labels them alike.
 *
 * The chart: s is arc length along the limb in radius units over [0, length], theta the angle
 * around it (radians), m the metric factor around the limb (the local radius, radius units), so a
 * distance on the surface is measured in (s, theta m).
 */

#include <pcl_decoration/synthetic_limb.h>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pcl_decoration
{
namespace detail
{
/** \brief Bevels narrower than this (radius units) are widened: a vertical wall has no finite
 *  area element in (s, theta), so it could not be sampled by area. */
constexpr double kMinimumBevel = 0.01;
/** \brief A strand's half-ellipse section is continued by its tangent lines from this fraction of
 *  the half width on (its flanks end 3 % further out, with a finite slope, for the same reason). */
constexpr double kStrandTangentFoot = 0.97;
/** \brief Beads are spherical caps no higher than this fraction of their base radius (finite slope). */
constexpr double kMaximumBeadAspect = 0.9;

/** \brief A band in the chart: a trapezoid across s, an ornament around theta, an optional gap. */
struct BandShape
{
  double centre, half_width, bevel, height, ornament_amplitude, gap_half, gap_centre;
  int ornament_count;
  double area_bound = 0.;  ///< bound of the area element where the band stands (set by the sampler)
};

/** \brief A short straight piece of a strand's centre polyline, (s, theta), with culling bounds. */
struct ChartSegment
{
  Eigen::Vector2d a, b;           // (s, theta), s in radius units
  double s_min, s_max;            // for culling, half width included
  double theta_mid, theta_reach;  // for culling: |theta - theta_mid| beyond theta_reach is too far
};

/** \brief A strand in the chart: its polylines cut into segments, a half-ellipse section. */
struct StrandShape
{
  std::vector<ChartSegment> segments;
  double half_width, reach, height, s_min, s_max;
  double min_metric;  ///< smallest metric factor m anywhere on the limb (angular culling)
  double area_bound = 0.;
};

/** \brief A bead row in the chart: the bead centres and the spherical cap of every bead. */
struct BeadRowShape
{
  std::vector<Eigen::Vector2d> centres;
  double bead_radius, height, sphere_radius, s_min, s_max;
  double area_bound = 0.;
};

/** \brief Height and label of the decorations at one chart position. */
struct DecorationValue
{
  double height = 0.;       ///< of the highest decoration, radius units
  std::uint32_t label = 0;  ///< 1 + its index (bands, strands, bead rows) where its shape exceeds 1/2, else 0
};

/** \brief The decorations of a limb: bands, then strands, then bead rows (labels in this order). */
struct DecorationShapes
{
  std::vector<BandShape> bands;
  std::vector<StrandShape> strands;
  std::vector<BeadRowShape> bead_rows;

  std::size_t
  size() const
  {
    return bands.size() + strands.size() + bead_rows.size();
  }
  /** \brief Each decoration is amplitude(s, theta) * shape(s, theta), shape in [0, 1]: the highest
   *  one makes the surface and owns the label where its shape exceeds one half (above half its
   *  own local peak height). */
  DecorationValue evaluate(double s, double theta, double m) const;
};

/** \brief Compile and check a decoration for a limb \a length radius units long (positions are
 *  fractions of it). Throws std::invalid_argument "<who>: <problem>" on nonsense. */
BandShape makeBandShape(const BandDecoration& band, double length, const std::string& who);
/** \brief \a min_metric: the smallest metric factor m on the limb (positive). */
StrandShape makeStrandShape(const StrandDecoration& strand, double length, double min_metric, const std::string& who);
/** \brief Bead centres evenly spaced by surface arc length along the path, theta measured with
 *  the metric factor \a metric (s) (the mean radius of the section at s). */
BeadRowShape makeBeadRowShape(const BeadRowDecoration& row, double length, const std::function<double(double)>& metric,
                              const std::string& who);

/** \brief The band's amplitude at theta (its height times the ornament's modulation). */
double bandAmplitude(const BandShape& band, double theta);
/** \brief Shapes in [0, 1], 0 where the decoration is absent. */
double bandShape(const BandShape& band, double s, double theta, double m);
double strandShape(const StrandShape& strand, double s, double theta, double m);
double beadShape(const BeadRowShape& row, double s, double theta, double m);
/** \brief Distance (on the surface, metric factor m around) to the strand's centre polyline, only
 *  looked for within \a extra beyond its reach; +inf when farther. */
double strandDistance(const StrandShape& strand, double s, double theta, double m, double extra);
/** \brief Distance to the nearest bead centre, looked for within bead radius + \a extra. */
double beadDistance(const BeadRowShape& row, double s, double theta, double m, double extra);

/** \brief theta wrapped to [-pi, pi). */
double wrapAngle(double theta);
}  // namespace detail
}  // namespace pcl_decoration
