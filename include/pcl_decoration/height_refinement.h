#pragma once
/**
 * \file height_refinement.h
 * \brief Decoration labels by height above a limb's robust base surface (beyond the paper; docs/design.md §1,
 *        §6): blobs of raised points, each labelled where it stands above half its local peak height.
 */

#include <pcl_decoration/bspline_surface.h>
#include <pcl_decoration/impl/huge_page_allocator.h>
#include <pcl_decoration/parameter_table.h>
#include <pcl_decoration/stage.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief All parameters of HeightRefinement. Zero lengths mean: derive from the base surface
 *  (its radius R and noise level sigma). */
struct HeightRefinementParameters
{
  int smoothing_neighbours =
      24;                    ///< k_s: neighbours (the point included) averaged to find blobs and fitted for the label
  int label_neighbours = 8;  ///< k_l: neighbours averaged for the label, and the stray test's neighbour
  /** \brief Smallest reach of the smoothing: where the (k_s - 1)-th neighbours lie closer than this
   *  over sqrt 3 (the median distance; a dense scan), the blobs, their peaks and rims are found on a
   *  sample (a point per chart cell) that reaches
   *  it, and every point is labelled by its own height against its nearest sample point's
   *  thresholds (docs/design.md §6.7); 0: 0.05 R. */
  double smoothing_reach = 0.;
  double blob_threshold = 0.;  ///< smoothed height of blob points; 0: max(4 sigma / sqrt(k_s), 0.012 R)
  double min_blob_area = 0.;   ///< smallest blob area; 0: 0.01 R^2 (seeded blobs: no minimum)
  double min_peak = 0.;        ///< smallest blob peak; 0: max(3 sigma, 0.02 R)
  double peak_radius = 0.;  ///< reach of the local peak (strip length); 0: 0.3 R; used within [1e-3 R, length + girth]
  double peak_percentile = 0.95;  ///< percentile of the smoothed heights that is a (local) peak
  double peak_fraction = 0.5;     ///< a point is decoration above this fraction of its local peak
  double stray_factor = 4.;       ///< strays: k_l-th neighbour farther than this times the median
  /** \brief Weight of the height in the neighbour search, in [0, 1]: each point is looked up at its
   *  foot on the base raised by this fraction of its height (1: at the point, the 3D nearest).
   *  0: min(1, a / (2 sigma)), a the mean spacing of the points on the base (detail::defaultHeightWeight). */
  double height_weight = 0.;
  /** \brief Tell body from decoration (on by default): a labelled part (its points connected
   *  through their k_s neighbourhoods) is smooth anatomy, a scan's crease or a limb's end, not
   *  decoration, and loses its labels, when its rim (its points with an unlabelled neighbour) rises
   *  over more than max_rim_rise, is flatter than min_rim_slope (a third of it for a part standing
   *  proud_height or more), when its rim is flatter than min_rim_slope and rises over more than
   *  max_soft_rim_rise, when it stands higher than max_part_height, or when it reaches into the
   *  end_zone of either end of the limb with half of it within five end zones of that end (a part
   *  standing proud_height or more is judged together with a decoration part one unlabelled point
   *  away, and kept where the two pass: the halves of a band a gap of one point parts); and the
   *  regions wider than max_part_width of a part whose rim is no sharp step lose theirs (the pieces
   *  left are judged again); before the parts are judged, tall smooth humps (min_hump_plateau)
   *  lose their labels; after them, the pieces of a part cut at its steps that stand higher than
   *  max_part_height (a foot's ball that a band joined), with the parts bordering them over a third
   *  of their rim, then the whole parts that are tall smooth humps (min_hump_plateau), and last the
   *  pieces of a part cut where its slope exceeds 0.35 whose rim is as soft as that of a part of
   *  their height that is body (a swelling of the body that a cord crosses; not a sliver, mostly
   *  rim, and not a piece that holds its part together). */
  bool body_filter = true;
  /** \brief Longest rim rise: the median over the rim points of twice the smoothed height over its
   *  slope, the length over which the flank climbs from the body to the peak (a bevel or a cord's
   *  side is a step: 0.2-0.26 R on the presets, smoothing included; a hand, a knee, a calf rise over
   *  0.45-0.8 R); 0: 0.45 R. */
  double max_rim_rise = 0.;
  /** \brief Flattest rim of a low part: the median slope of the smoothed height at its rim points
   *  (dimensionless; the presets' decorations 0.34-0.77, facet creases and muscles of bare real
   *  limbs 0.06-0.17). */
  double min_rim_slope = 0.3;
  double proud_height = 0.;     ///< a part this high needs only a third of min_rim_slope; 0: 0.1 R
  double max_part_height = 0.;  ///< a part higher than this (95th percentile) is R-sized anatomy; 0: 0.4 R
  double end_zone = 0.;         ///< the ends of the limb along s; 0: 0.3 R
  /** \brief Widest decoration with a soft rim: where a part whose rim rises over more than 0.6
   *  max_rim_rise (no sharp step) is wider, the points within half of this (along the part) of a
   *  point farther than half of it from the part's rim are body (the opening of the part by a disc
   *  of half this width: a foot's sole, 0.86 R wide; the measured bands, cords, beads and a manacle
   *  at most 0.68 R; a wider band's rim is a step), and the pieces left are judged again, a piece
   *  whose rim borders the cleared points over more than 0.3 of it being their flank; 0: 0.8 R. */
  double max_part_width = 0.;
  /** \brief Longest soft rim: a part whose rim is flatter than min_rim_slope and rises over more
   *  than this is body (a foot's hump: slope 0.22 over 0.42 R; soft-edged decoration of a marble
   *  scan rises over 0.36-0.37 R); 0: 0.4 R. */
  double max_soft_rim_rise = 0.;
  /** \brief Flattest top of a tall hump: the labelled points off the steps (a smoothed-height slope
   *  over 0.6) fall into the basins of the smoothed height's maxima (a watershed; a basin standing
   *  less than min_peak above the saddle where it meets a higher one joins it, and a point joins
   *  the basin most of its neighbours lie in), and a basin higher than 0.6 max_part_height whose median
   *  height is under this fraction of its maximum is a smooth swelling of the body, not
   *  decoration, which stands on a plateau (a foot's ball: 0.23-0.30; the real scans' tall
   *  basins 0.37-0.98). The same holds for a whole part once the parts are judged (a foot's ball
   *  over several basins: 0.26-0.28; the real scans' tall parts 0.50-0.64); 0: off. */
  double min_hump_plateau = 0.35;
};

