/**
 * \file synthetic_limb_surface.cpp
 * \brief The analytic decorated-limb surface behind SyntheticLimb (impl/synthetic_limb_surface.h).
 */

#include <pcl_decoration/impl/synthetic_limb_surface.h>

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
/** Bevels narrower than this (radius units) are widened: a vertical wall has no finite area
 *  element in (s, theta), so it could not be sampled by area. */
constexpr double kMinimumBevel = 0.01;
/** A strand's half-ellipse section is continued by its tangent lines from this fraction of the
 *  half width on (its flanks end 3 % further out, with a finite slope, for the same reason). */
constexpr double kStrandTangentFoot = 0.97;
/** Beads are spherical caps no higher than this fraction of their base radius (finite slope). */
constexpr double kMaximumBeadAspect = 0.9;
/** Step of the central differences of rho (radius units and radians). */
constexpr double kDifferenceStep = 1e-6;

void require(bool condition, const std::string& message)
{
  if (!condition)
    throw std::invalid_argument("SyntheticLimb: " + message);
}

bool finite(double x) { return std::isfinite(x); }

/** Distance of q to the segment [a, b] in the plane. */
double segmentDistance(const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0. ? std::clamp((q - a).dot(ab) / len2, 0., 1.) : 0.;
  return (q - (a + t * ab)).norm();
}

/** The strand's section: a half ellipse (unit half width and height) with tangent-line feet. */
double strandProfile(double t)
{
  const double t0 = kStrandTangentFoot;
  if (t <= t0)
    return std::sqrt(1. - t * t);
  const double f0 = std::sqrt(1. - t0 * t0);
  return std::max(0., f0 - t0 / f0 * (t - t0));
}

/** Split a polyline in (s fraction, theta) into short segments in (s radius units, theta). */
std::vector<Eigen::Vector2d> refinePolyline(const std::vector<Eigen::Vector2d>& path, double length)
{
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a(path[i].x() * length, path[i].y());
    const Eigen::Vector2d b(path[i + 1].x() * length, path[i + 1].y());
    const int pieces = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(b.x() - a.x()) / 0.5,
                                                                        std::abs(b.y() - a.y()) / 0.25))));
    for (int j = 0; j < pieces; ++j)
      out.push_back(a + (b - a) * (static_cast<double>(j) / pieces));
  }
  out.push_back(Eigen::Vector2d(path.back().x() * length, path.back().y()));
  return out;
}
}  // namespace

double wrapAngle(double theta)
{
  double w = std::fmod(theta + kPi, kTwoPi);
  if (w < 0.)
    w += kTwoPi;
  return w - kPi;
}

// ---------------------------------------------------------------------------------------------
LimbRandom::LimbRandom(std::uint32_t seed, std::uint32_t stream)
{
  std::seed_seq sequence{seed, stream, 0x5eedu};
  engine_.seed(sequence);
}

double LimbRandom::uniform()
{
  const std::uint64_t a = engine_() >> 5;  // 27 bits
  const std::uint64_t b = engine_() >> 6;  // 26 bits
  return static_cast<double>((a << 26) | b) * (1.0 / 9007199254740992.0);
}

