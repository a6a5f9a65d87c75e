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
HeightRefinement<PointT>::segment (pcl::Indices& decoration)
{
  decoration.clear ();
  labels_.clear ();
  heights_.clear ();
  smoothed_.clear ();
  strays_.clear ();
  blobs_ = 0;
  error_.clear ();
  const auto fail = [&] (const std::string& message) {
    error_ = message;
    PCL_ERROR ("[pcl_decoration::%s::segment] %s\n", getClassName ().c_str (), message.c_str ());
    labels_.clear ();
    heights_.clear ();
    smoothed_.clear ();
    strays_.clear ();
  };
  if (!input_)
  {
    fail ("no input cloud");
    return;
  }
  if (!surface_ || surface_->empty ())
  {
    fail ("no base surface");
    return;
  }
  if (!initCompute ())
  {
    fail ("no usable input (empty cloud or indices)");
    return;
  }
  const std::size_t count = indices_->size ();
  if (!coordinates_.empty () && coordinates_.size () != count)
  {
    fail ("the coordinates have " + std::to_string (coordinates_.size ()) + " entries for " + std::to_string (count) +
          " points");
    deinitCompute ();
    return;
  }

  // Positions, chart coordinates and heights of the finite points.
  const float nan = std::numeric_limits<float>::quiet_NaN ();
  heights_.assign (count, nan);
  smoothed_.assign (count, nan);
  labels_.assign (count, 0);
  std::vector<std::size_t> entry;
  std::vector<Eigen::Vector3d> coordinates;
  entry.reserve (count);
  coordinates.reserve (count);
  double min_base_radius = std::numeric_limits<double>::max (), max_radius = 0.;
  for (std::size_t e = 0; e < count; ++e)
  {
    const PointT& p = (*input_)[(*indices_)[e]];
    if (!pcl::isFinite (p))
      continue;
    const Eigen::Vector3d c = coordinates_.empty () ? surface_->project (p.getVector3fMap ().template cast<double> ())
                                                    : coordinates_[e].template cast<double> ();
    if (!c.allFinite ())
      continue;
    const double rho = surface_->radius (c (0), c (1));
    min_base_radius = std::min (min_base_radius, rho);
    max_radius = std::max (max_radius, c (2));
    entry.push_back (e);
    coordinates.emplace_back (c (0), c (1), c (2) - rho);
  }
  const std::size_t n = entry.size ();
  Eigen::Matrix3Xf points (3, static_cast<Eigen::Index> (n));
  Eigen::Matrix2Xd chart (2, static_cast<Eigen::Index> (n));
  Eigen::VectorXd heights (static_cast<Eigen::Index> (n));
  std::vector<int> position (input_->size (), -1);
  for (std::size_t f = 0; f < n; ++f)
  {
    const Eigen::Index col = static_cast<Eigen::Index> (f);
    points.col (col) = (*input_)[(*indices_)[entry[f]]].getVector3fMap ();
    chart.col (col) = coordinates[f].head<2> ();
    heights (col) = coordinates[f] (2);
    position[(*indices_)[entry[f]]] = static_cast<int> (f);
  }
  std::vector<char> seeds (n, 0);
  if (seeds_)
    for (const auto index : *seeds_)
      if (index >= 0 && static_cast<std::size_t> (index) < input_->size () && position[index] >= 0)
        seeds[position[index]] = 1;

  std::vector<std::uint32_t> labels;
  std::vector<float> smoothed;
  std::vector<char> strays;
  std::string error;
  blobs_ = detail::refineByHeight (points, chart, heights, min_base_radius,
                                   detail::chartClearance (*surface_, max_radius), seeds, surface_->getRadius (),
                                   surface_->getNoiseLevel (), parameters_, labels, smoothed, strays, error);
  if (blobs_ < 0)
  {
    blobs_ = 0;
    fail (error);
    deinitCompute ();
    return;
  }
  for (std::size_t f = 0; f < n; ++f)
  {
    heights_[entry[f]] = static_cast<float> (heights (static_cast<Eigen::Index> (f)));
    smoothed_[entry[f]] = smoothed[f];
    labels_[entry[f]] = labels[f];
    if (labels[f])
      decoration.push_back ((*indices_)[entry[f]]);
    if (strays[f])
      strays_.push_back ((*indices_)[entry[f]]);
  }
  std::sort (decoration.begin (), decoration.end ());
  std::sort (strays_.begin (), strays_.end ());
  deinitCompute ();
}
}  // namespace pcl_decoration
