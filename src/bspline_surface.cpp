#include <pcl_decoration/bspline_surface.h>

#include <pcl/console/print.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_decoration
{
namespace
{
constexpr double kTwoPi = 2. * M_PI;

/** \brief The four uniform cubic B-spline basis values at local parameter u in [0, 1]. */
Eigen::Vector4d
cubicBasis(double u)
{
  const double v = 1. - u, u2 = u * u, u3 = u2 * u;
  return Eigen::Vector4d(v * v * v, 3. * u3 - 6. * u2 + 4., -3. * u3 + 3. * u2 + 3. * u + 1., u3) / 6.;
}

}  // namespace

bool
BSplineSurface::setAxis(const pcl::PointCloud<AxisPoint>& axis)
{
  if (axis.size() < 2)
  {
    PCL_ERROR("[pcl_decoration::BSplineSurface::setAxis] The axis needs at least two samples (has %zu).\n",
              axis.size());
    return false;
  }
  std::vector<Frame> frames(axis.size());
  double s = 0.;
  for (std::size_t i = 0; i < axis.size(); ++i)
  {
    Frame& f = frames[i];
    f.c = axis[i].getVector3fMap().cast<double>();
    f.t = Eigen::Map<const Eigen::Vector3f>(axis[i].tangent).cast<double>();
    f.n = Eigen::Map<const Eigen::Vector3f>(axis[i].normal).cast<double>();
    f.b = Eigen::Map<const Eigen::Vector3f>(axis[i].binormal).cast<double>();
    if (!f.c.allFinite() || !f.t.allFinite() || !f.n.allFinite() || !(f.t.norm() > 0.))
    {
      PCL_ERROR("[pcl_decoration::BSplineSurface::setAxis] Axis sample %zu is not finite.\n", i);
      return false;
    }
    // Orthonormal frame, keeping the stored binormal's orientation (B = N x T by the convention).
    f.t.normalize();
    f.n -= f.n.dot(f.t) * f.t;
    if (!(f.n.norm() > 0.))
    {
      PCL_ERROR("[pcl_decoration::BSplineSurface::setAxis] Axis sample %zu has a degenerate frame.\n", i);
      return false;
    }
    f.n.normalize();
    const Eigen::Vector3d b = f.n.cross(f.t);
    f.b = (f.b.allFinite() && f.b.dot(b) < 0.) ? -b : b;
    if (i > 0)
      s += (f.c - frames[i - 1].c).norm();
    f.s = s;
  }
  frames_ = std::move(frames);
  centres_.resize(3, static_cast<Eigen::Index>(frames_.size()));
  for (std::size_t i = 0; i < frames_.size(); ++i)
    centres_.col(static_cast<Eigen::Index>(i)) = frames_[i].c;
  coefficients_.resize(0);
  intervals_s_ = intervals_theta_ = 0;
  return true;
}

int
BSplineSurface::nearestSample(const Eigen::Vector3d& p) const
{
  Eigen::Index best = 0;
  (centres_.colwise() - p).colwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

double
BSplineSurface::footArcLength(const Eigen::Vector3d& p, std::size_t i) const
{
  const Eigen::Vector3d q = p - frames_[i].c;
  const double along = q.dot(frames_[i].t);
  const bool forward = along >= 0.;
  if ((forward && i + 1 == frames_.size()) || (!forward && i == 0))
    return frames_[i].s + along;  // beyond an end: straight continuation
  const Frame& a = frames_[forward ? i : i - 1];
  const Frame& b = frames_[forward ? i + 1 : i];
  // (p - c(tau)) . T(tau) = 0 with c, T linear in tau: Newton from the linear estimate.
  const Eigen::Vector3d dc = b.c - a.c, dt = b.t - a.t, qa = p - a.c;
  const double f0 = qa.dot(a.t), f1 = (p - b.c).dot(b.t);
  if (f0 * f1 > 0.)
    return std::abs(f0) <= std::abs(f1) ? a.s : b.s;
  double tau = f0 == f1 ? 0. : f0 / (f0 - f1);
  for (int step = 0; step < 3; ++step)
  {
    const double f = (qa - tau * dc).dot(a.t + tau * dt);
    const double df = -dc.dot(a.t + tau * dt) + (qa - tau * dc).dot(dt);
    if (!(std::abs(df) > 0.))
      break;
    tau = std::clamp(tau - f / df, 0., 1.);
  }
  return a.s + tau * (b.s - a.s);
}

Eigen::Vector3d
BSplineSurface::centre(double s, Eigen::Matrix3d& frame) const
{
  const auto upper =
      std::upper_bound(frames_.begin(), frames_.end(), s, [](double value, const Frame& f) { return value < f.s; });
  if (upper == frames_.begin() || upper == frames_.end())
  {
    const Frame& f = upper == frames_.begin() ? frames_.front() : frames_.back();
    frame << f.t, f.n, f.b;
    return f.c + (s - f.s) * f.t;
  }
  const Frame& b = *upper;
  const Frame& a = *(upper - 1);
  const double tau = b.s > a.s ? (s - a.s) / (b.s - a.s) : 0.;
  const Eigen::Vector3d t = (a.t + tau * (b.t - a.t)).normalized();
  Eigen::Vector3d n = a.n + tau * (b.n - a.n);
  n = (n - n.dot(t) * t).normalized();
  const Eigen::Vector3d nb = n.cross(t);
  frame << t, n, (nb.dot(a.b) < 0. ? -nb : nb);
  return a.c + tau * (b.c - a.c);
}

Eigen::Vector3d
BSplineSurface::project(const Eigen::Vector3d& p, int nearest) const
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (frames_.empty() || !p.allFinite())
    return Eigen::Vector3d(nan, nan, nan);
  const std::size_t i = nearest >= 0 && static_cast<std::size_t>(nearest) < frames_.size()
                            ? static_cast<std::size_t>(nearest)
                            : static_cast<std::size_t>(nearestSample(p));
  const double s = footArcLength(p, i);
  Eigen::Matrix3d frame;
  const Eigen::Vector3d q = p - centre(s, frame);
  const Eigen::Vector3d radial = q - q.dot(frame.col(0)) * frame.col(0);
  double theta = std::atan2(radial.dot(frame.col(2)), radial.dot(frame.col(1)));
  if (theta < 0.)
    theta += kTwoPi;
  return Eigen::Vector3d(s, theta >= kTwoPi ? 0. : theta, radial.norm());
}

void
BSplineSurface::setGrid(double s_min, double s_max, int intervals_s, int intervals_theta, double radius)
{
  s_min_ = s_min;
  s_max_ = s_max > s_min ? s_max : s_min + 1.;
  intervals_s_ = std::max(1, intervals_s);
  intervals_theta_ = std::max(3, intervals_theta);
  coefficients_ = Eigen::VectorXd::Constant((intervals_s_ + 3) * intervals_theta_, radius);
}

void
BSplineSurface::setCoefficients(const Eigen::VectorXd& coefficients)
{
  if (coefficients.size() != (intervals_s_ + 3) * intervals_theta_)
  {
    PCL_ERROR("[pcl_decoration::BSplineSurface::setCoefficients] %ld coefficients for a grid of %d x %d.\n",
              static_cast<long>(coefficients.size()), intervals_s_ + 3, intervals_theta_);
    return;
  }
  coefficients_ = coefficients;
}

int
BSplineSurface::basisFactors(double s, double theta, Eigen::Vector4d& along, Eigen::Vector4d& around) const
{
  const double x = (std::clamp(s, s_min_, s_max_) - s_min_) / (s_max_ - s_min_) * intervals_s_;
  const int i = std::min(static_cast<int>(x), intervals_s_ - 1);
  double y = theta / kTwoPi * intervals_theta_;
  y -= std::floor(y / intervals_theta_) * intervals_theta_;
  const int j = std::min(static_cast<int>(y), intervals_theta_ - 1);
  along = cubicBasis(x - i);
  around = cubicBasis(std::clamp(y - j, 0., 1.));
  return i * intervals_theta_ + j;
}

void
BSplineSurface::basis(double s, double theta, Eigen::Matrix<int, 16, 1>& index,
                      Eigen::Matrix<double, 16, 1>& value) const
{
  Eigen::Vector4d along, around;
  const int cell = basisFactors(s, theta, along, around);
  const int i = cell / intervals_theta_, j = cell % intervals_theta_;
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 4; ++c)
    {
      index(4 * a + c) = (i + a) * intervals_theta_ + (j + c) % intervals_theta_;
      value(4 * a + c) = along(a) * around(c);
    }
}