double LimbRandom::normal()
{
  if (has_spare_) {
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

// ---------------------------------------------------------------------------------------------
LimbSurface::LimbSurface(const SyntheticLimbParameters& p)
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
  for (int i = 0; i < n; ++i) {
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
  for (const BandDecoration& b : p.bands) {
    require(finite(b.position) && finite(b.width) && b.width > 0. && finite(b.height) && b.height > 0. &&
                b.height <= 2. && finite(b.bevel) && b.bevel >= 0.,
            "a band needs a finite position, a positive width, a height in (0, 2] and a bevel >= 0");
    require(finite(b.ornament_amplitude) && b.ornament_amplitude >= 0. && b.ornament_amplitude < 1. &&
                b.ornament_count >= 0 && b.ornament_count <= 1000,
            "a band's ornament amplitude must lie in [0, 1) and its count in [0, 1000]");
    require(finite(b.gap) && b.gap >= 0. && b.gap < kTwoPi && finite(b.gap_center),
            "a band's gap must lie in [0, 2 pi)");
    Band band;
    band.centre = b.position * length_;
    band.half_width = 0.5 * b.width;
    band.bevel = std::min(std::max(b.bevel, kMinimumBevel), band.half_width);
    band.height = b.height;
    band.ornament_amplitude = b.ornament_amplitude;
    band.ornament_count = b.ornament_count;
    band.gap_half = 0.5 * b.gap;
    band.gap_centre = b.gap_center;
    const double top = b.height * (1. + b.ornament_amplitude);
    bands_.push_back(band);
    band_slopes.emplace_back(top / band.bevel,
                             b.height * b.ornament_amplitude * b.ornament_count +
                                 (b.gap > 0. ? top / band.bevel * (max_base_radius_ + band.bevel / min_base_radius_ * m_slope) : 0.));
    max_height = std::max(max_height, b.height * (1. + b.ornament_amplitude));
    smallest_feature_ = std::min(smallest_feature_, band.bevel);
  }
  for (const StrandDecoration& st : p.strands) {
    require(!st.paths.empty(), "a strand needs at least one path");
    require(finite(st.width) && st.width > 0. && finite(st.height) && st.height > 0. && st.height <= 2.,
            "a strand needs a positive width and a height in (0, 2]");
    Strand strand;
    strand.half_width = 0.5 * st.width;
    strand.height = st.height;
    const double reach = strand.half_width / kStrandTangentFoot;
    strand.reach = reach;
    strand.s_min = std::numeric_limits<double>::max();
    strand.s_max = std::numeric_limits<double>::lowest();
    for (const auto& path : st.paths) {
      require(path.size() >= 2, "a strand path needs at least two points");
      for (const Eigen::Vector2d& q : path)
        require(q.allFinite() && std::abs(q.x()) <= 10. && std::abs(q.y()) <= 100.,
                "a strand path point must be finite, |s| <= 10 lengths, |theta| <= 100 rad");
      const std::vector<Eigen::Vector2d> fine = refinePolyline(path, length_);
      for (std::size_t i = 0; i + 1 < fine.size(); ++i) {
        Segment seg{fine[i], fine[i + 1], std::min(fine[i].x(), fine[i + 1].x()) - reach,
                    std::max(fine[i].x(), fine[i + 1].x()) + reach, 0.5 * (fine[i].y() + fine[i + 1].y()),
                    0.5 * std::abs(fine[i + 1].y() - fine[i].y()) + reach / min_base_radius_};
        strand.s_min = std::min(strand.s_min, seg.s_min);
        strand.s_max = std::max(strand.s_max, seg.s_max);
        strand.segments.push_back(seg);
      }
    }
    strands_.push_back(strand);
    {
      const double t0 = kStrandTangentFoot;
      const double g = st.height / strand.half_width * t0 / std::sqrt(1. - t0 * t0);
      strand_slopes.emplace_back(g, g * (max_base_radius_ + (0.25 + reach / min_base_radius_) * m_slope));
    }
    max_height = std::max(max_height, st.height);
    smallest_feature_ = std::min(smallest_feature_, 0.25 * strand.half_width);
  }
  for (const BeadRowDecoration& br : p.bead_rows) {
    require(!br.path.empty() && br.count >= 1 && br.count <= 100000 && finite(br.bead_radius) &&
                br.bead_radius > 0. && br.bead_radius <= 100. && finite(br.height) && br.height > 0.,
            "a bead row needs a path, a count in [1, 1e5], a bead radius in (0, 100] and a positive height");
    for (const Eigen::Vector2d& q : br.path)
      require(q.allFinite() && std::abs(q.x()) <= 10. && std::abs(q.y()) <= 100.,
              "a bead row path point must be finite, |s| <= 10 lengths, |theta| <= 100 rad");
    BeadRow row;
    row.bead_radius = br.bead_radius;
    row.height = std::min(br.height, kMaximumBeadAspect * br.bead_radius);
    row.sphere_radius = (row.bead_radius * row.bead_radius + row.height * row.height) / (2. * row.height);
    // Centres evenly spaced by arc length along the path (theta measured at the mean radius).
    std::vector<Eigen::Vector2d> pts;
    for (const Eigen::Vector2d& q : br.path)
      pts.emplace_back(q.x() * length_, q.y());
    std::vector<double> cumulative{0.};
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Eigen::Vector2d d(pts[i + 1].x() - pts[i].x(),
                              (pts[i + 1].y() - pts[i].y()) * meanSectionRadius(0.5 * (pts[i].x() + pts[i + 1].x())));
      cumulative.push_back(cumulative.back() + d.norm());
    }
    row.s_min = std::numeric_limits<double>::max();
    row.s_max = std::numeric_limits<double>::lowest();
    for (int i = 0; i < br.count; ++i) {
      const double target = cumulative.back() * (i + 0.5) / br.count;
      std::size_t j = 0;
      while (j + 2 < cumulative.size() && cumulative[j + 1] < target)
        ++j;
      Eigen::Vector2d c = pts[j];
      if (j + 1 < pts.size()) {
        const double span = cumulative[j + 1] - cumulative[j];
        const double t = span > 0. ? (target - cumulative[j]) / span : 0.;
        c = pts[j] + t * (pts[j + 1] - pts[j]);
      }
      row.centres.push_back(c);
      row.s_min = std::min(row.s_min, c.x() - row.bead_radius);
      row.s_max = std::max(row.s_max, c.x() + row.bead_radius);
    }
    bead_rows_.push_back(row);
    {
      const double g = row.bead_radius / (row.sphere_radius - row.height);
      bead_slopes.emplace_back(g, g * (max_base_radius_ + row.bead_radius / min_base_radius_ * m_slope));
    }
    max_height = std::max(max_height, row.height);
    smallest_feature_ = std::min(smallest_feature_, 0.25 * row.bead_radius);
  }
  part_count_ = bands_.size() + strands_.size() + bead_rows_.size();
  max_rho_ = max_base_radius_ + max_height;
  require(std::abs(curvature_) * max_rho_ < 0.9,
          "bend too sharp for the limb's radius: the tube would fold over itself");
  for (std::size_t k = 0; k < bands_.size(); ++k)
    bands_[k].area_bound = areaBound(band_slopes[k].x(), band_slopes[k].y());
  for (std::size_t k = 0; k < strands_.size(); ++k)
    strands_[k].area_bound = areaBound(strand_slopes[k].x(), strand_slopes[k].y());
  for (std::size_t k = 0; k < bead_rows_.size(); ++k)
    bead_rows_[k].area_bound = areaBound(bead_slopes[k].x(), bead_slopes[k].y());
}

double LimbSurface::ellipseRadius(double theta) const
{
  const double c = semi_minor_ * std::cos(theta);
  const double s = semi_major_ * std::sin(theta);
  return semi_major_ * semi_minor_ / std::sqrt(c * c + s * s);
}

double LimbSurface::profileRadius(double s) const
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

LimbFrame LimbSurface::frame(double s) const
{
  LimbFrame f;
  if (std::abs(curvature_) < 1e-12) {
    f.C = Eigen::Vector3d(0., 0., s);
    f.T = Eigen::Vector3d::UnitZ();
    f.N = Eigen::Vector3d::UnitX();
  }
  else {
    const double a = curvature_ * s;
    f.C = Eigen::Vector3d((1. - std::cos(a)) / curvature_, 0., std::sin(a) / curvature_);
    f.T = Eigen::Vector3d(std::sin(a), 0., std::cos(a));
    f.N = Eigen::Vector3d(std::cos(a), 0., -std::sin(a));
  }
  f.B = f.N.cross(f.T);
  return f;
}

double LimbSurface::bandShape(const Band& band, double s, double theta, double m) const
{
  double shape = std::clamp((band.half_width - std::abs(s - band.centre)) / band.bevel, 0., 1.);
  if (shape > 0. && band.gap_half > 0.) {
    const double arc = (std::abs(wrapAngle(theta - band.gap_centre)) - band.gap_half) * m;
    shape = std::min(shape, std::clamp(arc / band.bevel, 0., 1.));
  }
  return shape;
}

double LimbSurface::strandDistance(const Strand& strand, double s, double theta, double m, double extra) const
{
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& seg : strand.segments) {
    if (s < seg.s_min - extra || s > seg.s_max + extra)
      continue;
    const double offset = wrapAngle(theta - seg.theta_mid);
    if (std::abs(offset) > seg.theta_reach + extra / min_base_radius_)
      continue;
    const double t = seg.theta_mid + offset;
    best = std::min(best, segmentDistance(Eigen::Vector2d(s, t * m), Eigen::Vector2d(seg.a.x(), seg.a.y() * m),
                                          Eigen::Vector2d(seg.b.x(), seg.b.y() * m)));
  }
  return best;
}