/** \brief The fields of HeightRefinementParameters (names, ranges, the tools' options), for parameterTable(). */
ParameterTable<HeightRefinementParameters> parameterFields(const HeightRefinementParameters*);

namespace detail
{
/** \brief A row-major n x k table of neighbour indices (in huge pages where Linux gives them). */
using NeighbourTable = HugePageVector<int>;

/** \brief The exact k nearest neighbours (3D distance) of every one of n points on a tube, found
 *  through a grid over their chart coordinates (s, theta) (arc length at \a min_base_radius, the
 *  smallest base radius): row-major n x k, nearest first, ties by index, the point itself first,
 *  with their squared distances in \a sqr_distances when given. \a clearance in (0, 1]: a lower
 *  bound of the ratio of the 3D distance to the distance along s (chartClearance). Needs n > k. */
void surfaceNeighbours(const Eigen::Matrix3Xf& points, const Eigen::Matrix2Xd& chart, double min_base_radius,
                       double clearance, int k, NeighbourTable& neighbours,
                       std::vector<float>* sqr_distances = nullptr);

/** \brief A lower bound of the ratio of the 3D distance between two points to their distance
 *  along s, for points up to \a max_radius from the axis of \a surface: on the inside of a bend of
 *  curvature kappa the surface is compressed along s by 1 - kappa r. Returns
 *  1 - kappa_max max_radius, in [0.25, 1]. */
double chartClearance(const BSplineSurface& surface, double max_radius);

/** \brief The columns of \a chart (s, theta) in a spatial order: by chart cells of about
 *  \a points_per_cell points each (square in arc length at \a min_base_radius, at most about one
 *  a column), cells by s and then theta, columns in their order within a cell. Returns the column
 *  placed at each position: the identity where a coordinate, the extent or the radius is not finite,
 *  or the radius is not positive. */
std::vector<int> chartCellOrder(const Eigen::Matrix2Xd& chart, double min_base_radius, double points_per_cell);

/** \brief The usable entries of a refinement on the chart of its base surface, in a spatial order. */
struct ChartEntries
{
  std::vector<std::size_t> entry;  ///< the entries whose chart position, height and base radius are finite
  Eigen::Matrix2Xd chart;          ///< their (s, theta), s clamped to two knot intervals past the surface's ends
  std::vector<int> arrival;        ///< each one's place in the entries' order (chartCellOrder)
  double min_base_radius = 0.;     ///< the smallest base radius among them, at least 0.05 R
  double max_radius = 0.;          ///< the largest distance from the axis among them
};

/** \brief The entries of \a located (per entry s, theta, r and the base radius rho(s, theta); NaN
 *  where unusable) that are finite, ordered by chart cells (chartCellOrder, 16 points a cell) so
 *  that the neighbour search, the smoothing and the strips read neighbours near in memory. */
ChartEntries arrangeOnChart(const BSplineSurface& surface, const HugePageVector<Eigen::Vector4d>& located);

/** \brief Per arranged entry, whether its point is one of \a seeds (input indices; those out of
 *  range of a cloud of \a cloud_size points, or of no usable entry, are ignored). A point that
 *  \a indices name more than once is its last entry in their order. */
std::vector<char> seedFlags(const pcl::Indices& indices, std::size_t cloud_size, const ChartEntries& arranged,
                            const pcl::Indices& seeds);

/** \brief The default height weight of the neighbour search (HeightRefinementParameters::
 *  height_weight): min(1, a / (2 \a sigma)), a the mean spacing of the chart's points over its area
 *  (the s extent times 2 pi \a radius); 1 where sigma is 0 or not finite. Where the noise exceeds
 *  the spacing (a dense scan), a point's 3D nearest neighbours are those at its own noisy height:
 *  their mean smooths nothing away (at 10M points of the arm the 24-point means of the background
 *  spread 0.87 sigma, against 0.2 sigma for independent neighbours) and noise blobs grow. */
double defaultHeightWeight(const Eigen::Matrix2Xd& chart, double radius, double sigma);

/** \brief The positions the neighbour search sees: each of \a points (columns, chart coordinates
 *  and heights alike) moved along its radial direction from the axis of \a surface by
 *  (weight - 1) times its height, i.e. to its foot on the base raised by \a weight of its height. */
Eigen::Matrix3Xf loweredPositions(const BSplineSurface& surface, const Eigen::Matrix3Xf& points,
                                  const Eigen::Matrix2Xd& chart, const Eigen::VectorXd& heights, double weight);

/** \brief The non-template core of HeightRefinement, on n finite points of the limb of \a surface:
 *  their positions, the positions their neighbours are searched at (\a search: loweredPositions, or
 *  \a points where the height weight is 1; a dense cloud's sample is searched at its own weight; the point areas are measured there, the stray test and the label's plane
 *  fit on \a points), chart coordinates (s, theta) (columns), their heights above the base, the
 *  smallest base radius (for the chart grid), the seed flags and each point's place in the caller's
 *  order (\a arrival, a permutation of [0, n): the strips' sample of members hashes it, so that the
 *  result does not depend on the order of the columns beyond ties). Fills per point the labels
 *  (0/1), smoothed heights and stray flags; returns the number of accepted blobs, or -1 with
 *  \a error set on failure. */
int refineByHeight(const BSplineSurface& surface, const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& search,
                   const Eigen::Matrix2Xd& chart, const Eigen::VectorXd& heights, double min_base_radius,
                   double clearance, const std::vector<char>& seeds, const std::vector<int>& arrival, double radius,
                   double sigma, const HeightRefinementParameters& parameters, std::vector<std::uint32_t>& labels,
                   std::vector<float>& smoothed, std::vector<char>& strays, std::string& error);
}  // namespace detail

