#pragma once
/**
 * \file medial_axis_estimation.h
 * \brief The medial axis of a limb (paper §3.1, docs/design.md §2): ordered samples c_i with frames
 *        T_i, N_i, B_i and the local radius, from the L1-medial skeleton refined by cross-section centring.
 */

#include <pcl_decoration/medial_axis_parameters.h>
#include <pcl_decoration/parameter_set.h>
#include <pcl_decoration/point_types.h>
#include <pcl_decoration/stage.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/search/search.h>

#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief What the last compute () did. */
struct MedialAxisStatistics
{
  std::size_t points = 0;          ///< finite input points used
  std::size_t working_points = 0;  ///< points of the voxel-evened copy (skeleton)
  std::size_t samples = 0;         ///< skeleton samples x_i
  int stages = 0;                  ///< skeleton stages (h growth steps)
  int iterations = 0;              ///< skeleton iterations, all stages
  double skeleton_seconds = 0.;    ///< evening and skeleton
  int centring_passes = 0;         ///< centring passes run (the final measuring pass included)
  double centring_seconds = 0.;    ///< centring, extension and radii
  double total_seconds = 0.;
  bool pca_fallback = false;        ///< the skeleton failed and centring started from PCA
  bool short_limb = false;          ///< not elongated: centring started from the line along the normals' null direction
  std::size_t limbs = 0;            ///< limbs of a forked cloud (LevelSetSkeleton); 0 where it does not fork
  float radius = 0.f;               ///< median local radius R
  float valid_slab_fraction = 0.f;  ///< tube-like cross-sections in the last centring pass
};

namespace detail
{
/** \brief The non-template core of MedialAxisEstimation on finite points (centred on their
 *  centroid by the caller). Returns false with \a error set (one line) on failure. */
bool estimateMedialAxis(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const MedialAxisParameters& parameters,
                        const pcl::search::Search<pcl::PointXYZ>::Ptr& search,
                        std::vector<pcl::PointCloud<AxisPoint>>& branches, int& principal,
                        MedialAxisStatistics& statistics, std::string& error);
}  // namespace detail

/** \brief Estimates the medial axis of a limb-like cloud: ordered samples c_i at equal arc length,
 *  each with the tangent T_i, the normal N_i (average of K = 5 neighbouring normals; rotation-
 *  minimising where the axis is straight; never flipping), the binormal B_i = N_i x T_i, the local
 *  radius and the arc length (paper §3.1).
 *
 * The default method (docs/design.md §2, §6) contracts a voxel-evened copy of the cloud onto its L1-medial
 * skeleton (Huang et al. 2013, paper ref. [12]; L1MedialSkeleton), cuts the skeleton into branches
 * at its forks, and refines every branch by cross-section centring over all points
 * (CrossSectionCentring: trimmed circle fits in slabs 0.5 R thick, smoothed, 4 passes; the skeleton
 * alone shrinks by 1.5-2 R at the ends and tilts there), extending free ends to the cloud's 99th
 * percentile along the axis. Where the skeleton finds no branch, centring starts from the cloud's
 * principal axis. MedialAxisMethod::L1Skeleton gives the paper's pure L1 axis (only extended to the
 * ends), MedialAxisMethod::PcaCentred the centring from the principal axis alone. A limb too short
 * to be elongated (below min_elongation: an open tube up to about 3 R long) is no skeleton's work:
 * when the normals of the evened copy all lie across one direction (their smallest second moment
 * below 0.4 of the middle one; a sphere, a cube or a blob: about 1), centring starts from the line
 * through the centroid along it, in slabs an eighth of its length, and an axis of 1 R is
 * enough (MedialAxisStatistics::short_limb; 2 R for an elongated cloud). A cloud that forks (a
 * limb with a branch of 2 R or more) takes its limbs from the level sets of the geodesic distance
 * instead (LevelSetSkeleton, docs/design.md §6.9; MedialAxisStatistics::limbs): the L1 skeleton
 * contracts a junction. The main limb runs straight through the junction, each branch starts at
 * its fork; then they are centred like the skeleton's branches.
 *
 * compute () returns the principal branch (the longest); getBranches () returns every branch.
 * Every length defaults from the cloud (its radius R, bounding box), so the same defaults work in
 * metres, centimetres and millimetres. Non-finite points are skipped. Bad input (fewer than 10
 * finite points, a plane, a blob or sphere, neither elongated nor a tube, no tube-like cross-sections) gives
 * PCL_ERROR and an empty axis; getErrorMessage () names the problem.
 *
 * \code
 * pcl_decoration::MedialAxisEstimation<pcl::PointXYZ> mae;
 * mae.setInputCloud (cloud);
 * pcl::PointCloud<pcl_decoration::AxisPoint> axis;
 * mae.compute (axis);                  // principal branch, ordered
 * if (axis.empty ()) std::cerr << mae.getErrorMessage () << "\n";
 * const auto& branches = mae.getBranches ();   // all branches; index getPrincipalBranch ()
 * \endcode
 */
template <typename PointT>
class MedialAxisEstimation : public Stage<MedialAxisEstimation<PointT>, pcl::PCLBase<PointT>>,
                             public ParameterSet<MedialAxisParameters>
{
public:
  using Ptr = std::shared_ptr<MedialAxisEstimation<PointT>>;
  using ConstPtr = std::shared_ptr<const MedialAxisEstimation<PointT>>;
  using SearchPtr = pcl::search::Search<pcl::PointXYZ>::Ptr;
  using AxisCloud = pcl::PointCloud<AxisPoint>;

  MedialAxisEstimation() = default;

  /** \brief Search used for the skeleton's neighbour queries, on the voxel-evened working copy of
   *  the input (default: pcl::search::KdTree). */
  void
  setSearchMethod(const SearchPtr& search)
  {
    search_ = search;
  }
  SearchPtr
  getSearchMethod() const
  {
    return search_;
  }

  /** \brief Compute the axis: the principal branch, ordered, in the input's coordinates. Empty on bad input. */
  void compute(AxisCloud& axis);

  /** \brief Every branch of the last compute () (the principal one among them). */
  const std::vector<AxisCloud>&
  getBranches() const
  {
    return branches_;
  }
  /** \brief Index of the principal (longest) branch in getBranches (), -1 after a failure. */
  int
  getPrincipalBranch() const
  {
    return principal_;
  }
  /** \brief Figures of the last compute (). */
  const MedialAxisStatistics&
  getStatistics() const
  {
    return statistics_;
  }

  static std::string
  getClassName()
  {
    return "MedialAxisEstimation";
  }

protected:
  PCL_DECORATION_STAGE_USING(Stage<MedialAxisEstimation<PointT>, pcl::PCLBase<PointT>>);

  SearchPtr search_;
  std::vector<AxisCloud> branches_;
  int principal_ = -1;
  MedialAxisStatistics statistics_;
};
}  // namespace pcl_decoration

#include <pcl_decoration/impl/medial_axis_estimation.hpp>

// Instantiated once, in src/medial_axis_estimation.cpp, for the common point types.
extern template class pcl_decoration::MedialAxisEstimation<pcl::PointXYZ>;
extern template class pcl_decoration::MedialAxisEstimation<pcl::PointXYZI>;
extern template class pcl_decoration::MedialAxisEstimation<pcl::PointXYZRGB>;
extern template class pcl_decoration::MedialAxisEstimation<pcl::PointNormal>;
extern template class pcl_decoration::MedialAxisEstimation<pcl::PointXYZL>;