double LimbSurface::strandShape(const Strand& strand, double s, double theta, double m) const
{
  const double d = strandDistance(strand, s, theta, m, 0.);
  return std::isfinite(d) ? strandProfile(d / strand.half_width) : 0.;
}

double LimbSurface::beadDistance(const BeadRow& row, double s, double theta, double m, double extra) const
{
  double best = std::numeric_limits<double>::infinity();
  const double reach = row.bead_radius + extra;
  for (const Eigen::Vector2d& c : row.centres) {
    const double ds = s - c.x();
    if (std::abs(ds) >= reach)
      continue;
    const double dt = wrapAngle(theta - c.y()) * m;
    best = std::min(best, std::sqrt(ds * ds + dt * dt));
  }
  return best;
}

double LimbSurface::beadShape(const BeadRow& row, double s, double theta, double m) const
{
  const double d = beadDistance(row, s, theta, m, 0.);
  if (!(d < row.bead_radius))
    return 0.;
  const double h = std::sqrt(row.sphere_radius * row.sphere_radius - d * d) - (row.sphere_radius - row.height);
  return std::clamp(h / row.height, 0., 1.);
}

double LimbSurface::areaBound(double slope_s, double slope_theta) const
{
  const double a = 1. + std::abs(curvature_) * max_rho_;
  const double rs = base_slope_s_ + slope_s, rt = base_slope_theta_ + slope_theta;
  return std::sqrt(a * a * (max_rho_ * max_rho_ + rt * rt) + max_rho_ * max_rho_ * rs * rs);
}

