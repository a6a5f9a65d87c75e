#pragma once

#include <pcl_decoration/decoration_solid.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <vector>

namespace pcl_decoration
{
template <typename PointT>
void
DecorationSolid<PointT>::project(const pcl::Indices& indices, Eigen::Matrix3Xd& points, Eigen::Matrix3Xd& chart) const
{
  std::vector<pcl::index_t> finite;
  finite.reserve(indices.size());
  for (const auto index : indices)
    if (index >= 0 && static_cast<std::size_t>(index) < input_->size() && pcl::isFinite((*input_)[index]))
      finite.push_back(index);
  points.resize(3, static_cast<Eigen::Index>(finite.size()));
  chart.resize(3, static_cast<Eigen::Index>(finite.size()));
  // Each point on its own: any thread count gives the same coordinates.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(finite.size()); ++k)
  {
    const Eigen::Vector3d p = (*input_)[finite[k]].getVector3fMap().template cast<double>();
    const Eigen::Vector3d c = chartCoordinates(this->limb_chart_, *surface_, finite[k], p);
    points.col(k) = p;
    chart.col(k) = Eigen::Vector3d(c(0), c(1), c(2) - surface_->radius(c(0), c(1)));
  }
}

template <typename PointT>
void
DecorationSolid<PointT>::compute(pcl::PointCloud<pcl::PointNormal>& cloud, pcl::PolygonMesh& mesh)
{
  cloud.clear();
  mesh = pcl::PolygonMesh();
  info_ = DecorationSolidInfo();
  const auto fail = [&](const std::string& message) {
    reportError("compute", message);
    cloud.clear();
    mesh = pcl::PolygonMesh();
  };
  if (!initSurfaceCompute("compute"))
    return;
  Eigen::Matrix3Xd part, part_chart, around, around_chart;
  project(*indices_, part, part_chart);
  if (surrounding_ && part.cols() > 0)
  {
    // Only the surrounding points near the part can reach its rim cells: those in its bounding box
    // widened by a quarter radius (and by the rim, when the cells are given).
    const double margin =
        std::max(0.25 * surface_->getRadius(), (parameters_.rim_cells + 2) * std::max(parameters_.cell_size, 0.));
    const Eigen::Vector3d lo = part.rowwise().minCoeff().array() - margin;
    const Eigen::Vector3d hi = part.rowwise().maxCoeff().array() + margin;
    pcl::Indices near;
    for (const auto index : *surrounding_)
      if (index >= 0 && static_cast<std::size_t>(index) < input_->size())
      {
        const Eigen::Vector3d p = (*input_)[index].getVector3fMap().template cast<double>();
        if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all())
          near.push_back(index);
      }
    project(near, around, around_chart);
  }
  std::string error;
  if (!detail::buildDecorationSolid(*surface_, part, part_chart, around_chart, parameters_, cloud, mesh, info_, error))
    fail(error);
  deinitCompute();
}
}  // namespace pcl_decoration