/** \brief Labels decoration points by their height above a robust base surface of the limb
 *  (BSplineSurfaceFitting): a method beyond the paper that the default pipeline runs after the
 *  template method (paper §3.3-3.4) to bring the error ratio (paper §4.1) near the labelling floor.
 *
 * The ground truth marks a point as decoration where its decoration stands above half its own
 * peak height (docs/design.md §2). So (docs/design.md §6), with R the surface's radius and sigma its noise level:
 * 1. every point's height above the base is averaged over its k_s = 24 nearest neighbours (rather
 *    than 16: docs/design.md §6.4);
 * 2. points whose smoothed height exceeds max(4 sigma / sqrt(k_s), 0.012 R) form blobs (connected
 *    through the neighbourhoods);
 * 3. a blob counts if it covers at least 0.01 R^2 (point areas from the neighbour distances; a
 *    blob holding a seed, e.g. a template detection, needs no minimum area) and its peak (95th
 *    percentile of its smoothed heights) exceeds max(3 sigma, 0.02 R);
 * 4. a point of a counted blob is decoration where its height exceeds half of its local peak. Its
 *    height: averaged over k_l = 8 neighbours where that is above half of the blob's maximum; else,
 *    as a noisy point on a slope lies off its true spot along the normal, the height at its foot
 *    on the plane through its k_s neighbours (a linear fit of their heights over that plane). Its
 *    local peak (the ground truth's peak is that of the decoration's own profile): the 95th
 *    percentile of the blob's smoothed heights in a strip from the point uphill along the gradient
 *    of the smoothed height, 0.3 R long and 0.05 R wide (a disc of 0.3 R where there is no
 *    gradient); so a small bead next to a tall one keeps its own peak, and an ornamented band the
 *    peak at the point's own angle;
 * 5. strays (k_l-th neighbour distance above 4 times the median) are never decoration and never
 *    averaged in.
 * Blobs the template method missed are found as well: seeds are optional. Neighbours are the
 * nearest in 3D among the points of the surrounding cells of a grid on the chart (s, theta): exact
 * k-nearest neighbours for a tube (a chart distance never exceeds the 3D one there), deterministic,
 * and several times faster than a kd-tree. On a dense scan, where the noise exceeds the point
 * spacing, they are searched with the heights scaled down (height_weight, default
 * min(1, a / (2 sigma)), a the spacing): the 3D nearest of a noisy point would be the points at its
 * own noisy height, whose mean smooths nothing away (docs/design.md §3; on a scan of ordinary
 * density the weight is 1).
 *
 * Output per entry k (input point (*indices_)[k], as in pcl::Feature): label 0/1 (the parts come
 * from clustering later), the height above the base and its smoothed value (NaN for non-finite
 * points, which are background). segment () returns the decoration's input indices.
 *
 * \code
 * pcl_decoration::HeightRefinement<pcl::PointXYZ> refinement;
 * refinement.setInputCloud (cloud);
 * refinement.setBaseSurface (base);        // BSplineSurface::ConstPtr from BSplineSurfaceFitting
 * refinement.setLimbChart (chart);        // optional (LimbChart around the surface's axis): saves time
 * refinement.setSeeds (template_hits);     // optional
 * pcl::Indices decoration;
 * refinement.segment (decoration);
 * const std::vector<std::uint32_t>& labels = refinement.getLabels ();
 * \endcode
 */