double
BSplineSurface::radius(double s, double theta) const
{
  if (empty())
    return std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix<int, 16, 1> index;
  Eigen::Matrix<double, 16, 1> value;
  basis(s, theta, index, value);
  double rho = 0.;
  for (int k = 0; k < 16; ++k)
    rho += value(k) * coefficients_(index(k));
  return rho;
}

Eigen::Vector3d
BSplineSurface::point(double s, double theta) const
{
  if (empty())
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Matrix3d frame;
  const Eigen::Vector3d c = centre(s, frame);
  return c + radius(s, theta) * (std::cos(theta) * frame.col(1) + std::sin(theta) * frame.col(2));
}

Eigen::Vector3d
BSplineSurface::normal(double s, double theta) const
{
  if (empty())
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const double ds = 1e-3 * std::max(radius_, (s_max_ - s_min_) / intervals_s_), dtheta = 1e-3;
  const Eigen::Vector3d along = point(s + ds, theta) - point(s - ds, theta);
  const Eigen::Vector3d around = point(s, theta + dtheta) - point(s, theta - dtheta);
  Eigen::Vector3d n = along.cross(around).normalized();
  Eigen::Matrix3d frame;
  const Eigen::Vector3d outward = point(s, theta) - centre(s, frame);
  return n.dot(outward) < 0. ? Eigen::Vector3d(-n) : n;
}

double
BSplineSurface::height(const Eigen::Vector3d& p) const
{
  const Eigen::Vector3d c = project(p);
  return c.allFinite() ? c(2) - radius(c(0), c(1)) : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace pcl_decoration
