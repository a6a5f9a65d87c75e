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
detail::HugePageVector<Eigen::Vector4d>
HeightRefinement<PointT>::locatedPoints() const
{
  const std::size_t count = indices_->size();
  detail::HugePageVector<Eigen::Vector4d> located(count);  // 32 bytes a point, filled once
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pe = 0; pe < static_cast<std::ptrdiff_t>(count); ++pe)
  {
    const auto e = static_cast<std::size_t>(pe);
    located[e].setConstant(std::numeric_limits<double>::quiet_NaN());
    const PointT& p = (*input_)[(*indices_)[e]];
    if (!pcl::isFinite(p))
      continue;
    const Eigen::Vector3d c =
        chartCoordinates(this->limb_chart_, *surface_, (*indices_)[e], p.getVector3fMap().template cast<double>());
    if (c.allFinite())
    {
      const double rho = surface_->radius(c(0), c(1));
      located[e] << c(0), c(1), c(2), rho;
    }
  }
  return located;
}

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
  std::string chart_error;
  if (this->limb_chart_ && !stageChart(this->limb_chart_, *input_, *indices_, nullptr, chart_error))
  {
    fail(chart_error);
    deinitCompute();
    return;
  }

  // Positions, chart coordinates and heights of the finite points.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  heights_.assign(count, nan);
  smoothed_.assign(count, nan);
  labels_.assign(count, 0);
  const detail::HugePageVector<Eigen::Vector4d> located = locatedPoints();
  const detail::ChartEntries arranged = detail::arrangeOnChart(*surface_, located);
  const std::vector<std::size_t>& entry = arranged.entry;
  const Eigen::Matrix2Xd& chart = arranged.chart;
  const std::vector<int>& arrival = arranged.arrival;
  const double min_base_radius = arranged.min_base_radius, max_radius = arranged.max_radius;
  const std::size_t n = entry.size();
  Eigen::Matrix3Xf points(3, static_cast<Eigen::Index>(n));
  Eigen::VectorXd heights(static_cast<Eigen::Index>(n));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pf = 0; pf < static_cast<std::ptrdiff_t>(n); ++pf)
  {
    const auto f = static_cast<std::size_t>(pf);
    points.col(pf) = (*input_)[(*indices_)[entry[f]]].getVector3fMap();
    heights(pf) = located[entry[f]](2) - located[entry[f]](3);
  }
  const std::vector<char> seeds =
      seeds_ ? detail::seedFlags(*indices_, input_->size(), arranged, *seeds_) : std::vector<char>(n, 0);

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
