#pragma once
/**
 * \file limb_graft.h
 * \brief Labelled ground truth on real geometry: known decorations grafted onto a bare limb mesh
 *        (docs/design.md §5, §6 "Real scans").
 */

#include <pcl_decoration/io.h>
#include <pcl_decoration/point_types.h>
#include <pcl_decoration/synthetic_limb.h>

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

namespace pcl_decoration
{
/** \brief Every parameter of a graft. The decorations are those of SyntheticLimbParameters, placed
 *  in the limb's chart: s as a fraction of the decorated span (the axis' extent less \a end_margin
 *  at each end), theta in radians around the axis (0 along the axis' normal N); widths, bevels and
 *  bead radii in units of the mean radius R, heights in units of the local radius R(s). */
struct LimbGraftParameters
{
  std::vector<BandDecoration> bands;
  std::vector<StrandDecoration> strands;
  std::vector<BeadRowDecoration> bead_rows;

  std::size_t point_count = 100000;  ///< output points, [1, 1e8]
  double noise = 0.005;              ///< Gaussian noise, standard deviation in units of R, [0, 1]
  double end_margin = 1.0;           ///< bare length at each end of the axis' extent, units of R, [0, 100]
  std::size_t dense_factor = 8;      ///< noiseless points per output point behind the labelling floor, [1, 100]
  /** \brief Points sampled from the mesh (by area, with a fixed seed) for its chart, the medial axis;
   *  four times as many probe the largest area stretch. Fewer build the chart faster and coarser,
   *  [1000, 1e7]. */
  std::size_t chart_samples = 50000;
  std::uint32_t seed = 1;

  /** \brief The default decoration set: a plain band, a helical cord, a ring of 12 beads and an
   *  open, ornamented band, in this order along the span (labels 1, 3, 4, 2). */
  static LimbGraftParameters standard();
  /** \brief No decoration: the bare limb, every label 0. */
  static LimbGraftParameters plain();
};

/** \brief Grafts known decorations onto a bare real limb (a triangle mesh) and samples it as a
 *  labelled scan: ground truth on real anatomy (elbows, wrists, feet, cut ends), where the
 *  synthetic tubes of SyntheticLimb have none.
 *
 * The chart: the mesh is sampled by area (a fixed seed), MedialAxisEstimation gives its axis (its
 * default, stage 1) and BSplineSurface::project each point's (s, theta, r) around it, the same
 * coordinates the pipeline uses; R(s) is the axis' radius interpolated by arc length, R its mean.
 * The decorations (SyntheticLimb's bands, strands and bead rows, with the same height profiles and
 * the same rule: the highest decoration owns the label where its shape exceeds 1/2) are laid in
 * (s, theta) over the span that keeps \a end_margin bare at each end, with the metric factor
 * R(s) / R around the limb.
 *
 * Each surface point p of the mesh, with its normal n (vertex normals interpolated, turned away
 * from the axis; corners at one position share one normal, so a mesh whose faces have their own
 * corners grafts as its welded version), moves to p + h n, h the decorations' height there. The displaced surface keeps a
 * uniform density: candidates drawn by area on the mesh are accepted with probability
 * proportional to the area stretch of the displacement, (1 + h / r) sqrt(1 + |grad h|^2) (a tube
 * of radius r locally; grad h by central differences in the chart, on the surface's metric),
 * bounded by the largest stretch found on a probe sample. Gaussian noise (isotropic, \a noise R)
 * comes after the labelling. The labelling floor labels each noisy point with the label of its
 * nearest point of a dense noiseless sample (dense_factor times the points, drawn apart from the
 * output's) and returns the error ratio (U_N + O_N) / N of that against the truth.
 *
 * Deterministic: the same mesh and parameters give the same cloud whatever the thread count
 * (every pool of candidates comes from its own seed; the chart's sample from a fixed one).
 *
 * \code
 * pcl::PolygonMesh mesh;  std::string error;
 * pcl_decoration::loadInputMesh ("dancinggirl_arm.ply", mesh, error);
 * pcl_decoration::LimbGraft graft (mesh, pcl_decoration::LimbGraftParameters::standard ());
 * pcl::PointCloud<pcl::PointXYZL> cloud;
 * graft.generate (cloud);                       // labelled points, 0 the limb, 1..4 the parts
 * double floor = graft.labellingFloor (cloud);  // best error ratio any method can expect
 * \endcode
 */
class LimbGraft
{
public:
  using Ptr = std::shared_ptr<LimbGraft>;
  using ConstPtr = std::shared_ptr<const LimbGraft>;
  /** \brief Builds the chart. Throws std::invalid_argument naming the problem on a nonsensical
   *  parameter, a mesh with no usable triangle, or one that is not a limb (no medial axis, an axis
   *  too short for the margins, a non-positive radius). */
  LimbGraft(const pcl::PolygonMesh& mesh, const LimbGraftParameters& parameters);

  const LimbGraftParameters&
  getParameters() const
  {
    return parameters_;
  }
  /** \brief The limb's medial axis (MedialAxisEstimation's principal branch). */
  const pcl::PointCloud<AxisPoint>& axis() const;
  /** \brief Mean radius R of the limb (the mean of the axis' radii), output units. */
  double meanRadius() const;
  /** \brief Arc length along the axis where the decorated span starts and ends, output units. */
  Eigen::Vector2d decoratedSpan() const;
  /** \brief Number of ground-truth decoration parts (labels 1..partCount()). */
  std::size_t partCount() const;
  /** \brief The largest area stretch of the displacement on the probe sample (1: no decoration). */
  double maximumStretch() const;

  /** \brief Sample the labelled, noisy cloud (deterministic for a seed). */
  void generate(pcl::PointCloud<pcl::PointXYZL>& cloud) const;
  /** \brief The labelling floor of a cloud made by generate(): the error ratio (U_N + O_N) / N of
   *  labelling every point with the label of its nearest noiseless surface point. */
  double labellingFloor(const pcl::PointCloud<pcl::PointXYZL>& cloud) const;

private:
  struct Model;
  LimbGraftParameters parameters_;
  std::shared_ptr<const Model> model_;
};
}  // namespace pcl_decoration
