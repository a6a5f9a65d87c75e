#pragma once

#include <pcl_decoration/medial_axis_estimation.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>

#include <Eigen/Core>

template <typename PointT>
void
pcl_decoration::MedialAxisEstimation<PointT>::compute(AxisCloud& axis)
{
  axis.clear();
  branches_.clear();
  principal_ = -1;
  statistics_ = MedialAxisStatistics();
  if (!startCall("compute"))
    return;
  // The finite points of the indices, centred on their centroid (keeps float precision far from
  // the origin).
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::size_t finite = 0;
  for (const auto index : *indices_)
  {
    const PointT& point = (*input_)[index];
    if (pcl::isXYZFinite(point))
    {
      centroid += point.getVector3fMap().template cast<double>();
      ++finite;
    }
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr working(new pcl::PointCloud<pcl::PointXYZ>);
  if (finite > 0)
  {
    centroid /= static_cast<double>(finite);
    working->reserve(finite);
    for (const auto index : *indices_)
    {
      const PointT& point = (*input_)[index];
      if (pcl::isXYZFinite(point))
      {
        const Eigen::Vector3f local =
            (point.getVector3fMap().template cast<double>() - centroid).template cast<float>();
        working->push_back(pcl::PointXYZ(local.x(), local.y(), local.z()));
      }
    }
  }
  deinitCompute();

  if (!detail::estimateMedialAxis(working, parameters_, search_, branches_, principal_, statistics_, error_))
  {
    branches_.clear();
    principal_ = -1;
    reportError("compute", error_);
    return;
  }
  const Eigen::Vector3f offset = centroid.cast<float>();
  for (AxisCloud& branch : branches_)
  {
    for (AxisPoint& sample : branch)
      sample.getVector3fMap() += offset;
    branch.header = input_->header;
  }
  axis = branches_[principal_];
}
