#pragma once
/**
 * \file synthetic_limb.h
 * \brief A generator of labelled, decorated synthetic limbs (docs/design.md §5): the project's embedded
 *        default data and the ground truth of its tests and benchmarks.
 */

#include <pcl_decoration/point_types.h>

#include <pcl/point_cloud.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief A raised band around the limb (a bracelet), in limb-radius units (see SyntheticLimbParameters).
 *  Across the limb axis its height is a trapezoid: 0 outside, a linear bevel of width \a bevel on
 *  each side, \a height on top. An ornament modulates the top: height * (1 + ornament_amplitude *
 *  cos(ornament_count * theta)). An angular gap of width \a gap (radians, 0 = closed band)
 *  centred at \a gap_center leaves the band open. */
struct BandDecoration
{
  double position = 0.5;           ///< centre along the limb, as a fraction of its length
  double width = 0.8;              ///< full width along the axis, bevels included (radius units)
  double height = 0.15;            ///< peak height above the base surface (radius units)
  double bevel = 0.15;             ///< width of each bevelled edge (radius units)
  double ornament_amplitude = 0.;  ///< relative modulation of the top, 0 = plain
  int ornament_count = 0;          ///< ornament repeats around the limb, 0..1000
  double gap = 0.;                 ///< angular width of an opening (radians)
  double gap_center = 0.;          ///< angle of the opening's centre (radians)
};

/** \brief A narrow strand (a chain or a cord) on the surface: one or more polylines in the
 *  limb's (s, theta) parameters, s as a fraction of the length, theta in radians. The first path
 *  is the strand itself, the others its branches. Its cross-section is a half ellipse of full
 *  width \a width and height \a height (radius units). */
struct StrandDecoration
{
  std::vector<std::vector<Eigen::Vector2d>> paths;
  double width = 0.25;
  double height = 0.12;
};

/** \brief A row of \a count beads (spherical domes of base radius \a bead_radius and height
 *  \a height, radius units) spaced evenly along a polyline in (s, theta) as for StrandDecoration. */
struct BeadRowDecoration
{
  std::vector<Eigen::Vector2d> path;
  int count = 8;  ///< beads, 1..1e5 (bead_radius at most 100)
  double bead_radius = 0.15;
  double height = 0.12;
};

/** \brief A hole in the scan: a disc of radius \a radius (radius units) on the surface around (s, theta). */
struct ScanHole
{
  double position = 0.5;  ///< s, fraction of the length
  double angle = 0.;      ///< theta, radians
  double radius = 0.3;
};

/** \brief A side branch of the limb (a fork, a Y): a straight tube whose centreline leaves the main
 *  centreline at \a position and runs for \a length at \a angle to the main tangent there, towards
 *  the main chart's angle \a azimuth. The surface is the union of the two tubes:
 *  neither tube has points inside the other, and their crotch is the plain intersection curve.
 *  The branch has its own chart (s from its start on the main centreline, as a fraction of
 *  \a length; theta around it, theta = 0 facing the main limb's continuation, i.e. the crotch
 *  side) and its own decorations in it; their labels continue the main limb's numbering. Lengths
 *  in R units (the main limb's mean radius). */
struct BranchParameters
{
  double position = 0.5;             ///< where the axes meet, fraction of the main centreline's length
  double angle = 0.785398163397448;  ///< between the branch and the main tangent (radians, 45 degrees; 10-90 degrees)
  double azimuth = 0.;               ///< direction around the main limb, the main chart's theta (radians)
  double length = 5.;                ///< centreline from the main axis to the branch's open end (R units)
  std::vector<double> radius_profile{0.7};  ///< radius relative to R at even stations, as the main limb's
  std::vector<BandDecoration> bands;        ///< positions in the branch's chart
  std::vector<StrandDecoration> strands;
  std::vector<BeadRowDecoration> bead_rows;
};

