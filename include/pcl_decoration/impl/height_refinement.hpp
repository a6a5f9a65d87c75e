#pragma once

#include <pcl_decoration/height_refinement.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_decoration
{
template <typename PointT>
void
HeightRefinement<PointT>::segment(pcl::Indices& decoration)
{
  decoration.clear();
  labels_.clear();
  heights_.clear();
  smoothed_.clear();
  strays_.clear();
  blobs_ = 0;
  error_.clear();
  const auto fail = [&](const std::string& message) {
    reportError("segment", message);
    labels_.clear();
    heights_.clear();
    smoothed_.clear();
    strays_.clear();
  };
  if (!initSurfaceCompute("segment"))
    return;
  const std::size_t count = indices_->size();
  if (!coordinates_.empty() && coordinates_.size() != count)
  {
    fail("the coordinates have " + std::to_string(coordinates_.size()) + " entries for " + std::to_string(count) +
         " points");
    deinitCompute();
    return;
  }

  // Positions, chart coordinates and heights of the finite points.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  heights_.assign(count, nan);
  smoothed_.assign(count, nan);
  labels_.assign(count, 0);
  // Chart position, height and base radius of each point (NaN where unusable), each on its own.
  detail::HugePageVector<Eigen::Vector4d> located(count);  // 32 bytes a point, filled once
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pe = 0; pe < static_cast<std::ptrdiff_t>(count); ++pe)
  {
    const auto e = static_cast<std::size_t>(pe);
    located[e].setConstant(std::numeric_limits<double>::quiet_NaN());
    const PointT& p = (*input_)[(*indices_)[e]];
    if (!pcl::isFinite(p))
      continue;
    const Eigen::Vector3d c = coordinates_.empty() ? surface_->project(p.getVector3fMap().template cast<double>())
                                                   : coordinates_[e].template cast<double>();
    if (c.allFinite())
    {
      const double rho = surface_->radius(c(0), c(1));
      located[e] << c(0), c(1), c(2), rho;
    }
  }
  std::vector<std::size_t> entry;
  entry.reserve(count);
  double min_base_radius = std::numeric_limits<double>::max(), max_radius = 0.;
  for (std::size_t e = 0; e < count; ++e)
    if (located[e].allFinite())
    {
      entry.push_back(e);
      min_base_radius = std::min(min_base_radius, located[e](3));
      max_radius = std::max(max_radius, located[e](2));
    }
  const std::size_t n = entry.size();
  // Where the limb ends in a closed shape (a foot, a fist) the base radius comes near zero, or below
  // it where the spline overshoots at the tip: the chart grid's columns are sized at a twentieth of
  // R at least (the neighbour search stays exact wherever the base is wider than that).
  min_base_radius = std::max(min_base_radius, 0.05 * surface_->getRadius());
  // Strays past the base surface's ends (its fit leaves a far tail out) sit in the chart at most
  // two knot intervals beyond them: a chart as long as its farthest stray made every cell as large
  // (four strays up to 1.8e5 R off made the 90k arm's refinement 30 times slower). Chart distances
  // only shrink, so the neighbour search stays exact; the heights keep the true coordinates.
  const double knot = (surface_->getMaxS() - surface_->getMinS()) / surface_->getIntervalsS();
  const double chart_lo = surface_->getMinS() - 2. * knot, chart_hi = surface_->getMaxS() + 2. * knot;
  Eigen::Matrix2Xd chart(2, static_cast<Eigen::Index>(n));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pf = 0; pf < static_cast<std::ptrdiff_t>(n); ++pf)
  {
    const Eigen::Vector4d& c = located[entry[static_cast<std::size_t>(pf)]];
    chart.col(pf) << std::clamp(c(0), chart_lo, chart_hi), c(1);
  }
  // The entries in a spatial order, so that the neighbour search, the smoothing and the strips read
  // neighbours near in memory (the indices' order need not be spatial); arrival keeps each one's
  // place in the indices' order, for what must not depend on the order.
  const std::vector<int> arrival = detail::chartCellOrder(chart, min_base_radius, 16.);
  chart = chart(Eigen::all, arrival).eval();
  {
    std::vector<std::size_t> placed(n);
    for (std::size_t f = 0; f < n; ++f)
      placed[f] = entry[static_cast<std::size_t>(arrival[f])];
    entry.swap(placed);
  }
  Eigen::Matrix3Xf points(3, static_cast<Eigen::Index>(n));
  Eigen::VectorXd heights(static_cast<Eigen::Index>(n));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pf = 0; pf < static_cast<std::ptrdiff_t>(n); ++pf)
  {
    const auto f = static_cast<std::size_t>(pf);
    points.col(pf) = (*input_)[(*indices_)[entry[f]]].getVector3fMap();
    heights(pf) = located[entry[f]](2) - located[entry[f]](3);
  }
  // Serial: repeated indices keep their last entry in the indices' order.
  std::vector<int> position(input_->size(), -1), place(n);
  for (std::size_t f = 0; f < n; ++f)
    place[static_cast<std::size_t>(arrival[f])] = static_cast<int>(f);
  for (const int f : place)
    position[(*indices_)[entry[static_cast<std::size_t>(f)]]] = f;
  std::vector<char> seeds(n, 0);
  if (seeds_)
    for (const auto index : *seeds_)
      if (index >= 0 && static_cast<std::size_t>(index) < input_->size() && position[index] >= 0)
        seeds[position[index]] = 1;

  // Where the noise exceeds the spacing, the neighbours are searched with the heights scaled down.
  const double weight = parameters_.height_weight > 0.
                            ? parameters_.height_weight
                            : detail::defaultHeightWeight(chart, surface_->getRadius(), surface_->getNoiseLevel());
  const Eigen::Matrix3Xf lowered =
      weight < 1. ? detail::loweredPositions(*surface_, points, chart, heights, weight) : Eigen::Matrix3Xf();

  std::vector<std::uint32_t> labels;
  std::vector<float> smoothed;
  std::vector<char> strays;
  std::string error;
  blobs_ = detail::refineByHeight(*surface_, points, weight < 1. ? lowered : points, chart, heights, min_base_radius,
                                  detail::chartClearance(*surface_, max_radius), seeds, arrival, surface_->getRadius(),
                                  surface_->getNoiseLevel(), parameters_, labels, smoothed, strays, error);
  if (blobs_ < 0)
  {
    blobs_ = 0;
    fail(error);
    deinitCompute();
    return;
  }
  for (std::size_t f = 0; f < n; ++f)
  {
    heights_[entry[f]] = static_cast<float>(heights(static_cast<Eigen::Index>(f)));
    smoothed_[entry[f]] = smoothed[f];
    labels_[entry[f]] = labels[f];
    if (labels[f])
      decoration.push_back((*indices_)[entry[f]]);
    if (strays[f])
      strays_.push_back((*indices_)[entry[f]]);
  }
  std::sort(decoration.begin(), decoration.end());
  std::sort(strays_.begin(), strays_.end());
  deinitCompute();
}
}  // namespace pcl_decoration
