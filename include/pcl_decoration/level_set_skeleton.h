#pragma once
/**
 * \file level_set_skeleton.h
 * \brief The limbs of a forked cloud from the level sets of the geodesic distance from one of its
 *        ends (Verroust & Lazarus 2000; beyond the paper, docs/design.md §6.9).
 */

#include <pcl_decoration/medial_branch.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include <memory>
#include <vector>

namespace pcl_decoration
{
/** \brief Finds whether a limb-like cloud forks (a Y: an attribute or a second limb leaving the
 *  first) and, where it does, the limbs it is made of, as polylines through its cross-sections.
 *
 * The geodesic distance g over the cloud's k-nearest-neighbour graph is measured from one end of it
 * (the point farthest from point 0, then the farthest from that: a free end). On a tube the level
 * sets of g are rings around the axis; at a fork one ring splits into two. The connected parts of
 * the level sets {w k <= g < w (k + 1)} (w = \a level_width, 0.5 R by default, R the median ring
 * radius found by a first, fine round) become nodes at their centroids, each linked to the node of
 * the level before that it touches most: a tree rooted at the end. Twigs (a leaf to its fork) are
 * pruned where they are shorter than the twig length, where their nodes are not rings, or where
 * their leaf touches the next level: the two strands a front runs in around a cut end's rim, or
 * around a scan hole, meet again, and one of them then ends in the tree without ending on the
 * surface. A fork with three or more long, ring-like
 * branches left makes the cloud forked; its limbs are then read from the root, each continuing at
 * a fork along the straightest branch where that bends by at most 30 degrees (else it ends there,
 * MedialBranch::end_at_fork), and every other branch starts a limb of its own (its first point at
 * the fork, MedialBranch::start_at_fork).
 *
 * The L1-medial skeleton (L1MedialSkeleton) contracts a fork's samples into the junction, where
 * its branches then hang on a few stray samples; the level sets keep each branch's rings.
 *
 * \code
 * pcl_decoration::LevelSetSkeleton skeleton;
 * skeleton.setInputCloud (evened_cloud);      // pcl::PointCloud<pcl::PointXYZ>::ConstPtr
 * std::vector<pcl_decoration::MedialBranch> limbs;
 * if (skeleton.compute (limbs))               // true: the cloud forks
 *   std::cout << limbs.size () << " limbs, R " << skeleton.getRadius () << "\n";
 * \endcode
 */
class LevelSetSkeleton
{
public:
  using Ptr = std::shared_ptr<LevelSetSkeleton>;
  using ConstPtr = std::shared_ptr<const LevelSetSkeleton>;
  using PointCloud = pcl::PointCloud<pcl::PointXYZ>;
  using SearchPtr = pcl::search::Search<pcl::PointXYZ>::Ptr;

  /** \brief The cloud (finite points, evenly sampled: MedialAxisEstimation passes its voxel-evened copy). */
  void
  setInputCloud(const PointCloud::ConstPtr& cloud)
  {
    input_ = cloud;
  }

  /** \brief Search method for the neighbour graph (default: a kd-tree). */
  void
  setSearchMethod(const SearchPtr& search)
  {
    search_ = search;
  }

  /** \brief Width w of a level set of the geodesic distance (default 0: 0.5 R). */
  void
  setLevelWidth(float width)
  {
    level_width_ = width;
  }
  float
  getLevelWidth() const
  {
    return level_width_;
  }

  /** \brief Branches from a fork to a free end shorter than this are twigs, not limbs (default 0: 2 R). */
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

  /** \brief The limbs of a forked cloud (true), or nothing where it does not fork or the input is
   *  unusable (false; \a limbs empty). */
  bool compute(std::vector<MedialBranch>& limbs);

  /** \brief Median radius of the level sets' rings in the last compute () (0 before). */
  float
  getRadius() const
  {
    return radius_;
  }

private:
  PointCloud::ConstPtr input_;
  SearchPtr search_;
  float level_width_ = 0.f;
  float twig_length_ = 0.f;
  float radius_ = 0.f;
};
}  // namespace pcl_decoration