/** \brief Every parameter of a synthetic limb. Lengths are in units of the limb's mean radius R
 *  (so a preset keeps its shape at any size) unless they say otherwise; \a radius gives R in
 *  centimetres and \a units the unit of the output coordinates. */
struct SyntheticLimbParameters
{
  // Shape of the limb.
  double radius = 4.0;  ///< mean radius R, in centimetres (0, 1e6]
  double length = 8.0;  ///< length of the centreline, radius units (0, 1000]
  std::vector<double> radius_profile{
      1.0};                    ///< relative radius at evenly spaced stations along the limb, smoothly interpolated
  double bend = 0.0;           ///< total turning angle of the centreline (radians), a circular arc
  double ellipse_ratio = 1.0;  ///< minor / major semi-axis of the cross-section

  // Decorations; each one is a ground-truth part with its own label, in this order.
  std::vector<BandDecoration> bands;
  std::vector<StrandDecoration> strands;
  std::vector<BeadRowDecoration> bead_rows;
  /** \brief Side branches (forks), labelled after the main limb's decorations, branch by branch.
   *  Branches must not meet each other. The scan's density drop and second pass act in each
   *  branch's own chart; holes are on the main limb only. */
  std::vector<BranchParameters> branches;

  // The scan.
  std::size_t point_count = 90000;  ///< points on the surface (strays come on top)
  double noise = 0.01;              ///< Gaussian noise, standard deviation in radius units
  double density_variation = 0.0;   ///< 0 = uniform; a one-sided density drop to (1 - this) on the side theta = pi
  double overlap_fraction =
      0.0;  ///< fraction of the surface scanned twice by a second pass (the sector around theta = pi/2)...
  double overlap_offset = 0.005;  ///< ...that is offset along the normal by this much (radius units)
  std::vector<ScanHole> holes;
  double stray_fraction = 0.0;  ///< stray points, as a fraction of point_count, label 0
  std::string units = "cm";     ///< "m", "cm" or "mm"
  std::uint32_t seed = 1;

  /** \brief Named presets: "arm" (a bent arm with an ornamented bracelet and a branched cord near
   *  the shoulder, like the paper's scan), "thin_bands", "beads", "elliptic" (an elliptic, unevenly
   *  scanned limb), "plain" (a tube with no decoration), "fork" (a Y: an 8 R limb with a 5 R
   *  branch of radius 0.7 R leaving at 45 degrees, a band on each, a cord and a bead row near the
   *  junction). Throws std::invalid_argument otherwise. */
  static SyntheticLimbParameters preset(const std::string& name);
  static std::vector<std::string> presetNames();
};

/** \brief The nearest point of the true noiseless surface to a query point. */
struct SurfaceSample
{
  Eigen::Vector3d point;    ///< on the surface, output units
  double s = 0.;            ///< arc length along the centreline, output units
  double theta = 0.;        ///< angle around the centreline, radians
  std::uint32_t label = 0;  ///< ground-truth label there
  double distance = 0.;     ///< from the query point, output units
  std::size_t tube = 0;     ///< whose chart (s, theta) is in: 0 the main limb, k branch k
};

