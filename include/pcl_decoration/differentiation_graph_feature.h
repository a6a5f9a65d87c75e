#pragma once
/**
 * \file differentiation_graph_feature.h
 * \brief The differentiation graph of paper §3.2 (Eq. 1): the tangent-variation angle of every
 *        point of an expanded profile, for the u-profiles (rings) and v-profiles (strips).
 */

#include <pcl_decoration/point_types.h>
#include <pcl_decoration/stage.h>
#include <pcl_decoration/profile.h>
#include <pcl_decoration/rectangular_surface_classification.h>

#include <pcl/features/feature.h>
#include <pcl/point_types.h>

#include <vector>

namespace pcl_decoration
{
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
