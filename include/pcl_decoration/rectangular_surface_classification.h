#pragma once
/**
 * \file rectangular_surface_classification.h
 * \brief Rectangular surface classification of the input points around a medial axis (paper §3.1,
 *        second half; docs/design.md §2): rings, sectors and the expanded 2D profiles of the u- and v-groups.
 */

#include <pcl_decoration/limb_chart.h>
#include <pcl_decoration/point_spacing.h>
#include <pcl_decoration/point_types.h>
#include <pcl_decoration/profile.h>
#include <pcl_decoration/stage.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <memory>
#include <vector>

namespace pcl_decoration
{
/** \brief Group a per-point classification into its ring and strip profiles, each sorted by l
 *  (ties by input index, so the order is deterministic).
 *  \param[in] surface one entry per input point named by \a indices (surface[k] is point indices[k]);
 *             ring/sector -1 marks an unassignable point
 *  \param[in] indices the input indices of the entries; empty: entry k is point k
 *  \param[in] ring_periods the period of each ring's l (2 pi R_i); its size is the ring count
 *  \param[in] sector_count the number of strips m (0: the largest sector in \a surface plus one)
 *  \param[out] profiles the rings, strips and unassigned points (point_spacing is left as it was)
 *  \return false (PCL_ERROR, \a profiles untouched) when sizes do not match or a ring or sector is
 *          out of range */
bool makeRectangularSurfaceProfiles(const pcl::PointCloud<RectangularSurfacePoint>& surface,
                                    const pcl::Indices& indices, const std::vector<double>& ring_periods,
                                    int sector_count, RectangularSurfaceProfiles& profiles);

namespace detail
{
/** \brief The ring radii R_i of a classification (\a surface: ring and u_d of each point): the
 *  axis' radius (\a axis_radii) where it is positive, else the median u_d of the ring's points;
 *  where neither, \a limb_radius, the median of the positive axis radii (of every point's u_d
 *  when the axis has none), or 1. */
std::vector<double> ringRadii(const std::vector<double>& axis_radii,
                              const pcl::PointCloud<RectangularSurfacePoint>& surface, double& limb_radius);
}  // namespace detail

/** \brief Rectangular surface classification of a limb's points around its medial axis (paper
 *  §3.1, Figs. 2-5; docs/design.md §2).
 *
 * Given the ordered axis samples c_i with their frames (T_i, N_i, B_i) and radius R_i (from
 * MedialAxisEstimation or any other source), every point p gets:
 * - its ring i: the nearest axis sample, i.e. the cross-section slab around c_i (points beyond
 *   the axis ends belong to the end rings);
 * - its sector j: the cross-sectional plane at c_i is cut by m radial lines at the angles
 *   2 pi j / m measured in the (N_i, B_i) frame; sector j lies between radial lines j and j + 1,
 *   so the surfaces S_ij of the paper are the (ring, sector) cells; their corners e_ij (ring i's
 *   point nearest in angle to radial line j) come from getCornerIndex();
 * - its u-profile (ring i, periodic): l = theta * R_i, the arc length around the ring (theta the
 *   angle in [0, 2 pi)), d = the distance from c_i of p projected onto the cross-sectional plane;
 * - its v-profile (strip j, open): l = the arc length along the axis of p's foot point, d = the
 *   distance from the axis. The foot point lies on the axis polyline with linearly interpolated
 *   tangent, so l is continuous from slab to slab; beyond the ends, l = s_end + (p - c_end) . T_end.
 *
 * This is the paper's projection onto the u- and v-planes in cylindrical bookkeeping: a point of
 * S_ij projected onto the u-plane has the same distance from c_i and, up to the chord between
 * e_ij and e_i(j+1), the same position along the ring. The ring radius R_i is the axis' radius
 * where it is finite and positive, else the median d of the ring.
 *
 * Non-finite points cannot be assigned: their entry has ring = sector = -1 and NaN coordinates,
 * and they are listed by getUnassignedIndices(). Output entry k belongs to input point
 * (*indices_)[k], as in pcl::Feature; the ring, strip and unassigned index lists hold input
 * indices.
 *
 * \code
 * pcl_decoration::RectangularSurfaceClassification<pcl::PointXYZ> rsc;
 * rsc.setInputCloud (cloud);
 * rsc.setAxis (axis);                  // pcl::PointCloud<AxisPoint>::ConstPtr
 * rsc.setSectorCount (48);             // optional; default from the point spacing
 * pcl::PointCloud<pcl_decoration::RectangularSurfacePoint> surface;
 * rsc.compute (surface);
 * const pcl::Indices& ring = rsc.getRingIndices (10);  // sorted by u_l
 * auto profiles = rsc.getProfiles ();  // input of DifferentiationGraphFeature
 * \endcode
 */
template <typename PointT>
class RectangularSurfaceClassification : public Stage<RectangularSurfaceClassification<PointT>, pcl::PCLBase<PointT>>,
                                         public AxisInput
{
public:
  using PointCloud = pcl::PointCloud<PointT>;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;
  using AxisCloud = pcl::PointCloud<AxisPoint>;
  using AxisCloudConstPtr = typename AxisCloud::ConstPtr;
  using SurfaceCloud = pcl::PointCloud<RectangularSurfacePoint>;
  using Ptr = std::shared_ptr<RectangularSurfaceClassification<PointT>>;
  using ConstPtr = std::shared_ptr<const RectangularSurfaceClassification<PointT>>;

  /** \brief The largest sector count (a strip per 2^16th of a turn: far finer than any scan). */
  static constexpr int kMaxSectorCount = 65536;

  RectangularSurfaceClassification() = default;

  /** \brief Number m of radial lines (sectors, strips), at most kMaxSectorCount (more is an error).
   *  Default 0: round(2 pi R / (4 h)), at least 8 and at most kMaxSectorCount, with R the median
   *  axis radius and h the median point spacing, so that a strip is about 4 point spacings wide
   *  (docs/design.md §6). */
  void
  setSectorCount(int m)
  {
    sector_count_ = m;
  }
  int
  getSectorCount() const
  {
    return sector_count_;
  }

  /** \brief Median point spacing h, used for the default sector count and passed on to the
   *  differentiation graph. Default 0: estimated from the cloud (estimatePointSpacing). */
  void
  setPointSpacing(double h)
  {
    point_spacing_ = h;
  }
  double
  getPointSpacing() const
  {
    return point_spacing_;
  }

  /** \brief Classify the points: output entry k for input point (*indices_)[k]. On bad input
   *  (no cloud, empty cloud or indices, bad axis, bad parameter) PCL_ERROR and an empty output. */
  void compute(SurfaceCloud& output);

  /** \brief Results of the last compute(). */
  std::size_t
  getRingCount() const
  {
    return profiles_ ? profiles_->rings.size() : 0;
  }
  std::size_t
  getStripCount() const
  {
    return profiles_ ? profiles_->strips.size() : 0;
  }
  /** \brief Input indices of ring i (u-group), sorted by u_l. */
  const pcl::Indices&
  getRingIndices(std::size_t i) const
  {
    return profiles_->rings.at(i).indices;
  }
  /** \brief Input indices of strip j (v-group), sorted by v_l. */
  const pcl::Indices&
  getStripIndices(std::size_t j) const
  {
    return profiles_->strips.at(j).indices;
  }
  /** \brief Period 2 pi R_i of ring i's l. */
  double
  getRingPeriod(std::size_t i) const
  {
    return profiles_->rings.at(i).period;
  }
  /** \brief Input indices of the points that could not be assigned (non-finite), ascending. */
  const pcl::Indices&
  getUnassignedIndices() const
  {
    return profiles_->unassigned;
  }
  /** \brief Corner e_ij (paper Fig. 3 (b)): the input index of ring i's point nearest in angle to
   *  radial line j, -1 when ring i has no point. */
  pcl::index_t
  getCornerIndex(std::size_t i, std::size_t j) const
  {
    return corners_.at(i * getStripCount() + j);
  }
  /** \brief All profiles with the point spacing used: the input of DifferentiationGraphFeature. */
  RectangularSurfaceProfiles::ConstPtr
  getProfiles() const
  {
    return profiles_;
  }

  static std::string
  getClassName()
  {
    return "RectangularSurfaceClassification";
  }

protected:
  PCL_DECORATION_STAGE_USING(Stage<RectangularSurfaceClassification<PointT>, pcl::PCLBase<PointT>>);

private:
  /** \brief The axis sample data in double precision with orthonormal frames and valid arc length. */
  struct AxisFrame
  {
    Eigen::Vector3d c, t, n, b;
    double s = 0.;
    double radius = 0.;
  };

  /** \brief \a axis as \a frames; false (error reported) where a sample is not finite or has no frame. */
  bool prepareAxis(const AxisCloud& axis, std::vector<AxisFrame>& frames);
  /** \brief The v-profile (l, d) of \a p whose nearest sample is \a i. */
  Eigen::Vector2d expandAlongAxis(const std::vector<AxisFrame>& frames, std::size_t i, const Eigen::Vector3d& p) const;
  /** \brief The corners e_ij of every ring from its sorted profile. */
  void findCorners(int m);
  /** \brief Pass 1 of compute(): each indexed point's ring (its nearest axis sample in \a chart), its angle
   *  around the axis (\a theta, in [0, 2 pi)), its distance from the axis (u_d) and its expansion
   *  along it (v_l, v_d); a non-finite point gets ring and sector -1 and NaN profiles. */
  void locateOnAxis(const std::vector<AxisFrame>& frames, const LimbChart& chart, SurfaceCloud& output,
                    std::vector<double>& theta) const;

  int sector_count_ = 0;
  double point_spacing_ = 0.;

  RectangularSurfaceProfiles::Ptr profiles_ = std::make_shared<RectangularSurfaceProfiles>();
  std::vector<pcl::index_t> corners_;
};
}  // namespace pcl_decoration

// The template bodies are in impl/rectangular_surface_classification.hpp, instantiated in
// src/rectangular_surface_classification.cpp for pcl::PointXYZ, PointXYZI, PointXYZRGB, PointNormal
// and PointXYZL; include the .hpp for other point types.
