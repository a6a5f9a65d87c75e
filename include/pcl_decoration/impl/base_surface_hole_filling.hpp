#pragma once

#include <pcl_decoration/base_surface_hole_filling.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>

#include <vector>

namespace pcl_decoration
{
template <typename PointT>
void
BaseSurfaceHoleFilling<PointT>::fill(PointCloudOut& output)
{
  output.clear();
  chart_.clear();
  mean_spacing_ = 0.;
  const auto fail = [&](const std::string& message) {
    reportError("fill", message);
    output.clear();
    chart_.clear();
  };
  if (!initSurfaceCompute("fill"))
    return;
  // Every finite point of the scan, flagged background when it is one of the indices.
  std::vector<char> background(input_->size(), 0);
  for (const auto index : *indices_)
    if (index >= 0 && static_cast<std::size_t>(index) < input_->size())
      background[index] = 1;
  std::vector<std::size_t> finite;
  finite.reserve(input_->size());
  for (std::size_t k = 0; k < input_->size(); ++k)
    if (pcl::isFinite((*input_)[k]))
      finite.push_back(k);
  Eigen::Matrix2Xd chart(2, static_cast<Eigen::Index>(finite.size()));
  std::vector<char> is_background(finite.size());
  // Each point is projected on its own (any thread count gives the same coordinates).
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t f = 0; f < static_cast<std::ptrdiff_t>(finite.size()); ++f)
  {
    const Eigen::Vector3d c = chartCoordinates(this->limb_chart_, *surface_, static_cast<pcl::index_t>(finite[f]),
                                               (*input_)[finite[f]].getVector3fMap().template cast<double>());
    chart.col(f) = c.template head<2>();
    is_background[f] = background[finite[f]];
  }
  std::string error;
  if (!detail::fillChartHoles(*surface_, chart, is_background, parameters_, output, chart_, mean_spacing_, error))
    fail(error);
  deinitCompute();
}
}  // namespace pcl_decoration
