#pragma once

#include <pcl_decoration/parameter_set.h>
#include <pcl_decoration/rectangular_surface_classification.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace pcl_decoration
{
template <typename PointT>
bool
RectangularSurfaceClassification<PointT>::prepareAxis(const AxisCloud& axis, std::vector<AxisFrame>& frames)
{
  if (axis.size() < 2)
    return reportError("compute", "The axis needs at least two samples (has " + std::to_string(axis.size()) + ").");
  const std::size_t n = axis.size();
  frames.assign(n, AxisFrame());
  for (std::size_t i = 0; i < n; ++i)
  {
    const AxisPoint& a = axis[i];
    if (!pcl::isFinite(a))
    {
      return reportError("compute", "Axis sample " + std::to_string(i) + " is not finite.");
    }
    frames[i].c = a.getVector3fMap().template cast<double>();
  }
  bool arc_length_valid = true;
  for (std::size_t i = 0; i < n; ++i)
  {
    const AxisPoint& a = axis[i];
    AxisFrame& f = frames[i];
    // Tangent: the sample's, else the direction of the polyline there.
    f.t = Eigen::Map<const Eigen::Vector3f>(a.tangent).template cast<double>();
    if (!f.t.allFinite() || f.t.norm() < 1e-12)
      f.t = frames[std::min(i + 1, n - 1)].c - frames[i > 0 ? i - 1 : 0].c;
    if (!f.t.allFinite() || f.t.norm() < 1e-12)
    {
      return reportError("compute", "Axis sample " + std::to_string(i) + " has no tangent.");
    }
    f.t.normalize();
    f.n = Eigen::Map<const Eigen::Vector3f>(a.normal).template cast<double>();
    f.n -= f.n.dot(f.t) * f.t;
    if (!f.n.allFinite() || f.n.norm() < 1e-6)
    {
      return reportError("compute", "Axis sample " + std::to_string(i) + " has no normal N_i across its tangent.");
    }
    f.n.normalize();
    // B_i = N_i x T_i (paper §3.1), keeping the handedness of the given binormal if it has one.
    f.b = f.n.cross(f.t);
    const Eigen::Vector3d given_b = Eigen::Map<const Eigen::Vector3f>(a.binormal).template cast<double>();
    if (given_b.allFinite() && given_b.dot(f.b) < 0.)
      f.b = -f.b;
    f.radius = std::isfinite(a.radius) && a.radius > 0.f ? a.radius : 0.;
    f.s = a.arc_length;
    if (!std::isfinite(a.arc_length) || (i > 0 && !(f.s > frames[i - 1].s)))
      arc_length_valid = false;
  }
  if (!arc_length_valid)
  {
    PCL_WARN("[pcl_decoration::%s::compute] The axis' arc_length is not increasing; using the polyline "
             "length instead.\n",
             getClassName().c_str());
    frames[0].s = 0.;
    for (std::size_t i = 1; i < n; ++i)
      frames[i].s = frames[i - 1].s + (frames[i].c - frames[i - 1].c).norm();
  }
  return true;
}

template <typename PointT>
Eigen::Vector2d
RectangularSurfaceClassification<PointT>::expandAlongAxis(const std::vector<AxisFrame>& frames, std::size_t i,
                                                          const Eigen::Vector3d& p) const
{
  const Eigen::Vector3d q = p - frames[i].c;
  const double along = q.dot(frames[i].t);
  const bool forward = along >= 0.;
  if ((forward && i + 1 == frames.size()) || (!forward && i == 0))
  {
    // Beyond an end: straight continuation of the end sample's tangent.
    return {frames[i].s + along, (q - along * frames[i].t).norm()};
  }
  const AxisFrame& a = frames[forward ? i : i - 1];
  const AxisFrame& b = frames[forward ? i + 1 : i];
  // Foot point c(tau) = c_a + tau (c_b - c_a) with (p - c(tau)) . T(tau) = 0, T(tau) = T_a + tau (T_b - T_a):
  // a quadratic A + B tau + C tau^2 = 0 on [0, 1].
  const Eigen::Vector3d dc = b.c - a.c;
  const Eigen::Vector3d dt = b.t - a.t;
  const Eigen::Vector3d qa = p - a.c;
  const double A = qa.dot(a.t);
  const double B = qa.dot(dt) - dc.dot(a.t);
  const double C = -dc.dot(dt);
  const double f1 = A + B + C;
  double tau;
  if (A * f1 > 0.)  // no sign change: the foot is at the nearer end
    tau = std::abs(A) <= std::abs(f1) ? 0. : 1.;
  else
  {
    const double linear = A == f1 ? 0. : A / (A - f1);
    tau = linear;
    const double disc = B * B - 4. * A * C;
    if (std::abs(C) > 1e-12 * std::abs(B) && disc >= 0.)
    {
      const double root = std::sqrt(disc);
      const double r1 = (-B + root) / (2. * C);
      const double r2 = (-B - root) / (2. * C);
      tau = std::abs(r1 - linear) <= std::abs(r2 - linear) ? r1 : r2;
    }
    tau = std::clamp(tau, 0., 1.);
  }
  const Eigen::Vector3d foot = a.c + tau * dc;
  return {a.s + tau * (b.s - a.s), (p - foot).norm()};
}

template <typename PointT>
void
RectangularSurfaceClassification<PointT>::findCorners(int m)
{
  corners_.assign(profiles_->rings.size() * static_cast<std::size_t>(m), -1);
  for (std::size_t i = 0; i < profiles_->rings.size(); ++i)
  {
    const Profile& ring = profiles_->rings[i];
    if (ring.l.empty())
      continue;
    for (int j = 0; j < m; ++j)
    {
      // Radial line j is at l = j P / m: the nearest samples in l are on either side of it.
      const float target = static_cast<float>(j * ring.period / m);
      const std::size_t after = std::lower_bound(ring.l.begin(), ring.l.end(), target) - ring.l.begin();
      const std::size_t before = (after + ring.size() - 1) % ring.size();
      const auto gap = [&](std::size_t r) {
        const double d = std::abs(static_cast<double>(ring.l[r]) - target);
        return std::min(d, ring.period - d);
      };
      const std::size_t next = after % ring.size();
      const std::size_t nearest = gap(before) <= gap(next) ? before : next;
      corners_[i * m + j] = ring.indices[nearest];
    }
  }
}

template <typename PointT>
void
RectangularSurfaceClassification<PointT>::locateOnAxis(const std::vector<AxisFrame>& frames, const LimbChart& chart,
                                                       SurfaceCloud& output, std::vector<double>& theta) const
{
  const std::size_t count = indices_->size();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  theta.assign(count, 0.);
  output.resize(count);
  // (Each point on its own: any thread count gives the same output.)
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pk = 0; pk < static_cast<std::ptrdiff_t>(count); ++pk)
  {
    const auto k = static_cast<std::size_t>(pk);
    RectangularSurfacePoint& out = output[k];
    const PointT& point = (*input_)[(*indices_)[k]];
    if (!pcl::isFinite(point))
    {
      out.ring = out.sector = -1;
      out.u_l = out.u_d = out.v_l = out.v_d = nan;
      continue;
    }
    const Eigen::Vector3d p = point.getVector3fMap().template cast<double>();
    const auto i = static_cast<std::size_t>(chart.getNearestSample((*indices_)[k]));
    const AxisFrame& f = frames[i];
    const Eigen::Vector3d q = p - f.c;
    const Eigen::Vector3d radial = q - q.dot(f.t) * f.t;
    double angle = std::atan2(radial.dot(f.b), radial.dot(f.n));
    if (angle < 0.)
      angle += 2. * M_PI;
    theta[k] = angle;
    const Eigen::Vector2d v = expandAlongAxis(frames, i, p);
    out.ring = static_cast<std::int32_t>(i);
    out.u_d = static_cast<float>(radial.norm());
    out.v_l = static_cast<float>(v[0]);
    out.v_d = static_cast<float>(v[1]);
  }
}