/** \brief Generates a decorated limb (docs/design.md §5) with ground truth: the labelled test data of the
 *  pipeline, modelled on the paper's scan (§4: an arm with a bracelet and a shoulder decoration,
 *  90k points), and the labelling floor that docs/design.md §2 reports beside every error ratio (§3.4).
 *
 * The surface is a tube around a centreline C(s) (a circular arc of total turning \a bend) with
 * frame N(s), B(s): P(s, theta) = C(s) + rho(s, theta) (cos theta N + sin theta B), where rho is
 * the base radius (radius profile times the ellipse's polar radius) plus the height of the
 * decorations. Points are uniform by surface area, side walls of the decorations included.
 * Label k >= 1 marks decoration k (bands, then strands, then bead rows) where it stands above half
 * its own local peak height; everything else, strays included, is label 0.
 *
 * Conventions and modelling choices:
 * - C(0) is the origin, the limb starts along +z and bends towards +x; N(0) = +x points to the
 *   centre of the bend (theta = 0 is the inside of the bend), B = N x T = -y. The ellipse's major
 *   axis lies along N. s is arc length (output units in the API, fractions in the parameters).
 * - Each decoration is amplitude(s, theta) * shape(s, theta), shape in [0, 1]; they combine by the
 *   maximum height and the highest one owns the label where its shape exceeds 1/2. Distances on
 *   the surface are measured in the chart (s, theta * base radius).
 * - A vertical wall has no finite area element in (s, theta): bevels narrower than 0.01 R are
 *   widened to 0.01 R, a strand's half ellipse continues along its tangent lines from 97 % of its
 *   half width (so it is 3 % wider at its foot), and beads are at most 0.9 bead radius high.
 * - Sampling: rejection sampling on a grid of cells of about min(feature, 0.025 R), with cell
 *   bounds from the area element at the nodes and, near decorations, from their maximum slopes.
 * - Noise is isotropic Gaussian in 3D. The second scan pass covers the sector of angular width
 *   2 pi overlap_fraction centred on theta = pi/2 (that sector gets twice the density; half of its
 *   points lie overlap_offset out along the normal). Density variation multiplies the density by
 *   1 - density_variation (1 - cos theta) / 2. Holes are discs in the surface chart. Stray points
 *   lie 0.1 to 0.6 R out along the normal of a random surface spot, and are shuffled in.
 * - Branches (BranchParameters): each is a straight tube of its own (s, theta) chart, placed at its
 *   fork; the cloud is area-uniform on the union of the tubes (a tube's points inside another
 *   tube are rejected), labels and half-peak rule per tube. centreline() is the main limb's, whose
 *   axis continues straight through the junction; branchCentreline() gives a branch's, from its
 *   start on the main axis (inside the main tube) to its end. The (s, theta) of the point
 *   queries below are in the chart of tube 0 (the main limb) unless a tube is named.
 * - Deterministic: the same parameters give the same cloud on every platform and thread count
 *   (std::mt19937 with std::seed_seq per block of 4096 points, own uniform/normal deviates; only
 *   libm's log/sin/cos may differ in the last bit between platforms). Coordinates are computed in
 *   radius units and scaled once, so "mm" is exactly 10 x "cm" up to float rounding.
 * - nearestSurfacePoint on a fork: the nearest foot of every tube that is not inside another
 *   tube, or, where none is nearer than the nearest dense sample (in the crotch, whose nearest point
 *   is on the intersection curve), that sample itself (up to about 0.01 R off).
 * - nearestSurfacePoint: damped Gauss-Newton on (s, theta) from the cylindrical projection and,
 *   unless that foot is already nearer, from the nearest point of a dense noiseless sample
 *   (kd-tree, spacing 0.02 R, built on first use); near decorations a ring of probes around the
 *   foot leaves the wrong side of a concave corner. Checked against a brute-force 4.3M-point
 *   sample at 3 % noise: about 0.1 % of queries end up to 0.002 R farther than the true nearest
 *   point (at decoration edges). Returns a NaN point and distance for a non-finite query.
 *
 * \code
 * pcl_decoration::SyntheticLimb limb (pcl_decoration::SyntheticLimbParameters::preset ("arm"));
 * pcl::PointCloud<pcl::PointXYZL> cloud;
 * limb.generate (cloud);                       // labelled points
 * pcl::PointCloud<pcl_decoration::AxisPoint> axis;
 * limb.centreline (axis);                      // true centreline with radius and frames
 * double floor = limb.labellingFloor (cloud);  // best error ratio any method can expect
 * \endcode
 */
