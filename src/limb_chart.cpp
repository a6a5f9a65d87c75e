/**
 * \file limb_chart.cpp
 * \brief The core of LimbChart (limb_chart.h): the nearest axis sample of each point, its
 *        coordinates around the axis and the point spacing.
 */

#include <pcl_decoration/limb_chart.h>
#include <pcl_decoration/point_spacing.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_decoration
{
Eigen::Vector3f
LimbChart::getCoordinates(pcl::index_t index) const
{
  if (!contains(index) || coordinates_.empty())
    return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  return coordinates_[static_cast<std::size_t>(index)];
}

bool
LimbChart::fail(const std::string& message)
{
  error_ = message;
  frames_ = BSplineSurface();
  centres_.resize(3, 0);
  spheres_.clear();
  nearest_.clear();
  coordinates_.clear();
  spacing_ = 0.;
  return false;
}

namespace
{
/** \brief Whether every sample of \a axis has a finite tangent of positive length and a finite
 *  normal: the frames the coordinates are measured in (BSplineSurface::setAxis checks the rest). */
bool
hasFrames(const pcl::PointCloud<AxisPoint>& axis)
{
  for (const AxisPoint& a : axis)
  {
    const Eigen::Map<const Eigen::Vector3f> t(a.tangent), n(a.normal);
    if (!t.allFinite() || !(t.norm() > 0.f) || !n.allFinite())
      return false;
  }
  return true;
}
}  // namespace

bool
LimbChart::chartPoints(const Eigen::Matrix3Xf& positions, const pcl::Indices& charted, std::size_t cloud_size)
{
  error_.clear();
  if (!axis_ || axis_->size() < 2)
    return fail("The axis needs at least two samples (has " + std::to_string(axis_ ? axis_->size() : 0) + ").");
  const std::size_t samples = axis_->size();
  centres_.resize(3, static_cast<Eigen::Index>(samples));
  for (std::size_t i = 0; i < samples; ++i)
  {
    const Eigen::Vector3d c = (*axis_)[i].getVector3fMap().cast<double>();
    if (!c.allFinite())
      return fail("Axis sample " + std::to_string(i) + " is not finite.");
    centres_.col(static_cast<Eigen::Index>(i)) = c;
  }
  frames_ = BSplineSurface();
  if (hasFrames(*axis_))
    frames_.setAxis(*axis_);
  // Bounding spheres of runs of about sqrt(n) samples: the search skips the runs that cannot hold
  // the nearest sample.
  run_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(samples)))));
  spheres_.clear();
  for (std::size_t start = 0; start < samples; start += run_)
  {
    const auto first = static_cast<Eigen::Index>(start);
    const auto end = static_cast<Eigen::Index>(std::min(samples, start + run_));
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (Eigen::Index i = first; i < end; ++i)
      centre += centres_.col(i);
    centre /= static_cast<double>(end - first);
    double radius = 0.;
    for (Eigen::Index i = first; i < end; ++i)
      radius = std::max(radius, (centres_.col(i) - centre).norm());
    spheres_.emplace_back(centre.x(), centre.y(), centre.z(), radius);
  }

  nearest_.assign(cloud_size, -1);
  const bool framed = hasCoordinates();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  coordinates_.assign(framed ? cloud_size : 0, Eigen::Vector3f::Constant(nan));
  // (Each point on its own: any thread count gives the same chart.)
#pragma omp parallel
  {
    std::vector<double> bounds;
#pragma omp for schedule(static)
    for (std::ptrdiff_t pc = 0; pc < static_cast<std::ptrdiff_t>(charted.size()); ++pc)
    {
      const auto index = static_cast<std::size_t>(charted[static_cast<std::size_t>(pc)]);
      const Eigen::Vector3d p = positions.col(pc).cast<double>();
      const int i = nearestSample(p, bounds);
      nearest_[index] = i;
      if (framed)
      {
        const Eigen::Vector3d c = frames_.project(p, i);
        if (c.allFinite())
          coordinates_[index] = c.cast<float>();
      }
    }
  }
  spacing_ = charted.size() < 2 ? 0. : detail::medianNearestSpacing(positions, 2000);
  return true;
}

int
LimbChart::nearestSample(const Eigen::Vector3d& p, std::vector<double>& bounds) const
{
  // A lower bound of the distance to the samples of each run; the most promising run is scanned
  // first, then every run that may still hold a nearer sample. Ties go to the lower index.
  const std::size_t runs = spheres_.size();
  std::size_t first = 0;
  double first_bound = std::numeric_limits<double>::infinity();
  bounds.resize(runs);
  for (std::size_t k = 0; k < runs; ++k)
  {
    bounds[k] = std::max(0., (p - spheres_[k].head<3>()).norm() - spheres_[k][3]);
    if (bounds[k] < first_bound)
    {
      first_bound = bounds[k];
      first = k;
    }
  }
  Eigen::Index best = 0;
  double best_sqr = std::numeric_limits<double>::infinity();
  const auto scan = [&](std::size_t k) {
    const auto end = static_cast<Eigen::Index>(std::min<std::size_t>(centres_.cols(), (k + 1) * run_));
    for (auto i = static_cast<Eigen::Index>(k * run_); i < end; ++i)
    {
      const double sqr = (p - centres_.col(i)).squaredNorm();
      if (sqr < best_sqr || (sqr == best_sqr && i < best))
      {
        best_sqr = sqr;
        best = i;
      }
    }
  };
  scan(first);
  for (std::size_t k = 0; k < runs; ++k)
    if (k != first && bounds[k] * bounds[k] <= best_sqr)
      scan(k);
  return static_cast<int>(best);
}
}  // namespace pcl_decoration
