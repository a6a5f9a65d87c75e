#pragma once
/**
 * \file differentiation_graph_feature.h
 * \brief The differentiation graph of paper §3.2 (Eq. 1): the tangent-variation angle of every
 *        point of an expanded profile, for the u-profiles (rings) and v-profiles (strips).
 */

#include <pcl_decoration/point_types.h>
#include <pcl_decoration/stage.h>
#include <pcl_decoration/rectangular_surface_classification.h>

#include <pcl/features/feature.h>
#include <pcl/point_types.h>

#include <vector>

namespace pcl_decoration
{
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

/** \brief DifferentiationGraphFeature computes, for every point, the tangent-variation angle
 *  alpha (paper §3.2, Eq. 1; see tangentVariation()) of its u-profile (its ring, periodic) and of
 *  its v-profile (its strip along the axis), from the profiles of a
 *  RectangularSurfaceClassification (paper §3.1).
 *
 *  The neighbour radius in the (l, d) plane is the feature's search radius (setRadiusSearch);
 *  default 0: 12 h (kGraphRadiusSpacings), with h the median point spacing (docs/design.md §6), taken from the profiles or, when
 *  they have none, estimated from the input cloud. k-nearest search (setKSearch) is not used and
 *  must stay 0. The graph of every ring and strip (l, d, alpha, sorted by l) stays available
 *  after compute() (getRingGraph, getStripGraph): the input of the template matching (§3.3).
 *  Output entry k belongs to input point (*indices_)[k]; alpha_u and alpha_v are NaN for points
 *  with no ring (unassignable) or no defined angle; every point of the profiles serves as a
 *  neighbour, whatever the indices. Deterministic for any thread count.
 *
 * \code
 * pcl_decoration::RectangularSurfaceClassification<pcl::PointXYZ> rsc;
 * rsc.setInputCloud (cloud);
 * rsc.setAxis (axis);
 * pcl::PointCloud<pcl_decoration::RectangularSurfacePoint> surface;
 * rsc.compute (surface);
 *
 * pcl_decoration::DifferentiationGraphFeature<pcl::PointXYZ, pcl_decoration::TangentVariation> dg;
 * dg.setInputCloud (cloud);
 * dg.setProfiles (rsc.getProfiles ());
 * dg.setRadiusSearch (0.);               // optional: default 8 point spacings
 * pcl::PointCloud<pcl_decoration::TangentVariation> alpha;
 * dg.compute (alpha);
 * const auto& graph = dg.getStripGraph (0);   // l, d, alpha along strip 0
 * \endcode
 */
template <typename PointInT, typename PointOutT = TangentVariation>
class DifferentiationGraphFeature
  : public Stage<DifferentiationGraphFeature<PointInT, PointOutT>, pcl::Feature<PointInT, PointOutT>>
{
public:
  using StageBase = Stage<DifferentiationGraphFeature<PointInT, PointOutT>, pcl::Feature<PointInT, PointOutT>>;
  using Ptr = std::shared_ptr<DifferentiationGraphFeature<PointInT, PointOutT>>;
  using ConstPtr = std::shared_ptr<const DifferentiationGraphFeature<PointInT, PointOutT>>;
  using PointCloudOut = typename pcl::Feature<PointInT, PointOutT>::PointCloudOut;

  DifferentiationGraphFeature()
  {
    this->feature_name_ = "DifferentiationGraphFeature";
    this->search_radius_ = 0.;
    this->k_ = 0;
  }

  /** \brief The rings and strips of the input cloud (RectangularSurfaceClassification::getProfiles
   *  or makeRectangularSurfaceProfiles); their indices refer to the input cloud. */
  void
  setProfiles(const RectangularSurfaceProfiles::ConstPtr& profiles)
  {
    profiles_ = profiles;
  }
  RectangularSurfaceProfiles::ConstPtr
  getProfiles() const
  {
    return profiles_;
  }

  /** \brief Signed angles (see tangentVariation()). Default false: the paper's alpha in [0, pi];
   *  TemplateDecorationSegmentation's default foot-top rule needs them signed. */
  void
  setSignedAngle(bool signed_angle)
  {
    signed_angle_ = signed_angle;
  }
  bool
  getSignedAngle() const
  {
    return signed_angle_;
  }

  /** \brief The radius used by the last compute() (the search radius or its default). */
  double
  getUsedRadius() const
  {
    return used_radius_;
  }

  /** \brief Graphs of the last compute(), one per ring and per strip of the profiles. */
  const DifferentiationGraph&
  getRingGraph(std::size_t i) const
  {
    return ring_graphs_.at(i);
  }
  const DifferentiationGraph&
  getStripGraph(std::size_t j) const
  {
    return strip_graphs_.at(j);
  }
  const std::vector<DifferentiationGraph>&
  getRingGraphs() const
  {
    return ring_graphs_;
  }
  const std::vector<DifferentiationGraph>&
  getStripGraphs() const
  {
    return strip_graphs_;
  }

  using StageBase::getClassName;

protected:
  using StageBase::error_;
  using StageBase::indices_;
  using StageBase::input_;
  using StageBase::k_;
  using StageBase::reportError;
  using StageBase::search_radius_;

  /** \brief Checks the input and the profiles and sets the radius; builds no search tree. */
  bool initCompute() override;

private:
  void computeFeature(PointCloudOut& output) override;

  RectangularSurfaceProfiles::ConstPtr profiles_;
  bool signed_angle_ = false;
  double used_radius_ = 0.;
  std::vector<DifferentiationGraph> ring_graphs_;
  std::vector<DifferentiationGraph> strip_graphs_;
};
}  // namespace pcl_decoration

// The template bodies are in impl/differentiation_graph_feature.hpp, instantiated in
// src/differentiation_graph_feature.cpp for pcl::PointXYZ, PointXYZI, PointXYZRGB, PointNormal and
// PointXYZL with TangentVariation; include the .hpp for other point types. The instantiations
// (with their pcl::Feature bases) are declared extern here, so that a user's translation unit does
// not instantiate pcl::Feature's kd-tree set-up again (it would need FLANN's LZ4 at link time).
#define PCL_DECORATION_DIFFERENTIATION_GRAPH_EXTERN(T)                                                                 \
  extern template class pcl::Feature<T, pcl_decoration::TangentVariation>;                                             \
  extern template class pcl_decoration::DifferentiationGraphFeature<T, pcl_decoration::TangentVariation>;
PCL_DECORATION_DIFFERENTIATION_GRAPH_EXTERN(pcl::PointXYZ)
PCL_DECORATION_DIFFERENTIATION_GRAPH_EXTERN(pcl::PointXYZI)
PCL_DECORATION_DIFFERENTIATION_GRAPH_EXTERN(pcl::PointXYZRGB)
PCL_DECORATION_DIFFERENTIATION_GRAPH_EXTERN(pcl::PointNormal)
PCL_DECORATION_DIFFERENTIATION_GRAPH_EXTERN(pcl::PointXYZL)
#undef PCL_DECORATION_DIFFERENTIATION_GRAPH_EXTERN
