#pragma once
/**
 * \file ball_maximum.h
 * \brief The largest value carried by the points within a radius of a query point, found exactly
 *        on a uniform grid (for the peak rule of TemplateDecorationSegmentation: a radius search
 *        listed every point of the ball only for its largest value).
 */

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <vector>

namespace pcl_decoration
{
namespace detail
{
/** \brief Points with a value each, sorted into cubic cells and, within a cell, by decreasing
 *  value: a query reads a cell only down to the best value found so far, and stops at its first
 *  point within the radius. "Within" is as in pcl::KdTreeFLANN::radiusSearch: the squared distance,
 *  summed in float as (dx^2 + dy^2) + dz^2, below the float of radius^2. */
class BallMaximum
{
public:
  /** \brief \a values[j] belongs to column j of \a points (all finite). A radius that is not
   *  positive and finite (or values that do not match the points) hold no point: every query
   *  then returns its floor. */
  BallMaximum(const Eigen::Matrix3Xf& points, const std::vector<float>& values, double radius);

  /** \brief The largest of \a floor and the values of the points within the radius of \a query
   *  (finite). */
  float maximum(const Eigen::Vector3f& query, float floor) const;

private:
  long cellCoordinate(float x, int axis) const;

  Eigen::Vector3d lowest_ = Eigen::Vector3d::Zero();
  double side_ = 1.;
  std::array<long, 3> dims_{{1, 1, 1}};
  long reach_ = 1;                  ///< cells to visit on each side of the query's cell
  float limit_ = 0.f;               ///< the float of radius^2
  float top_ = 0.f;                 ///< the largest value of all (a query at or above it is done)
  std::vector<std::size_t> start_;  ///< cell c holds the sorted points [start_[c], start_[c + 1])
  Eigen::Matrix3Xf points_;
  std::vector<float> values_;
};
}  // namespace detail
}  // namespace pcl_decoration
