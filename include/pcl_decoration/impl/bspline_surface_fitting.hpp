#pragma once

#include <pcl_decoration/bspline_surface_fitting.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_decoration
{
template <typename PointT>
void
BSplineSurfaceFitting<PointT>::compute(BSplineSurface& surface)
{
  surface = BSplineSurface();
  heights_.clear();
  inliers_.clear();
  rounds_ = 0;
  const auto fail = [&](const std::string& message) {
    reportError("compute", message);
    surface = BSplineSurface();
    heights_.clear();
    inliers_.clear();
  };
  if (!startCall("compute"))
    return;
  const AxisCloudConstPtr axis = stageAxis();
  if (!axis || !surface.setAxis(*axis))
  {
    fail("no usable axis (needs at least two finite samples with frames)");
    deinitCompute();
    return;
  }
  std::string chart_error;
  const LimbChart::ConstPtr chart = stageChart(limb_chart_, *input_, *indices_, axis, chart_error);
  if (!chart)
  {
    fail(chart_error);
    deinitCompute();
    return;
  }

  // The chart's coordinates of the finite points.
  std::vector<char> masked(input_->size(), 0);
  if (mask_)
    for (const auto index : *mask_)
      if (index >= 0 && static_cast<std::size_t>(index) < input_->size())
        masked[index] = 1;
  const std::size_t count = indices_->size();
  std::vector<std::size_t> finite;
  std::vector<Eigen::Vector3d> charted;
  finite.reserve(count);
  charted.reserve(count);
  for (std::size_t k = 0; k < count; ++k)
    if (const Eigen::Vector3f x = chart->getCoordinates((*indices_)[k]); x.allFinite())
    {
      finite.push_back(k);
      charted.push_back(x.template cast<double>());
    }
  Eigen::Matrix3Xd c(3, static_cast<Eigen::Index>(finite.size()));
  std::vector<char> excluded(finite.size());
  for (std::size_t f = 0; f < finite.size(); ++f)
  {
    c.col(static_cast<Eigen::Index>(f)) = charted[f];
    excluded[f] = masked[(*indices_)[finite[f]]];
  }
  Eigen::VectorXd heights, weights;
  std::string error;
  if (!detail::fitBaseSurface(c, excluded, parameters_, surface, heights, weights, rounds_, error))
  {
    fail(error);
    deinitCompute();
    return;
  }
  heights_.assign(count, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t f = 0; f < finite.size(); ++f)
  {
    heights_[finite[f]] = static_cast<float>(heights(static_cast<Eigen::Index>(f)));
    if (weights(static_cast<Eigen::Index>(f)) > 0.)
      inliers_.push_back((*indices_)[finite[f]]);
  }
  std::sort(inliers_.begin(), inliers_.end());
  deinitCompute();
}
}  // namespace pcl_decoration