template <typename PointT>
class HeightRefinement : public SurfaceStage<HeightRefinement<PointT>, PointT>,
                         public ParameterSet<HeightRefinementParameters>
{
public:
  using Ptr = std::shared_ptr<HeightRefinement<PointT>>;
  using ConstPtr = std::shared_ptr<const HeightRefinement<PointT>>;

  HeightRefinement() = default;

  /** \brief Optional: input indices of seed decoration (the template method's detections; default none). */
  void
  setSeeds(const pcl::IndicesConstPtr& seeds)
  {
    seeds_ = seeds;
  }
  pcl::IndicesConstPtr
  getSeeds() const
  {
    return seeds_;
  }

  /** \brief Label the points; \a decoration gets the input indices labelled 1, ascending. On bad
   *  input (no cloud, no surface, too few points, a nonsensical parameter) PCL_ERROR and empty results. */
  void segment(pcl::Indices& decoration);

  /** \brief Per entry: 1 decoration, 0 background. */
  const std::vector<std::uint32_t>&
  getLabels() const
  {
    return labels_;
  }
  /** \brief Per entry: height above the base surface (NaN for non-finite points). */
  const std::vector<float>&
  getHeights() const
  {
    return heights_;
  }
  /** \brief Per entry: height averaged over k_s neighbours (NaN for non-finite points). */
  const std::vector<float>&
  getSmoothedHeights() const
  {
    return smoothed_;
  }
  /** \brief Input indices of the strays, ascending. */
  const pcl::Indices&
  getStrays() const
  {
    return strays_;
  }
  /** \brief Blobs accepted by the last segment (). */
  int
  getBlobCount() const
  {
    return blobs_;
  }

  static std::string
  getClassName()
  {
    return "HeightRefinement";
  }

protected:
  PCL_DECORATION_STAGE_USING(SurfaceStage<HeightRefinement<PointT>, PointT>);
  using StageBase::initSurfaceCompute;
  using StageBase::surface_;

  /** \brief Per entry: the chart position (s, theta), the distance r from the axis and the base
   *  radius rho(s, theta) of its point; NaN where the point is not finite or cannot be charted. */
  detail::HugePageVector<Eigen::Vector4d> locatedPoints() const;

  pcl::IndicesConstPtr seeds_;

  std::vector<std::uint32_t> labels_;
  std::vector<float> heights_;
  std::vector<float> smoothed_;
  pcl::Indices strays_;
  int blobs_ = 0;
};
}  // namespace pcl_decoration

// The template bodies are in impl/height_refinement.hpp, instantiated in src/height_refinement.cpp
// for pcl::PointXYZ, PointXYZI, PointXYZRGB, PointNormal and PointXYZL; include the .hpp for
// other point types.
