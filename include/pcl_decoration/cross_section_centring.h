#pragma once
/**
 * \file cross_section_centring.h
 * \brief Refinement of medial-axis branches by cross-section centring (docs/design.md §2 and §6: beyond the
 *        paper's L1 skeleton, which on limbs 7-9 radii long shrinks at the ends and tilts there).
 */

#include <pcl_decoration/medial_axis_parameters.h>
#include <pcl_decoration/medial_branch.h>
#include <pcl_decoration/parameter_set.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <vector>

namespace pcl_decoration
{
/** \brief Moves axis branches to the centres of the limb's cross-sections and measures the local radius.
 *
 * One pass: every point is projected on the current axis (nearest vertex of a densely resampled
 * copy of all branches, then along its tangent), giving its branch, arc length s and distance from
 * the axis. Each branch is cut into slabs \a slab_thickness thick along s; in the cross-section
 * plane of every slab a circle is fitted to the slab's points by an algebraic (Kasa) least-squares
 * fit, trimmed (points whose distance from the circle exceeds \a trim_threshold robust standard
 * deviations -- strays, cords, beads -- are dropped and the fit repeated) and weighted by the inverse
 * angular density around the centre, so that one-sidedly sampled and elliptic sections stay centred
 * (for a centrally symmetric section under uniform angular weight the fitted centre is the
 * section's centre). The slab centres are smoothed along s by local quadratic regression with
 * bandwidth \a smoothing_bandwidth (no shrinkage on bends), and the branch is rebuilt from them.
 * Free ends reach the \a end_percentile of the points' projection (points within 2 radii of the
 * axis), so that the axis covers the whole limb; the slab next to a free end is not fitted (the
 * end cut of the tube is oblique to a tilted axis, its section partial), the smoothed curve is
 * continued there by its local quadratic (end tangent and curvature). Within \a fork_margin of a
 * fork the sections mix branches: no slab is fitted there, the branch continues straight along
 * the tangent of its refined part (so each branch reaches the fork along its own centreline). A
 * fork whose other branches were dropped (too few points) becomes a free end for the next pass.
 * Each vertex finally gets the local radius: the angular-weighted mean distance of its slab's
 * inliers from the centre (the mean polar radius), smoothed like the centres.
 * After the passes a last pass measures the radii on the final axis; with 0 passes the branches
 * are only measured and extended along their end segments, not moved (the pure L1 axis).
 *
 * \code
 * pcl_decoration::CrossSectionCentring centring;
 * centring.setInputCloud (cloud);   // pcl::PointCloud<pcl::PointXYZ>::ConstPtr, finite points
 * centring.setParameters (parameters);    // MedialAxisParameters: its centring fields (no other is read)
 * std::vector<pcl_decoration::MedialBranch> branches = initial_branches;
 * centring.compute (branches);      // refined in place, with radii
 * \endcode
 */
class CrossSectionCentring : public ParameterSet<MedialAxisParameters>
{
public:
  using Ptr = std::shared_ptr<CrossSectionCentring>;
  using ConstPtr = std::shared_ptr<const CrossSectionCentring>;
  using PointCloud = pcl::PointCloud<pcl::PointXYZ>;

  /** \brief The cloud (finite points). */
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

  /** \brief Refine \a branches in place (each gets radii). False, branches untouched, on bad input
   *  or when fewer than half of the cross-sections of a pass are tube-like (not a limb). */
  bool compute(std::vector<MedialBranch>& branches);

  /** \brief Median radius of the slabs of the last pass. */
  float
  getMeanRadius() const
  {
    return radius_;
  }
  /** \brief Fraction of slabs whose cross-section was tube-like (enough inliers all around) in the last pass. */
  float
  getValidSlabFraction() const
  {
    return valid_fraction_;
  }
  /** \brief Passes run by the last compute () (the final measuring pass included). */
  int
  getPassCount() const
  {
    return pass_count_;
  }

private:
  /** \brief One pass over all branches; \a refine false only measures. */
  bool centre(std::vector<MedialBranch>& branches, bool refine);

  PointCloud::ConstPtr input_;

  float radius_ = 0.f;
  float valid_fraction_ = 0.f;
  int pass_count_ = 0;
};
}  // namespace pcl_decoration
