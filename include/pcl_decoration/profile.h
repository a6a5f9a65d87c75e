#pragma once
/**
 * \file profile.h
 * \brief The expanded 2D profiles of paper §3.1 and their differentiation graphs (§3.2, Eq. 1):
 *        the one-dimensional maths the classification, the graphs and the template matching
 *        share, without PCL's classes (pcl::Indices is a std::vector of indices).
 */

#include <pcl/types.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace pcl_decoration
{
/** \brief One expanded profile (paper §3.1, Fig. 2 (c), (d)): the points p = (l, d) of a ring or a
 *  strip, sorted by l. A ring's profile is periodic in l with period 2 pi R_i; a strip's is open.
 *  A synthetic profile (a template of the standard form, §3.3.1) has no \a indices.
 */
struct Profile
{
  std::vector<float> l;  ///< expanded horizontal coordinate, ascending
  std::vector<float> d;  ///< expanded vertical coordinate (distance from c_i or from the axis)
  pcl::Indices indices;  ///< index of each sample in the input cloud (same size as l, or empty)
  double period = 0.;    ///< > 0: l is periodic with this period (a ring); 0: open (a strip)

  std::size_t
  size() const
  {
    return l.size();
  }
  bool
  periodic() const
  {
    return period > 0.;
  }
};

/** \brief Every ring (u-group, fixed i) and strip (v-group, fixed j) of a rectangular surface
 *  classification, as profiles sorted by l, the points that could not be assigned, and the median
 *  point spacing of the cloud (0 when unknown). */
struct RectangularSurfaceProfiles
{
  using Ptr = std::shared_ptr<RectangularSurfaceProfiles>;
  using ConstPtr = std::shared_ptr<const RectangularSurfaceProfiles>;

  std::vector<Profile> rings;   ///< one per axis sample c_i (possibly empty)
  std::vector<Profile> strips;  ///< one per sector j = 0..m-1
  pcl::Indices unassigned;      ///< input indices with ring == -1 (non-finite points), ascending
  double point_spacing = 0.;    ///< median nearest-neighbour distance h of the input, 0 = unknown
};

/** \brief The default neighbour radius of the differentiation graphs, in median point spacings h:
 *  DifferentiationGraphFeature's, TemplateDecorationSegmentation's and the pipeline's (measured:
 *  8 h misses thin bands, docs/design.md §6). */
constexpr double kGraphRadiusSpacings = 12.;

/** \brief A profile with its differentiation graph: alpha[k] belongs to sample (l[k], d[k]). */
struct DifferentiationGraph : Profile
{
  std::vector<float> alpha;   ///< tangent-variation angle (radians), NaN where undefined
  bool signed_angle = false;  ///< alpha signed (see tangentVariation()), else in [0, pi]
};

/** \brief The tangent-variation angle alpha of every sample of a profile sorted by l (paper §3.2,
 *  Eq. 1): the neighbours of p_k within \a radius in the (l, d) plane are split into a left side
 *  (before p_k in the l order) and a right side (after it); a total-least-squares line through
 *  each side (its principal direction, so steep walls are fitted too) gives v1, oriented from the
 *  left points towards p_k, and v2, oriented from p_k towards the right points;
 *  alpha_k = arccos(v1 . v2 / (|v1| |v2|)) in [0, pi] (computed as atan2(|v1 x v2|, v1 . v2) for
 *  accuracy). A straight profile gives 0, the flat level; a bend gives its turning angle.
 *  A periodic profile (a ring, profile.period > 0) wraps around: the last samples are neighbours
 *  of the first ones (the radius is capped below half the period). alpha is NaN where a side has
 *  fewer than two neighbours (the ends of an open profile, isolated points).
 *
 *  With \a signed_angle, alpha carries the sign of v1 x v2: positive where the profile bends
 *  towards +d (concave: the foot of a rise, the bottom of a fall), negative where it bends towards
 *  -d (convex: the top edges of a raised band).
 *
 *  The neighbourhoods come from one sweep over the sorted samples (two pointers, no search): the
 *  work is O(n k) for n samples and k samples per l-window of width 2 \a radius.
 *  Synthetic profiles (the standard-form template of §3.3.1) use the same function.
 *  Returns an empty vector for an empty profile or a radius that is not positive. */
std::vector<float> tangentVariation(const Profile& profile, double radius, bool signed_angle = false);

/** \brief \a profile together with its tangentVariation(). */
DifferentiationGraph computeDifferentiationGraph(const Profile& profile, double radius, bool signed_angle = false);
}  // namespace pcl_decoration
