#pragma once
/**
 * \file l1_medial_skeleton.h
 * \brief The L1-medial skeleton of a point cloud (Huang et al., SIGGRAPH 2013; paper §3.1, ref. [12];
 *        docs/design.md §2), with its samples joined into branches.
 */

#include <pcl_decoration/medial_branch.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include <memory>
#include <vector>

namespace pcl_decoration
{
/** \brief Contracts samples x_i of a cloud Q onto its L1-medial skeleton and joins them into branches.
 *
 * Each iteration moves every sample (Jacobi style, so the result does not depend on threads) by a
 * Weiszfeld step towards the density-weighted L1 median of its neighbourhood in Q, plus a repulsion
 * from the other samples (docs/design.md §2):
 *   x_i <- sum_j q_j a_ij / sum_j a_ij + mu sigma_i sum_i' (x_i - x_i') b_ii' / sum_i' b_ii',
 *   a_ij = theta (|x_i - q_j|) / (|x_i - q_j| d_j),  b_ii' = theta (|x_i - x_i'|) / |x_i - x_i'|^2,
 *   theta (r) = exp (-r^2 / (h/2)^2),  d_j = 1 + sum_j' theta (|q_j - q_j'|) (density weight, at h0),
 *   sigma_i = largest eigenvalue / eigenvalue sum of the theta-weighted covariance of the samples around x_i.
 * A stage iterates until the samples stop moving; then h grows by \a growth * h0, h0 = 2 d_bb / cbrt (|Q|),
 * until \a linear_fraction of the samples have sigma_i > \a linearity (they form curves).
 * The contracted samples are then merged into nodes (h0 / 4), joined by a minimum spanning tree
 * (edges longer than h cut), twigs shorter than the twig length are pruned (all short twigs of a
 * fork together), and the tree is cut at its forks into branches: ordered polylines, lightly
 * smoothed along their arc (bandwidth h0), their free ends cleared of the hook a flat limb's
 * skeleton ends in (up to 2 r, r the median distance from the skeleton to Q).
 *
 * Neighbours in Q are found by a sweep along Q's principal direction with vectorised distances
 * (at the large h of the last stages a sample has thousands of neighbours, where this is several
 * times faster than a tree); the search method serves the density weights and the distance to Q.
 *
 * Q should be evenly sampled (MedialAxisEstimation passes a voxel-evened copy of ~6k points).
 *
 * \code
 * pcl_decoration::L1MedialSkeleton skeleton;
 * skeleton.setInputCloud (evened_cloud);      // pcl::PointCloud<pcl::PointXYZ>::ConstPtr
 * std::vector<pcl_decoration::MedialBranch> branches;
 * if (skeleton.compute (branches))
 *   std::cout << skeleton.getStageCount () << " stages, " << branches.size () << " branches\n";
 * \endcode
 */
class L1MedialSkeleton
{
public:
  using Ptr = std::shared_ptr<L1MedialSkeleton>;
  using ConstPtr = std::shared_ptr<const L1MedialSkeleton>;
  using PointCloud = pcl::PointCloud<pcl::PointXYZ>;
  using SearchPtr = pcl::search::Search<pcl::PointXYZ>::Ptr;

  /** \brief The cloud Q (finite points; evenly sampled works best). */
  void
  setInputCloud(const PointCloud::ConstPtr& cloud)
  {
    input_ = cloud;
  }
  PointCloud::ConstPtr
  getInputCloud() const
  {
    return input_;
  }

  /** \brief Search on Q (default: pcl::search::KdTree). */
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

  /** \brief Number of samples x_i, farthest-point sampled from Q (default 400). */
  void
  setSampleCount(int count)
  {
    sample_count_ = count;
  }
  int
  getSampleCount() const
  {
    return sample_count_;
  }

  /** \brief Repulsion weight mu, in [0, 1/2) (default 0.35). */
  void
  setRepulsion(float mu)
  {
    mu_ = mu;
  }
  float
  getRepulsion() const
  {
    return mu_;
  }

