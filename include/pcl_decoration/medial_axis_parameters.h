#pragma once
/**
 * \file medial_axis_parameters.h
 * \brief The parameters of the medial axis (MedialAxisEstimation and the skeleton and centring it
 *        runs: L1MedialSkeleton, CrossSectionCentring), in one struct without PCL.
 */

#include <pcl_decoration/parameter_table.h>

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
 *  compute () refuses (an error, an empty axis) a value out of its range in
 *  parameterTable<MedialAxisParameters> (): a NaN, an infinite or negative length, a count beyond
 *  its bounds. A step (given or 0.1 R) below 1e-5 of the axis' length is widened to that. */
struct MedialAxisParameters
{
  MedialAxisMethod method = MedialAxisMethod::Centred;  ///< how the axis is found
  float step = 0.f;                                     ///< arc length between axis samples; 0: 0.1 R
  int frame_neighbours = 5;                             ///< K, normals averaged for N_i
  int working_point_count = 6000;                       ///< size of the voxel-evened copy the skeleton works on
  float min_elongation = 1.5f;  ///< smallest ratio of the cloud's two largest PCA eigenvalues (below: a short limb)
  // L1-medial skeleton (L1MedialSkeleton).
  int sample_count = 400;              ///< skeleton samples x_i
  float repulsion = 0.35f;             ///< repulsion mu
  float initial_neighbourhood = 0.f;   ///< h0; 0: 2 d_bb / cbrt (|Q|)
  float neighbourhood_growth = 0.5f;   ///< growth of h per stage, a fraction of h0
  float linearity = 0.97f;             ///< sigma_i above which a sample is linear
  float linear_fraction = 0.9f;        ///< share of linear samples that stops the contraction
  int max_stages = 20;                 ///< stages (h growth steps) at most
  int max_iterations = 10;             ///< iterations per stage at most
  float convergence_tolerance = 0.1f;  ///< a stage ends when no sample moves more than this fraction of h0
  float twig_length = 0.f;             ///< twigs shorter than this are pruned at forks; 0: 2 R
  // Cross-section centring (CrossSectionCentring).
  int centring_passes = 4;  ///< centring passes (MedialAxisMethod::L1Skeleton runs none)
  /** \brief Thickness of the centring slabs; 0: 0.5 R, on a short limb an eighth of its length;
   *  either at least the axis length * 100 / N. */
  float slab_thickness = 0.f;
  float smoothing_bandwidth = 0.f;  ///< bandwidth of the centres' smoothing along the axis; 0: R
  float end_percentile = 0.99f;     ///< percentile of the points' projection that the free ends reach
  float trim_threshold = 2.5f;      ///< the circle fits trim points beyond this many robust deviations
  bool angular_weighting = true;    ///< the circle fits weight points by their inverse angular density
  float fork_margin = 0.f;          ///< length next to a fork left unrefined; 0: 2 R
};

/** \brief The fields of MedialAxisParameters (names, ranges, the tools' options), for parameterTable(). */
ParameterTable<MedialAxisParameters> parameterFields(const MedialAxisParameters*);
}  // namespace pcl_decoration
