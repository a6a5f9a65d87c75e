#pragma once
/**
 * \file medial_axis_estimation.h
 * \brief The medial axis of a limb (paper §3.1, docs/design.md §2): ordered samples c_i with frames
 *        T_i, N_i, B_i and the local radius, from the L1-medial skeleton refined by cross-section centring.
 */

#include <pcl_decoration/point_types.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/search/search.h>

#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief How the axis is computed. */
enum class MedialAxisMethod
{
  L1Skeleton,  ///< the paper's method: the L1-medial skeleton's principal branch, extended to the cloud's ends
  Centred,     ///< the L1 skeleton refined by cross-section centring (default; PCA start where L1 fails)
  PcaCentred   ///< cross-section centring from the principal axis of the cloud (no skeleton; one branch)
};

/** \brief All parameters of MedialAxisEstimation. Zero lengths mean: derive from the cloud.
 *  compute () refuses (an error, an empty axis) a NaN, an infinite or negative length and a count
 *  out of its range: frame_neighbours 1..1000, working_point_count 100..1e7, sample_count 10..1e5,
 *  max_stages and max_iterations 1..1000, centring_passes 0..100. A step (given or 0.1 R) below
 *  1e-5 of the axis' length is widened to that. */
struct MedialAxisParameters
{
  MedialAxisMethod method = MedialAxisMethod::Centred;
  float step = 0.f;                ///< arc length between axis samples; 0: 0.1 R
  int frame_neighbours = 5;        ///< K, normals averaged for N_i
  int working_point_count = 6000;  ///< size of the voxel-evened copy the skeleton works on
  float min_elongation = 1.5f;     ///< smallest ratio of the cloud's two largest PCA eigenvalues (below: a short limb)
  // L1-medial skeleton (L1MedialSkeleton).
  int sample_count = 400;
  float repulsion = 0.35f;
  float initial_neighbourhood = 0.f;
  float neighbourhood_growth = 0.5f;
  float linearity = 0.97f;
  float linear_fraction = 0.9f;
  int max_stages = 20;
  int max_iterations = 10;
  float convergence_tolerance = 0.1f;
  float twig_length = 0.f;
  // Cross-section centring (CrossSectionCentring).
  int centring_passes = 4;
  float slab_thickness = 0.f;
  float smoothing_bandwidth = 0.f;
  float end_percentile = 0.99f;
  float trim_threshold = 2.5f;
  bool angular_weighting = true;
  float fork_margin = 0.f;
};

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
class MedialAxisEstimation : public pcl::PCLBase<PointT>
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

  /** \brief All parameters at once (see MedialAxisParameters). */
  void
  setParameters(const MedialAxisParameters& parameters)
  {
    parameters_ = parameters;
  }
  const MedialAxisParameters&
  getParameters() const
  {
    return parameters_;
  }

  /** \brief Method (default MedialAxisMethod::Centred). */
  void
  setMethod(MedialAxisMethod method)
  {
    parameters_.method = method;
  }
  MedialAxisMethod
  getMethod() const
  {
    return parameters_.method;
  }
  /** \brief Arc length between samples (default 0: 0.1 R). */
  void
  setStep(float step)
  {
    parameters_.step = step;
  }
  float
  getStep() const
  {
    return parameters_.step;
  }
  /** \brief K, neighbouring normals averaged for N_i (default 5). */
  void
  setFrameNeighbours(int k)
  {
    parameters_.frame_neighbours = k;
  }
  int
  getFrameNeighbours() const
  {
    return parameters_.frame_neighbours;
  }
  /** \brief Points of the voxel-evened copy the skeleton works on (default 6000). */
  void
  setWorkingPointCount(int count)
  {
    parameters_.working_point_count = count;
  }
  int
  getWorkingPointCount() const
  {
    return parameters_.working_point_count;
  }
  /** \brief Smallest ratio of the two largest PCA eigenvalues of an acceptable cloud (default 1.5). */
  void
  setMinElongation(float ratio)
  {
    parameters_.min_elongation = ratio;
  }
  float
  getMinElongation() const
  {
    return parameters_.min_elongation;
  }

  /** \brief Skeleton samples (default 400). */
  void
  setSampleCount(int count)
  {
    parameters_.sample_count = count;
  }
  int
  getSampleCount() const
  {
    return parameters_.sample_count;
  }
  /** \brief Skeleton repulsion mu (default 0.35). */
  void
  setRepulsion(float mu)
  {
    parameters_.repulsion = mu;
  }
  float
  getRepulsion() const
  {
    return parameters_.repulsion;
  }
  /** \brief Skeleton h0 (default 0: 2 d_bb / cbrt (|Q|)). */
  void
  setInitialNeighbourhood(float h0)
  {
    parameters_.initial_neighbourhood = h0;
  }
  float
  getInitialNeighbourhood() const
  {
    return parameters_.initial_neighbourhood;
  }
  /** \brief Skeleton growth of h per stage, fraction of h0 (default 0.5). */
  void
  setNeighbourhoodGrowth(float growth)
  {
    parameters_.neighbourhood_growth = growth;
  }
  float
  getNeighbourhoodGrowth() const
  {
    return parameters_.neighbourhood_growth;
  }
  /** \brief Skeleton sigma threshold (default 0.97). */
  void
  setLinearity(float sigma)
  {
    parameters_.linearity = sigma;
  }
  float
  getLinearity() const
  {
    return parameters_.linearity;
  }
  /** \brief Skeleton fraction of linear samples that stops it (default 0.9). */
  void
  setLinearFraction(float fraction)
  {
    parameters_.linear_fraction = fraction;
  }
  float
  getLinearFraction() const
  {
    return parameters_.linear_fraction;
  }
  /** \brief Skeleton stage limit (default 20). */
  void
  setMaxStages(int stages)
  {
    parameters_.max_stages = stages;
  }
  int
  getMaxStages() const
  {
    return parameters_.max_stages;
  }
  /** \brief Skeleton iterations per stage (default 10). */
  void
  setMaxIterations(int iterations)
  {
    parameters_.max_iterations = iterations;
  }
  int
  getMaxIterations() const
  {
    return parameters_.max_iterations;
  }
  /** \brief A skeleton stage ends when no sample moves more than this fraction of h0 (default 0.1). */
  void
  setConvergenceTolerance(float tolerance)
  {
    parameters_.convergence_tolerance = tolerance;
  }
  float
  getConvergenceTolerance() const
  {
    return parameters_.convergence_tolerance;
  }
  /** \brief Skeleton twig length pruned at forks (default 0: 2 R). */
  void
  setTwigLength(float length)
  {
    parameters_.twig_length = length;
  }
  float
  getTwigLength() const
  {
    return parameters_.twig_length;
  }

  /** \brief Centring passes (default 4; ignored by MedialAxisMethod::L1Skeleton). */
  void
  setCentringPasses(int passes)
  {
    parameters_.centring_passes = passes;
  }
  int
  getCentringPasses() const
  {
    return parameters_.centring_passes;
  }
  /** \brief Centring slab thickness (default 0: 0.5 R, on a short limb an eighth of its length;
   *  either at least axis length * 100 / N). */
  void
  setSlabThickness(float thickness)
  {
    parameters_.slab_thickness = thickness;
  }
  float
  getSlabThickness() const
  {
    return parameters_.slab_thickness;
  }
  /** \brief Centring smoothing bandwidth (default 0: R). */
  void
  setSmoothingBandwidth(float bandwidth)
  {
    parameters_.smoothing_bandwidth = bandwidth;
  }
  float
  getSmoothingBandwidth() const
  {
    return parameters_.smoothing_bandwidth;
  }
  /** \brief Percentile of the projection the free ends reach (default 0.99). */
  void
  setEndPercentile(float percentile)
  {
    parameters_.end_percentile = percentile;
  }
  float
  getEndPercentile() const
  {
    return parameters_.end_percentile;
  }
  /** \brief Centring trim, robust standard deviations (default 2.5). */
  void
  setTrimThreshold(float threshold)
  {
    parameters_.trim_threshold = threshold;
  }
  float
  getTrimThreshold() const
  {
    return parameters_.trim_threshold;
  }
  /** \brief Centring weighted by inverse angular density (default true). */
  void
  setAngularWeighting(bool weighting)
  {
    parameters_.angular_weighting = weighting;
  }
  bool
  getAngularWeighting() const
  {
    return parameters_.angular_weighting;
  }
  /** \brief Length next to a fork left unrefined (default 0: 2 R). */
  void
  setForkMargin(float margin)
  {
    parameters_.fork_margin = margin;
  }
  float
  getForkMargin() const
  {
    return parameters_.fork_margin;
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
  /** \brief One line naming the problem of the last failed compute () (empty after success). */
  const std::string&
  getErrorMessage() const
  {
    return error_;
  }

  static std::string
  getClassName()
  {
    return "MedialAxisEstimation";
  }

protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::initCompute;
  using pcl::PCLBase<PointT>::deinitCompute;

  SearchPtr search_;
  MedialAxisParameters parameters_;
  std::vector<AxisCloud> branches_;
  int principal_ = -1;
  MedialAxisStatistics statistics_;
  std::string error_;
};
}  // namespace pcl_decoration

#include <pcl_decoration/impl/medial_axis_estimation.hpp>

// Instantiated once, in src/medial_axis_estimation.cpp, for the common point types.
extern template class pcl_decoration::MedialAxisEstimation<pcl::PointXYZ>;
extern template class pcl_decoration::MedialAxisEstimation<pcl::PointXYZI>;
extern template class pcl_decoration::MedialAxisEstimation<pcl::PointXYZRGB>;
extern template class pcl_decoration::MedialAxisEstimation<pcl::PointNormal>;
extern template class pcl_decoration::MedialAxisEstimation<pcl::PointXYZL>;