  /** \brief Initial neighbourhood size h0 (default 0: 2 d_bb / cbrt (|Q|), d_bb the bounding box diagonal). */
  void
  setInitialNeighbourhood(float h0)
  {
    h0_ = h0;
  }
  float
  getInitialNeighbourhood() const
  {
    return h0_;
  }

  /** \brief Growth of h per stage, as a fraction of h0 (default 0.5). */
  void
  setNeighbourhoodGrowth(float growth)
  {
    growth_ = growth;
  }
  float
  getNeighbourhoodGrowth() const
  {
    return growth_;
  }

  /** \brief sigma above which a sample counts as on a curve (default 0.97). */
  void
  setLinearity(float linearity)
  {
    linearity_ = linearity;
  }
  float
  getLinearity() const
  {
    return linearity_;
  }

  /** \brief Fraction of samples on curves that ends the contraction (default 0.9). */
  void
  setLinearFraction(float fraction)
  {
    linear_fraction_ = fraction;
  }
  float
  getLinearFraction() const
  {
    return linear_fraction_;
  }

  /** \brief Maximum number of stages (default 20). */
  void
  setMaxStages(int stages)
  {
    max_stages_ = stages;
  }
  int
  getMaxStages() const
  {
    return max_stages_;
  }

  /** \brief Maximum iterations per stage (default 10). */
  void
  setMaxIterations(int iterations)
  {
    max_iterations_ = iterations;
  }
  int
  getMaxIterations() const
  {
    return max_iterations_;
  }

  /** \brief A stage ends when no sample moves by more than this fraction of h0 (default 0.1). */
  void
  setConvergenceTolerance(float tolerance)
  {
    tolerance_ = tolerance;
  }
  float
  getConvergenceTolerance() const
  {
    return tolerance_;
  }

  /** \brief Leaf branches shorter than this are pruned at forks (default 0: 2 x the median distance
   *  from the skeleton to Q, i.e. about two limb radii). */
  void
  setTwigLength(float length)
  {
    twig_length_ = length;
  }
  float
  getTwigLength() const
  {
    return twig_length_;
  }

  /** \brief Contract the samples and join them into branches (empty and false on bad input). */
  bool compute(std::vector<MedialBranch>& branches);

  /** \brief The contracted samples of the last compute (). */
  const PointCloud&
  getSamples() const
  {
    return samples_;
  }
  /** \brief sigma_i of each sample after the last iteration. */
  const std::vector<float>&
  getSampleLinearity() const
  {
    return sigma_;
  }
  /** \brief Stages and total iterations of the last compute (). */
  int
  getStageCount() const
  {
    return stages_;
  }
  int
  getIterationCount() const
  {
    return iterations_;
  }
  /** \brief h of the last stage. */
  float
  getFinalNeighbourhood() const
  {
    return h_;
  }
  /** \brief Median distance from the skeleton nodes to Q (about the limb radius). */
  float
  getSkeletonRadius() const
  {
    return skeleton_radius_;
  }

private:
  /** \brief Join the contracted samples into branches (merge, spanning tree, twig pruning, forks). */
  void joinBranches(const Eigen::Matrix3Xf& x, float h0, std::vector<MedialBranch>& branches);

  PointCloud::ConstPtr input_;
  SearchPtr search_;
  int sample_count_ = 400;
  float mu_ = 0.35f;
  float h0_ = 0.f;
  float growth_ = 0.5f;
  float linearity_ = 0.97f;
  float linear_fraction_ = 0.9f;
  int max_stages_ = 20;
  int max_iterations_ = 10;
  float tolerance_ = 0.1f;
  float twig_length_ = 0.f;

  PointCloud samples_;
  std::vector<float> sigma_;
  int stages_ = 0;
  int iterations_ = 0;
  float h_ = 0.f;
  float skeleton_radius_ = 0.f;
};
}  // namespace pcl_decoration