template <typename PointT>
void
RectangularSurfaceClassification<PointT>::compute(SurfaceCloud& output)
{
  output.clear();
  output.width = output.height = 0;
  profiles_ = std::make_shared<RectangularSurfaceProfiles>();
  corners_.clear();
  if (!startCall("compute"))
    return;
  if (indices_->empty())
  {
    reportError("compute", "The indices are empty.");
    deinitCompute();
    return;
  }
  const std::string invalid = detail::firstOutOfRange({{"sector_count", sector_count_, between(0, kMaxSectorCount)},
                                                       {"point_spacing", point_spacing_, finiteIn(atLeast(0))}});
  if (!invalid.empty())
  {
    reportError("compute", invalid);
    deinitCompute();
    return;
  }
  // The axis: the one set, else the chart's; the rings: the chart's nearest samples.
  const AxisCloudConstPtr axis = stageAxis();
  std::vector<AxisFrame> frames;
  if (!prepareAxis(axis ? *axis : AxisCloud(), frames))
  {
    deinitCompute();
    return;
  }
  std::string chart_error;
  const LimbChart::ConstPtr chart = stageChart(limb_chart_, *input_, *indices_, axis, chart_error);
  if (!chart)
  {
    reportError("compute", chart_error);
    deinitCompute();
    return;
  }
  // Pass 1: ring, angle and the distances of every finite point.
  const std::size_t count = indices_->size();
  std::vector<double> theta;
  locateOnAxis(frames, *chart, output, theta);
  // Ring radii R_i: the axis' radius, else the median distance of the ring's points.
  std::vector<double> axis_radii(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i)
    axis_radii[i] = frames[i].radius;
  double limb_radius = 0.;
  const std::vector<double> ring_radius = detail::ringRadii(axis_radii, output, limb_radius);

  // Sector count m: a strip about 4 point spacings wide unless set.
  // (A chart of its own is of these points; a given one may hold more.)
  double spacing = point_spacing_;
  if (spacing == 0.)
    spacing = chart != limb_chart_ ? chart->getPointSpacing() : estimatePointSpacing<PointT>(input_, *indices_);
  // (In double and clamped before the cast: a tiny given spacing must not overflow the count.)
  int m = sector_count_;
  if (m == 0)
    m = spacing > 0. && limb_radius > 0.
            ? static_cast<int>(std::lround(
                  std::clamp(2. * M_PI * limb_radius / (4. * spacing), 8., static_cast<double>(kMaxSectorCount))))
            : 8;

  // Pass 2: sectors and u_l.
  std::vector<double> ring_periods(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i)
    ring_periods[i] = 2. * M_PI * ring_radius[i];
  const double sector_angle = 2. * M_PI / m;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pk = 0; pk < static_cast<std::ptrdiff_t>(count); ++pk)
  {
    const auto k = static_cast<std::size_t>(pk);
    RectangularSurfacePoint& out = output[k];
    if (out.ring < 0)
      continue;
    out.sector = std::min(m - 1, static_cast<int>(theta[k] / sector_angle));
    out.u_l = static_cast<float>(theta[k] * ring_radius[out.ring]);
  }
  output.width = static_cast<std::uint32_t>(count);
  output.height = 1;
  output.is_dense = true;
  output.header = input_->header;

  makeRectangularSurfaceProfiles(output, *indices_, ring_periods, m, *profiles_);
  profiles_->point_spacing = spacing;
  findCorners(m);
  output.is_dense = profiles_->unassigned.empty();
  deinitCompute();
}
}  // namespace pcl_decoration
