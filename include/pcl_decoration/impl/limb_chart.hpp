#pragma once

#include <pcl_decoration/limb_chart.h>

#include <pcl/common/point_tests.h>

#include <numeric>
#include <string>

namespace pcl_decoration
{
template <typename PointT>
bool
LimbChart::compute(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices, const AxisCloud::ConstPtr& axis)
{
  axis_ = axis;
  pcl::Indices charted;
  charted.reserve(indices.size());
  for (const auto index : indices)
    if (index >= 0 && static_cast<std::size_t>(index) < cloud.size() && pcl::isFinite(cloud[index]))
      charted.push_back(index);
  Eigen::Matrix3Xf positions(3, static_cast<Eigen::Index>(charted.size()));
  for (Eigen::Index c = 0; c < positions.cols(); ++c)
    positions.col(c) = cloud[charted[static_cast<std::size_t>(c)]].getVector3fMap();
  return chartPoints(positions, charted, cloud.size());
}

template <typename PointT>
bool
LimbChart::compute(const pcl::PointCloud<PointT>& cloud, const AxisCloud::ConstPtr& axis)
{
  pcl::Indices all(cloud.size());
  std::iota(all.begin(), all.end(), 0);
  return compute(cloud, all, axis);
}

template <typename PointT>
LimbChart::ConstPtr
stageChart(const LimbChart::ConstPtr& given, const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices,
           const LimbChart::AxisCloud::ConstPtr& axis, std::string& error)
{
  error.clear();
  if (!given)
  {
    const LimbChart::Ptr own(new LimbChart);
    if (own->compute(cloud, indices, axis))
      return own;
    error = own->getErrorMessage();
    return nullptr;
  }
  if (given->getCloudSize() != cloud.size())
  {
    error = "the limb chart is of a cloud of " + std::to_string(given->getCloudSize()) + " points, not " +
            std::to_string(cloud.size());
    return nullptr;
  }
  if (axis && axis != given->getAxis())
  {
    error = "the limb chart is of another axis than the one set";
    return nullptr;
  }
  for (const auto index : indices)
    if (index >= 0 && static_cast<std::size_t>(index) < cloud.size() && pcl::isFinite(cloud[index]) &&
        !given->contains(index))
    {
      error = "the limb chart does not hold point " + std::to_string(index);
      return nullptr;
    }
  return given;
}
}  // namespace pcl_decoration
