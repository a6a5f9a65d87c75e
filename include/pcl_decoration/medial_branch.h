#pragma once
/**
 * \file medial_branch.h
 * \brief One branch of a medial axis as an ordered polyline, and the polyline tools shared by the
 *        stages of MedialAxisEstimation (paper §3.1, docs/design.md §2): arc length, resampling at equal arc
 *        length, local polynomial smoothing along the arc, and frames that never flip.
 */

#include <Eigen/Core>

#include <vector>

namespace pcl_decoration
{
/** \brief An ordered polyline along the middle of a tube-like part of a cloud. Its ends are either
 *  free (the end of a limb) or at a fork, where it meets other branches of the skeleton. */
struct MedialBranch
{
  std::vector<Eigen::Vector3f> points;  ///< ordered vertices
  std::vector<float> radii;             ///< local radius at each vertex (empty while unknown)
  bool start_at_fork = false;           ///< points.front () lies at a fork of the skeleton
  bool end_at_fork = false;             ///< points.back () lies at a fork of the skeleton

  /** \brief Length of the polyline. */
  float length() const;
};

/** \brief Cumulative arc length at each vertex of \a polyline (0 at the first). */
Eigen::VectorXf arcLengths(const std::vector<Eigen::Vector3f>& polyline);

/** \brief Unit tangents at the vertices of \a polyline (central differences, one-sided at the ends). */
std::vector<Eigen::Vector3f> polylineTangents(const std::vector<Eigen::Vector3f>& polyline);

/** \brief The point at arc length \a s of a polyline with cumulative arc lengths \a arc; beyond
 *  either end it continues along the end segment (linear extrapolation along the end tangent). */
Eigen::Vector3f pointAtArcLength(const std::vector<Eigen::Vector3f>& polyline, const Eigen::VectorXf& arc, float s);

/** \brief \a branch resampled at equal arc length: vertices every \a step (the last interval is
 *  spread evenly, so both ends are kept); radii are interpolated linearly. */
MedialBranch resampleBranch(const MedialBranch& branch, float step);

/** \brief Local quadratic regression (a kernel smoother without the curvature bias of a weighted
 *  mean): for every s* of \a s_eval, the rows of \a values (one row per sample at \a s, weight \a w)
 *  are fitted by a quadratic in s around s* with Gaussian weights exp (-((s - s*) / bandwidth)^2),
 *  and the fit's value at s* is returned (one row per s*). Falls back to a linear, then a constant
 *  fit where the quadratic is ill-conditioned. */
Eigen::MatrixXf localQuadraticRegression(const Eigen::VectorXf& s, const Eigen::MatrixXf& values,
                                         const Eigen::VectorXf& w, float bandwidth, const Eigen::VectorXf& s_eval);

/** \brief Frames along an axis polyline (paper §3.1): T_i the tangent; N_i the average of the
 *  \a frame_neighbours (paper: K = 5) neighbouring curvature normals at the most curved vertex,
 *  carried to every other vertex by a rotation-minimising frame (double reflection), so that on a
 *  planar bend N_i is the averaged normal everywhere, on straight parts it is rotation-minimising,
 *  and it never flips; B_i = N_i x T_i. On a straight polyline the first N is the unit vector
 *  orthogonal to T_0 closest to the coordinate axis least aligned with T_0. */
void computeAxisFrames(const std::vector<Eigen::Vector3f>& polyline, int frame_neighbours,
                       std::vector<Eigen::Vector3f>& tangents, std::vector<Eigen::Vector3f>& normals,
                       std::vector<Eigen::Vector3f>& binormals);
}  // namespace pcl_decoration
