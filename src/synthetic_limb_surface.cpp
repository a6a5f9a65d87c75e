/**
 * \file synthetic_limb_surface.cpp
 * \brief The analytic decorated-limb surface behind SyntheticLimb (src/detail/synthetic_limb_surface.h).
 */

#include "detail/synthetic_limb_surface.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pcl_decoration
{
namespace detail
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2. * kPi;
/** Step of the central differences of rho (radius units and radians). */
constexpr double kDifferenceStep = 1e-6;

void
require(bool condition, const std::string& message)
{
  if (!condition)
    throw std::invalid_argument("SyntheticLimb: " + message);
}

bool
finite(double x)
{
  return std::isfinite(x);
}
}  // namespace

// ---------------------------------------------------------------------------------------------
LimbRandom::LimbRandom(std::uint32_t seed, std::uint32_t stream)
{
  std::seed_seq sequence{seed, stream, 0x5eedu};
  engine_.seed(sequence);
}

double
LimbRandom::uniform()
{
  const std::uint64_t a = engine_() >> 5;  // 27 bits
  const std::uint64_t b = engine_() >> 6;  // 26 bits
  return static_cast<double>((a << 26) | b) * (1.0 / 9007199254740992.0);
}

double
LimbRandom::normal()
{
  if (has_spare_)
  {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = 1. - uniform();  // (0, 1]
  const double u2 = uniform();
  const double r = std::sqrt(-2. * std::log(u1));
  spare_ = r * std::sin(kTwoPi * u2);
  has_spare_ = true;
  return r * std::cos(kTwoPi * u2);
}

namespace
{
/** \brief Throws std::invalid_argument unless the scan and limb parameters of \a p (not its
 *  decorations, which their shapes check) lie in range. */
void
requireValidLimb(const SyntheticLimbParameters& p)
{
  // Upper bounds too: a longer limb, a larger radius or more repeats than these are nonsense that
  // would hang the polyline refinement (length 1e30) or overflow the coordinates.
  require(finite(p.radius) && p.radius > 0. && p.radius <= 1e6, "radius must lie in (0, 1e6] cm");
  require(finite(p.length) && p.length > 0. && p.length <= 1000., "length must lie in (0, 1000] radii");
  require(!p.radius_profile.empty(), "radius_profile is empty");
  for (double r : p.radius_profile)
    require(finite(r) && r >= 0.1 && r <= 10., "radius_profile values must lie in [0.1, 10]");
  require(finite(p.ellipse_ratio) && p.ellipse_ratio >= 0.1 && p.ellipse_ratio <= 1.,
          "ellipse_ratio must lie in [0.1, 1]");
  require(finite(p.bend) && std::abs(p.bend) < kTwoPi, "bend must lie in (-2 pi, 2 pi)");
  require(p.point_count > 0 && p.point_count <= 100000000u, "point_count must lie in [1, 1e8]");
  require(finite(p.noise) && p.noise >= 0. && p.noise <= 1., "noise must lie in [0, 1]");
  require(finite(p.density_variation) && p.density_variation >= 0. && p.density_variation < 1.,
          "density_variation must lie in [0, 1)");
  require(finite(p.overlap_fraction) && p.overlap_fraction >= 0. && p.overlap_fraction <= 1.,
          "overlap_fraction must lie in [0, 1]");
  require(finite(p.overlap_offset) && std::abs(p.overlap_offset) <= 1., "overlap_offset must lie in [-1, 1]");
  require(finite(p.stray_fraction) && p.stray_fraction >= 0. && p.stray_fraction <= 1.,
          "stray_fraction must lie in [0, 1]");
  require(p.units == "m" || p.units == "cm" || p.units == "mm", "units must be m, cm or mm, not '" + p.units + "'");
  for (const ScanHole& hole : p.holes)
    require(finite(hole.position) && finite(hole.angle) && finite(hole.radius) && hole.radius > 0.,
            "a hole needs a finite position and angle and a positive radius");
}
}  // namespace

// ---------------------------------------------------------------------------------------------
LimbSurface::LimbSurface(const SyntheticLimbParameters& p, const LimbPlacement& placement) : placement_(placement)
{
  requireValidLimb(p);
  length_ = p.length;
  curvature_ = p.bend / p.length;
  profile_ = p.radius_profile;
  semi_major_ = 2. / (1. + p.ellipse_ratio);
  semi_minor_ = p.ellipse_ratio * semi_major_;
  double sum = 0.;
  const int n = 4096;
  for (int i = 0; i < n; ++i)
    sum += ellipseRadius(kTwoPi * (i + 0.5) / n);
  mean_ellipse_radius_ = sum / n;
  // Catmull-Rom interpolation may overshoot the stations slightly.
  max_base_radius_ = 1.1 * *std::max_element(profile_.begin(), profile_.end()) * semi_major_;
  min_base_radius_ = 0.9 * *std::min_element(profile_.begin(), profile_.end()) * semi_minor_;
  smallest_feature_ = 0.1;
  // Slope bounds of the base surface, sampled finely, with a margin.
  double profile_slope = 0., ellipse_slope = 0.;
  for (int i = 0; i < n; ++i)
  {
    const double s = length_ * (i + 0.5) / n, theta = kTwoPi * (i + 0.5) / n, h = 1e-4;
    profile_slope = std::max(profile_slope, std::abs(profileRadius(s + h) - profileRadius(s - h)) / (2. * h));
    ellipse_slope = std::max(ellipse_slope, std::abs(ellipseRadius(theta + h) - ellipseRadius(theta - h)) / (2. * h));
  }
  base_slope_s_ = 1.2 * profile_slope * semi_major_ + 1e-3;
  base_slope_theta_ = 1.2 * ellipse_slope * max_base_radius_ / semi_major_ + 1e-3;
  // The metric factor around the limb, m = base radius, changes by at most this much per radian.
  const double m_slope = base_slope_theta_;

  double max_height = 0.;
  // Bounds of |d h / ds| and |d h / d theta| of each decoration, for the sampling bounds.
  std::vector<Eigen::Vector2d> band_slopes, strand_slopes, bead_slopes;
  const std::string who = "SyntheticLimb";
  for (const BandDecoration& b : p.bands)
  {
    const BandShape band = makeBandShape(b, length_, who);
    const double top = b.height * (1. + b.ornament_amplitude);
    decorations_.bands.push_back(band);
    band_slopes.emplace_back(
        top / band.bevel,
        b.height * b.ornament_amplitude * b.ornament_count +
            (b.gap > 0. ? top / band.bevel * (max_base_radius_ + band.bevel / min_base_radius_ * m_slope) : 0.));
    max_height = std::max(max_height, b.height * (1. + b.ornament_amplitude));
    smallest_feature_ = std::min(smallest_feature_, band.bevel);
  }
  for (const StrandDecoration& st : p.strands)
  {
    const StrandShape strand = makeStrandShape(st, length_, min_base_radius_, who);
    decorations_.strands.push_back(strand);
    {
      const double t0 = kStrandTangentFoot;
      const double g = st.height / strand.half_width * t0 / std::sqrt(1. - t0 * t0);
      strand_slopes.emplace_back(g, g * (max_base_radius_ + (0.25 + strand.reach / min_base_radius_) * m_slope));
    }
    max_height = std::max(max_height, st.height);
    smallest_feature_ = std::min(smallest_feature_, 0.25 * strand.half_width);
  }
  for (const BeadRowDecoration& br : p.bead_rows)
  {
    const BeadRowShape row = makeBeadRowShape(
        br, length_, [this](double s) { return meanSectionRadius(s); }, who);
    decorations_.bead_rows.push_back(row);
    {
      const double g = row.bead_radius / (row.sphere_radius - row.height);
      bead_slopes.emplace_back(g, g * (max_base_radius_ + row.bead_radius / min_base_radius_ * m_slope));
    }
    max_height = std::max(max_height, row.height);
    smallest_feature_ = std::min(smallest_feature_, 0.25 * row.bead_radius);
  }
  part_count_ = decorations_.size();
  max_rho_ = max_base_radius_ + max_height;
  require(std::abs(curvature_) * max_rho_ < 0.9,
          "bend too sharp for the limb's radius: the tube would fold over itself");
  for (std::size_t k = 0; k < decorations_.bands.size(); ++k)
    decorations_.bands[k].area_bound = areaBound(band_slopes[k].x(), band_slopes[k].y());
  for (std::size_t k = 0; k < decorations_.strands.size(); ++k)
    decorations_.strands[k].area_bound = areaBound(strand_slopes[k].x(), strand_slopes[k].y());
  for (std::size_t k = 0; k < decorations_.bead_rows.size(); ++k)
    decorations_.bead_rows[k].area_bound = areaBound(bead_slopes[k].x(), bead_slopes[k].y());
}

double
LimbSurface::ellipseRadius(double theta) const
{
  const double c = semi_minor_ * std::cos(theta);
  const double s = semi_major_ * std::sin(theta);
  return semi_major_ * semi_minor_ / std::sqrt(c * c + s * s);
}

double
LimbSurface::profileRadius(double s) const
{
  const int n = static_cast<int>(profile_.size());
  if (n == 1)
    return profile_[0];
  if (std::isnan(s))  // floor(NaN) cast to int would index far outside the stations
    return std::numeric_limits<double>::quiet_NaN();
  const double x = std::clamp(s / length_, 0., 1.) * (n - 1);
  const int i = std::min(static_cast<int>(std::floor(x)), n - 2);
  const double t = x - i;
  const double p0 = profile_[std::max(i - 1, 0)], p1 = profile_[i], p2 = profile_[i + 1],
               p3 = profile_[std::min(i + 2, n - 1)];
  // Catmull-Rom spline through the stations (C1, passes through every station).
  return 0.5 * ((2. * p1) + (-p0 + p2) * t + (2. * p0 - 5. * p1 + 4. * p2 - p3) * t * t +
                (-p0 + 3. * p1 - 3. * p2 + p3) * t * t * t);
}

LimbFrame
LimbSurface::frame(double s) const
{
  LimbFrame f;
  if (std::abs(curvature_) < 1e-12)
  {
    f.C = Eigen::Vector3d(0., 0., s);
    f.T = Eigen::Vector3d::UnitZ();
    f.N = Eigen::Vector3d::UnitX();
  }
  else
  {
    const double a = curvature_ * s;
    f.C = Eigen::Vector3d((1. - std::cos(a)) / curvature_, 0., std::sin(a) / curvature_);
    f.T = Eigen::Vector3d(std::sin(a), 0., std::cos(a));
    f.N = Eigen::Vector3d(std::cos(a), 0., -std::sin(a));
  }
  f.B = f.N.cross(f.T);
  if (placement_.placed)
  {
    const Eigen::Matrix3d& Q = placement_.rotation;
    f.C = placement_.origin + Q * f.C;
    f.T = Q * f.T;
    f.N = Q * f.N;
    f.B = Q * f.B;
  }
  return f;
}

double
LimbSurface::areaBound(double slope_s, double slope_theta) const
{
  const double a = 1. + std::abs(curvature_) * max_rho_;
  const double rs = base_slope_s_ + slope_s, rt = base_slope_theta_ + slope_theta;
  return std::sqrt(a * a * (max_rho_ * max_rho_ + rt * rt) + max_rho_ * max_rho_ * rs * rs);
}

double
LimbSurface::areaElementBound(double s, double theta, double margin) const
{
  double bound = 0.;
  const double m = baseRadius(s, theta);
  for (const BandShape& band : decorations_.bands)
    if (std::abs(s - band.centre) < band.half_width + margin)
      bound = std::max(bound, band.area_bound);
  for (const StrandShape& strand : decorations_.strands)
    if (s > strand.s_min - margin && s < strand.s_max + margin &&
        strandDistance(strand, s, theta, m, margin) < strand.reach + margin)
      bound = std::max(bound, strand.area_bound);
  for (const BeadRowShape& row : decorations_.bead_rows)
    if (s > row.s_min - margin && s < row.s_max + margin &&
        beadDistance(row, s, theta, m, margin) < row.bead_radius + margin)
      bound = std::max(bound, row.area_bound);
  return bound;
}

LimbSurfaceValue
LimbSurface::value(double s, double theta) const
{
  LimbSurfaceValue v;
  const double base = baseRadius(s, theta);
  const DecorationValue d = decorations_.evaluate(s, theta, base);
  v.height = d.height;
  v.label = d.label == 0 ? 0 : d.label + placement_.label_offset;
  v.rho = base + v.height;
  return v;
}

double
LimbSurface::rho(double s, double theta, bool decorated) const
{
  return decorated ? value(s, theta).rho : baseRadius(s, theta);
}

Eigen::Vector3d
LimbSurface::point(double s, double theta, bool decorated) const
{
  const LimbFrame f = frame(s);
  return f.C + rho(s, theta, decorated) * (std::cos(theta) * f.N + std::sin(theta) * f.B);
}

Eigen::Vector3d
LimbSurface::point(double s, double theta, const LimbSurfaceValue& v) const
{
  const LimbFrame f = frame(s);
  return f.C + v.rho * (std::cos(theta) * f.N + std::sin(theta) * f.B);
}

LimbSurfaceJet
LimbSurface::jet(double s, double theta, bool decorated) const
{
  const LimbFrame f = frame(s);
  const double h = kDifferenceStep;
  const double r = rho(s, theta, decorated);
  const double rs = (rho(s + h, theta, decorated) - rho(s - h, theta, decorated)) / (2. * h);
  const double rt = (rho(s, theta + h, decorated) - rho(s, theta - h, decorated)) / (2. * h);
  const double c = std::cos(theta), sn = std::sin(theta);
  const Eigen::Vector3d U = c * f.N + sn * f.B;
  const Eigen::Vector3d V = -sn * f.N + c * f.B;
  LimbSurfaceJet j;
  j.P = f.C + r * U;
  j.Ps = (1. - curvature_ * r * c) * f.T + rs * U;  // dN/ds = -kappa T, dB/ds = 0
  j.Pt = rt * U + r * V;
  return j;
}

double
LimbSurface::areaElement(double s, double theta, LimbSurfaceValue* at) const
{
  // Forward differences: three evaluations instead of five (the sampling and the quadrature use
  // this same function, so they agree exactly; its O(1e-6) error is immaterial for an area).
  const double h = kDifferenceStep;
  const LimbSurfaceValue v = value(s, theta);
  if (at)
    *at = v;
  const double rs = (value(s + h, theta).rho - v.rho) / h;
  const double rt = (value(s, theta + h).rho - v.rho) / h;
  // |dP/ds x dP/dtheta| with dP/ds = a T + rho_s U, dP/dtheta = rho_theta U + rho V, (T, U, V)
  // orthonormal and a = 1 - kappa rho cos(theta).
  const double a = 1. - curvature_ * v.rho * std::cos(theta);
  return std::sqrt(a * a * (v.rho * v.rho + rt * rt) + v.rho * v.rho * rs * rs);
}

Eigen::Vector3d
LimbSurface::normal(double s, double theta) const
{
  const LimbSurfaceJet j = jet(s, theta, true);
  Eigen::Vector3d n = j.Ps.cross(j.Pt);
  const LimbFrame f = frame(s);
  if (n.dot(std::cos(theta) * f.N + std::sin(theta) * f.B) < 0.)
    n = -n;
  return n.normalized();
}

double
LimbSurface::axialParameter(const Eigen::Vector3d& world) const
{
  const Eigen::Vector3d p =
      placement_.placed ? Eigen::Vector3d(placement_.rotation.transpose() * (world - placement_.origin)) : world;
  if (std::abs(curvature_) < 1e-12)
    return p.z();
  const double sign = curvature_ > 0. ? 1. : -1.;
  const Eigen::Vector3d w = p - Eigen::Vector3d(1. / curvature_, 0., 0.);
  return std::atan2(sign * w.z(), -sign * w.x()) / curvature_;
}

bool
LimbSurface::contains(const Eigen::Vector3d& p, bool decorated) const
{
  const double s = axialParameter(p);
  if (!(s > 0. && s < length_))
    return false;
  const LimbFrame f = frame(s);
  const Eigen::Vector3d d = p - f.C;
  const double theta = std::atan2(d.dot(f.B), d.dot(f.N));
  return d.norm() < rho(s, theta, decorated);
}

Eigen::Vector2d
LimbSurface::cylindricalCoordinates(const Eigen::Vector3d& p) const
{
  const double s = std::clamp(axialParameter(p), 0., length_);
  const LimbFrame f = frame(s);
  const Eigen::Vector3d d = p - f.C;
  double theta = std::atan2(d.dot(f.B), d.dot(f.N));
  if (theta < 0.)
    theta += kTwoPi;
  return Eigen::Vector2d(s, theta);
}

Eigen::Vector2d
LimbSurface::refineFoot(const Eigen::Vector3d& p, const Eigen::Vector2d& start, bool decorated) const
{
  Eigen::Vector2d x(std::clamp(start.x(), 0., length_), start.y());
  double f = (point(x.x(), x.y(), decorated) - p).squaredNorm();
  for (int iteration = 0; iteration < 40; ++iteration)
  {
    const LimbSurfaceJet j = jet(x.x(), x.y(), decorated);
    const Eigen::Vector3d r = j.P - p;
    Eigen::Matrix2d A;
    A << j.Ps.dot(j.Ps), j.Ps.dot(j.Pt), j.Pt.dot(j.Ps), j.Pt.dot(j.Pt);
    const Eigen::Vector2d g(j.Ps.dot(r), j.Pt.dot(r));
    if (std::abs(A.determinant()) < 1e-300)
      break;
    const Eigen::Vector2d delta = -A.ldlt().solve(g);
    double step = 0.;  // length of the accepted step, 0 = none
    for (double t = 1.; t > 1. / 512. && step == 0.; t *= 0.5)
    {
      Eigen::Vector2d y = x + t * delta;
      y.x() = std::clamp(y.x(), 0., length_);
      const double fy = (point(y.x(), y.y(), decorated) - p).squaredNorm();
      if (fy < f)
      {
        step = (y - x).norm();
        f = fy;
        x = y;
      }
    }
    if (step < 1e-10)
      break;
  }
  x.y() = wrapAngle(x.y() - kPi) + kPi;
  return x;
}
Eigen::Vector2d
LimbSurface::decoratedFoot(const Eigen::Vector3d& p, const Eigen::Vector2d& start) const
{
  Eigen::Vector2d x = refineFoot(p, start, true);
  double d = (point(x.x(), x.y(), true) - p).norm();
  for (int round = 0; round < 3; ++round)
  {
    if (areaElementBound(x.x(), x.y(), 2. * d + 1e-3) == 0.)
      break;  // no decoration near: the foot on the smooth base is the only minimum
    const double m = baseRadius(x.x(), x.y());
    Eigen::Vector2d probe = x;
    double probe_distance = d;
    for (double radius : {0.5 * d, d, 1.5 * d})
      for (int k = 0; k < 8; ++k)
      {
        const double a = kTwoPi * k / 8.;
        const Eigen::Vector2d y(std::clamp(x.x() + radius * std::cos(a), 0., length_),
                                x.y() + radius * std::sin(a) / m);
        const double dy = (point(y.x(), y.y(), true) - p).norm();
        if (dy < probe_distance)
        {
          probe_distance = dy;
          probe = y;
        }
      }
    if (probe_distance >= d)
      break;
    const Eigen::Vector2d y = refineFoot(p, probe, true);
    const double dy = (point(y.x(), y.y(), true) - p).norm();
    if (!(dy < d))
      break;
    x = y;
    d = dy;
  }
  return x;
}

// ---------------------------------------------------------------------------------------------
SyntheticLimbParameters
branchTubeParameters(const SyntheticLimbParameters& main, const BranchParameters& branch)
{
  SyntheticLimbParameters p = main;
  p.length = branch.length;
  p.radius_profile = branch.radius_profile;
  p.bend = 0.;
  p.ellipse_ratio = 1.;
  p.bands = branch.bands;
  p.strands = branch.strands;
  p.bead_rows = branch.bead_rows;
  p.holes.clear();
  p.branches.clear();
  return p;
}

LimbPlacement
branchPlacement(const LimbSurface& main, const BranchParameters& branch, const LimbSurface& tube,
                std::uint32_t label_offset)
{
  require(finite(branch.position) && branch.position > 0. && branch.position < 1.,
          "a branch's position must lie in (0, 1)");
  require(finite(branch.angle) && branch.angle >= 10. * kPi / 180. && branch.angle <= 0.5 * kPi + 1e-12,
          "a branch's angle must lie in [10, 90] degrees");
  require(finite(branch.azimuth), "a branch's azimuth must be finite");
  const double s0 = branch.position * main.length();
  const double radius = tube.maxBaseRadius();  // an upper bound of its base radius
  // Its start, a disc of its radius across the main axis, must lie within the main tube.
  require(radius < 0.95 * main.minSectionRadius(s0), "a branch must be thinner than the main limb where it leaves it");
  const double sin_a = std::sin(branch.angle), cos_a = std::cos(branch.angle);
  // Its end section, tilted by the angle, must lie wholly outside the main tube.
  require(branch.length * sin_a - radius * cos_a > main.maxRho() + 0.1,
          "a branch must be long enough to leave the main limb");
  // Along the main axis the junction spans the branch's section widened by the angle.
  const double reach = radius / sin_a + 0.5;
  require(s0 - reach > 0. && s0 + main.maxRho() * cos_a / sin_a + reach < main.length(),
          "a branch's junction must lie within the main limb's length");

  const LimbFrame f = main.frame(s0);
  const Eigen::Vector3d out = std::cos(branch.azimuth) * f.N + std::sin(branch.azimuth) * f.B;
  const Eigen::Vector3d T = cos_a * f.T + sin_a * out;
  const Eigen::Vector3d N = (f.T - cos_a * T).normalized();  // towards the main tangent: the crotch
  const Eigen::Vector3d B = N.cross(T);
  LimbPlacement placement;
  placement.placed = true;
  placement.origin = f.C;
  // The local frame (N, B, T) = (+x, -y, +z) goes to (N, B, T).
  placement.rotation.col(0) = N;
  placement.rotation.col(1) = -B;
  placement.rotation.col(2) = T;
  placement.label_offset = label_offset;
  return placement;
}
}  // namespace detail
}  // namespace pcl_decoration
