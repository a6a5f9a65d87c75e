#pragma once
/**
 * \file l1_medial_skeleton.h
 * \brief The L1-medial skeleton of a point cloud (Huang et al., SIGGRAPH 2013; paper §3.1, ref. [12];
 *        docs/design.md §2), with its samples joined into branches.
 */

#include <pcl_decoration/medial_axis_parameters.h>
#include <pcl_decoration/medial_branch.h>
#include <pcl_decoration/parameter_set.h>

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
 * The parameters are MedialAxisParameters' skeleton fields (setParameters; the others are not read).
 *
 * \code
 * pcl_decoration::L1MedialSkeleton skeleton;
 * skeleton.setInputCloud (evened_cloud);      // pcl::PointCloud<pcl::PointXYZ>::ConstPtr
 * std::vector<pcl_decoration::MedialBranch> branches;
 * if (skeleton.compute (branches))
 *   std::cout << skeleton.getStageCount () << " stages, " << branches.size () << " branches\n";
 * \endcode
 */
class L1MedialSkeleton : public ParameterSet<MedialAxisParameters>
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

  PointCloud samples_;
  std::vector<float> sigma_;
  int stages_ = 0;
  int iterations_ = 0;
  float h_ = 0.f;
  float skeleton_radius_ = 0.f;
};
}  // namespace pcl_decoration