double LimbSurface::areaElementBound(double s, double theta, double margin) const
{
  double bound = 0.;
  const double m = baseRadius(s, theta);
  for (const Band& band : bands_)
    if (std::abs(s - band.centre) < band.half_width + margin)
      bound = std::max(bound, band.area_bound);
  for (const Strand& strand : strands_)
    if (s > strand.s_min - margin && s < strand.s_max + margin &&
        strandDistance(strand, s, theta, m, margin) < strand.reach + margin)
      bound = std::max(bound, strand.area_bound);
  for (const BeadRow& row : bead_rows_)
    if (s > row.s_min - margin && s < row.s_max + margin && beadDistance(row, s, theta, m, margin) < row.bead_radius + margin)
      bound = std::max(bound, row.area_bound);
  return bound;
}

LimbSurfaceValue LimbSurface::value(double s, double theta) const
{
  LimbSurfaceValue v;
  const double base = baseRadius(s, theta);
  std::uint32_t k = 0;
  // Each decoration is amplitude * shape; the highest one makes the surface and owns the label
  // where its shape exceeds one half (above half its own local peak height).
  auto offer = [&v, &k](double amplitude, double shape) {
    ++k;
    const double h = amplitude * shape;
    if (shape > 0. && h > v.height) {
      v.height = h;
      v.label = shape > 0.5 ? k : 0;
    }
  };
  for (const Band& band : bands_) {
    const bool near = std::abs(s - band.centre) < band.half_width;
    offer(band.height * (1. + band.ornament_amplitude * std::cos(band.ornament_count * theta)),
          near ? bandShape(band, s, theta, base) : 0.);
  }
  for (const Strand& strand : strands_)
    offer(strand.height, s > strand.s_min && s < strand.s_max ? strandShape(strand, s, theta, base) : 0.);
  for (const BeadRow& row : bead_rows_)
    offer(row.height, s > row.s_min && s < row.s_max ? beadShape(row, s, theta, base) : 0.);
  v.rho = base + v.height;
  return v;
}

double LimbSurface::rho(double s, double theta, bool decorated) const
{
  return decorated ? value(s, theta).rho : baseRadius(s, theta);
}