class SyntheticLimb
{
public:
  using Ptr = std::shared_ptr<SyntheticLimb>;
  using ConstPtr = std::shared_ptr<const SyntheticLimb>;
  /** \brief Throws std::invalid_argument naming the problem on a nonsensical parameter (a
   *  non-positive length, radius or point count, an unknown unit, a bend so sharp that the tube
   *  folds over itself, ...). Copies share their (immutable) caches. */
  explicit SyntheticLimb(const SyntheticLimbParameters& parameters);

  const SyntheticLimbParameters&
  getParameters() const
  {
    return parameters_;
  }

  /** \brief Scale from radius units to output units (R in cm times the unit conversion). */
  double unitScale() const;
  /** \brief Mean radius R in output units. */
  double
  meanRadius() const
  {
    return unitScale();
  }
  /** \brief Centreline length in output units. */
  double centrelineLength() const;
  /** \brief Number of ground-truth decoration parts (labels 1..partCount()). */
  std::size_t partCount() const;

  /** \brief Sample the labelled cloud (deterministic for a seed). */
  void generate(pcl::PointCloud<pcl::PointXYZL>& cloud) const;

  /** \brief The true centreline, sampled every \a step (output units; <= 0 or not finite: R / 10;
   *  at least length / 10^6, so at most 10^6 + 2 samples), with its frames and base radius (mean of
   *  the cross-section's polar radius). */
  void centreline(pcl::PointCloud<AxisPoint>& axis, double step = 0.) const;

  /** \brief Number of side branches (tubes 1..branchCount(); tube 0 is the main limb). */
  std::size_t branchCount() const;
  /** \brief The true centreline of branch \a branch (1..branchCount()) as centreline() gives the
   *  main limb's: from its start on the main centreline to its end, arc_length from that start.
   *  Empty for a branch that does not exist. */
  void branchCentreline(std::size_t branch, pcl::PointCloud<AxisPoint>& axis, double step = 0.) const;

  /** \brief Point of the true surface (decorations included) at (s, theta) of \a tube's chart, s in
   *  output units (a tube that does not exist: the main limb). On a fork the point may lie inside
   *  another tube (not on the union). */
  Eigen::Vector3d surfacePoint(double s, double theta, std::size_t tube = 0) const;
  /** \brief Point of the true background surface (no decoration) at (s, theta). */
  Eigen::Vector3d backgroundPoint(double s, double theta, std::size_t tube = 0) const;
  /** \brief Height of the decorations above the background at (s, theta), output units. */
  double decorationHeight(double s, double theta, std::size_t tube = 0) const;
  /** \brief Ground-truth label at (s, theta). */
  std::uint32_t labelAt(double s, double theta, std::size_t tube = 0) const;
  /** \brief Whether \a p (output units) lies strictly inside a tube other than \a tube (of the
   *  decorated or the background surface): such points of \a tube are not on the union. */
  bool insideOtherTube(const Eigen::Vector3d& p, std::size_t tube, bool decorated = true) const;

  /** \brief Nearest point of the true noiseless surface (decorations included) to \a p. */
  SurfaceSample nearestSurfacePoint(const Eigen::Vector3d& p) const;
  /** \brief Distance from \a p to the true background surface (the limb without decorations; on a
   *  fork the union of the background tubes). */
  double distanceToBackground(const Eigen::Vector3d& p) const;

  /** \brief The labelling floor of a cloud made by generate(): the error ratio (U_N + O_N) / N of
   *  labelling every point with the label of its nearest true-surface point. */
  double labellingFloor(const pcl::PointCloud<pcl::PointXYZL>& cloud) const;

  /** \brief Analytic (numerically integrated) area of the surface where the label is k, and of
   *  the whole surface, output units squared; the label fractions of generate() match their ratio. */
  double labelArea(std::uint32_t k) const;
  double totalArea() const;

private:
  /** \brief The surface in radius units, its sampling grid, dense sample and search tree
   *  (impl/synthetic_limb_model.h), built on first use and shared between copies. */
  struct Model;
  SyntheticLimbParameters parameters_;
  std::shared_ptr<const Model> model_;
};
}  // namespace pcl_decoration
