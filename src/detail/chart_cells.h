#pragma once
/**
 * \file chart_cells.h
 * \brief Cells of a limb's chart (s, theta) keyed in one way, for the sampled height refinement's
 *        density estimate and its sample. Private to the library: not installed.
 */

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace pcl_decoration
{
namespace detail
{
/** \brief Cells of a chart (s, theta): \a side long along s from the chart's lowest s, and a whole
 *  number of them around, each about \a side of arc at \a radius. Cell (i_s, i_theta) has the key
 *  i_s * around + i_theta. */
struct ChartCells
{
  double s_min, side, radius;
  long around;
  double arc;  ///< arc length of a cell around at the radius

  ChartCells(const Eigen::Matrix2Xd& chart, double radius, double side)
    : s_min(chart.row(0).minCoeff()), side(side), radius(radius),
      around(std::max(1l, std::lround(2. * M_PI * radius / side))),
      arc(2. * M_PI * radius / static_cast<double>(around))
  {}

  /** \brief The fractional cell coordinates of chart column \a i: along s and around. */
  Eigen::Vector2d
  position(const Eigen::Matrix2Xd& chart, Eigen::Index i) const
  {
    return {(chart(0, i) - s_min) / side, chart(1, i) * radius / arc};
  }

  /** \brief The key of the cell at fractional coordinates \a f (the column clamped: an angle that
   *  rounds to a whole turn lies in the last column). */
  long
  key(const Eigen::Vector2d& f) const
  {
    return static_cast<long>(std::floor(f(0))) * around +
           std::clamp(static_cast<long>(std::floor(f(1))), 0l, around - 1);
  }
};
}  // namespace detail
}  // namespace pcl_decoration