Eigen::Vector3d LimbSurface::point(double s, double theta, bool decorated) const
{
  const LimbFrame f = frame(s);
  return f.C + rho(s, theta, decorated) * (std::cos(theta) * f.N + std::sin(theta) * f.B);
}

Eigen::Vector3d LimbSurface::point(double s, double theta, const LimbSurfaceValue& v) const
{
  const LimbFrame f = frame(s);
  return f.C + v.rho * (std::cos(theta) * f.N + std::sin(theta) * f.B);
}

LimbSurfaceJet LimbSurface::jet(double s, double theta, bool decorated) const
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

double LimbSurface::areaElement(double s, double theta, LimbSurfaceValue* at) const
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

Eigen::Vector3d LimbSurface::normal(double s, double theta) const
{
  const LimbSurfaceJet j = jet(s, theta, true);
  Eigen::Vector3d n = j.Ps.cross(j.Pt);
  const LimbFrame f = frame(s);
  if (n.dot(std::cos(theta) * f.N + std::sin(theta) * f.B) < 0.)
    n = -n;
  return n.normalized();
}

Eigen::Vector2d LimbSurface::cylindricalCoordinates(const Eigen::Vector3d& p) const
{
  double s;
  if (std::abs(curvature_) < 1e-12)
    s = p.z();
  else {
    const double sign = curvature_ > 0. ? 1. : -1.;
    const Eigen::Vector3d w = p - Eigen::Vector3d(1. / curvature_, 0., 0.);
    s = std::atan2(sign * w.z(), -sign * w.x()) / curvature_;
  }
  s = std::clamp(s, 0., length_);
  const LimbFrame f = frame(s);
  const Eigen::Vector3d d = p - f.C;
  double theta = std::atan2(d.dot(f.B), d.dot(f.N));
  if (theta < 0.)
    theta += kTwoPi;
  return Eigen::Vector2d(s, theta);
}

Eigen::Vector2d LimbSurface::refineFoot(const Eigen::Vector3d& p, const Eigen::Vector2d& start, bool decorated) const
{
  Eigen::Vector2d x(std::clamp(start.x(), 0., length_), start.y());
  double f = (point(x.x(), x.y(), decorated) - p).squaredNorm();
  for (int iteration = 0; iteration < 40; ++iteration) {
    const LimbSurfaceJet j = jet(x.x(), x.y(), decorated);
    const Eigen::Vector3d r = j.P - p;
    Eigen::Matrix2d A;
    A << j.Ps.dot(j.Ps), j.Ps.dot(j.Pt), j.Pt.dot(j.Ps), j.Pt.dot(j.Pt);
    const Eigen::Vector2d g(j.Ps.dot(r), j.Pt.dot(r));
    if (std::abs(A.determinant()) < 1e-300)
      break;
    const Eigen::Vector2d delta = -A.ldlt().solve(g);
    double step = 0.;  // length of the accepted step, 0 = none
    for (double t = 1.; t > 1. / 512. && step == 0.; t *= 0.5) {
      Eigen::Vector2d y = x + t * delta;
      y.x() = std::clamp(y.x(), 0., length_);
      const double fy = (point(y.x(), y.y(), decorated) - p).squaredNorm();
      if (fy < f) {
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
Eigen::Vector2d LimbSurface::decoratedFoot(const Eigen::Vector3d& p, const Eigen::Vector2d& start) const
{
  Eigen::Vector2d x = refineFoot(p, start, true);
  double d = (point(x.x(), x.y(), true) - p).norm();
  for (int round = 0; round < 3; ++round) {
    if (areaElementBound(x.x(), x.y(), 2. * d + 1e-3) == 0.)
      break;  // no decoration near: the foot on the smooth base is the only minimum
    const double m = baseRadius(x.x(), x.y());
    Eigen::Vector2d probe = x;
    double probe_distance = d;
    for (double radius : {0.5 * d, d, 1.5 * d})
      for (int k = 0; k < 8; ++k) {
        const double a = kTwoPi * k / 8.;
        const Eigen::Vector2d y(std::clamp(x.x() + radius * std::cos(a), 0., length_), x.y() + radius * std::sin(a) / m);
        const double dy = (point(y.x(), y.y(), true) - p).norm();
        if (dy < probe_distance) {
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
}  // namespace detail
}  // namespace pcl_decoration
