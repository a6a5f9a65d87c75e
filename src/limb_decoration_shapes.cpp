/**
 * \file limb_decoration_shapes.cpp
 * \brief The decorations of the labelled-limb generators in a limb's chart
 *        (src/detail/limb_decoration_shapes.h).
 */

#include "detail/limb_decoration_shapes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pcl_decoration
{
namespace detail
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2. * kPi;

void
require(bool condition, const std::string& who, const std::string& message)
{
  if (!condition)
    throw std::invalid_argument(who + ": " + message);
}

bool
finite(double x)
{
  return std::isfinite(x);
}

/** Distance of q to the segment [a, b] in the plane. */
double
segmentDistance(const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0. ? std::clamp((q - a).dot(ab) / len2, 0., 1.) : 0.;
  return (q - (a + t * ab)).norm();
}

/** The strand's section: a half ellipse (unit half width and height) with tangent-line feet. */
double
strandProfile(double t)
{
  const double t0 = kStrandTangentFoot;
  if (t <= t0)
    return std::sqrt(1. - t * t);
  const double f0 = std::sqrt(1. - t0 * t0);
  return std::max(0., f0 - t0 / f0 * (t - t0));
}

/** Split a polyline in (s fraction, theta) into short segments in (s radius units, theta). */
std::vector<Eigen::Vector2d>
refinePolyline(const std::vector<Eigen::Vector2d>& path, double length)
{
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
  {
    const Eigen::Vector2d a(path[i].x() * length, path[i].y());
    const Eigen::Vector2d b(path[i + 1].x() * length, path[i + 1].y());
    const int pieces = std::max(
        1, static_cast<int>(std::ceil(std::max(std::abs(b.x() - a.x()) / 0.5, std::abs(b.y() - a.y()) / 0.25))));
    for (int j = 0; j < pieces; ++j)
      out.push_back(a + (b - a) * (static_cast<double>(j) / pieces));
  }
  out.push_back(Eigen::Vector2d(path.back().x() * length, path.back().y()));
  return out;
}
}  // namespace

double
wrapAngle(double theta)
{
  double w = std::fmod(theta + kPi, kTwoPi);
  if (w < 0.)
    w += kTwoPi;
  return w - kPi;
}

// ---------------------------------------------------------------------------------------------
BandShape
makeBandShape(const BandDecoration& b, double length, const std::string& who)
{
  require(finite(b.position) && finite(b.width) && b.width > 0. && finite(b.height) && b.height > 0. &&
              b.height <= 2. && finite(b.bevel) && b.bevel >= 0.,
          who, "a band needs a finite position, a positive width, a height in (0, 2] and a bevel >= 0");
  require(finite(b.ornament_amplitude) && b.ornament_amplitude >= 0. && b.ornament_amplitude < 1. &&
              b.ornament_count >= 0 && b.ornament_count <= 1000,
          who, "a band's ornament amplitude must lie in [0, 1) and its count in [0, 1000]");
  require(finite(b.gap) && b.gap >= 0. && b.gap < kTwoPi && finite(b.gap_center), who,
          "a band's gap must lie in [0, 2 pi)");
  BandShape band;
  band.centre = b.position * length;
  band.half_width = 0.5 * b.width;
  band.bevel = std::min(std::max(b.bevel, kMinimumBevel), band.half_width);
  band.height = b.height;
  band.ornament_amplitude = b.ornament_amplitude;
  band.ornament_count = b.ornament_count;
  band.gap_half = 0.5 * b.gap;
  band.gap_centre = b.gap_center;
  return band;
}

StrandShape
makeStrandShape(const StrandDecoration& st, double length, double min_metric, const std::string& who)
{
  require(!st.paths.empty(), who, "a strand needs at least one path");
  require(finite(st.width) && st.width > 0. && finite(st.height) && st.height > 0. && st.height <= 2., who,
          "a strand needs a positive width and a height in (0, 2]");
  StrandShape strand;
  strand.half_width = 0.5 * st.width;
  strand.height = st.height;
  strand.min_metric = min_metric;
  const double reach = strand.half_width / kStrandTangentFoot;
  strand.reach = reach;
  strand.s_min = std::numeric_limits<double>::max();
  strand.s_max = std::numeric_limits<double>::lowest();
  for (const auto& path : st.paths)
  {
    require(path.size() >= 2, who, "a strand path needs at least two points");
    for (const Eigen::Vector2d& q : path)
      require(q.allFinite() && std::abs(q.x()) <= 10. && std::abs(q.y()) <= 100., who,
              "a strand path point must be finite, |s| <= 10 lengths, |theta| <= 100 rad");
    const std::vector<Eigen::Vector2d> fine = refinePolyline(path, length);
    for (std::size_t i = 0; i + 1 < fine.size(); ++i)
    {
      ChartSegment seg{fine[i],
                       fine[i + 1],
                       std::min(fine[i].x(), fine[i + 1].x()) - reach,
                       std::max(fine[i].x(), fine[i + 1].x()) + reach,
                       0.5 * (fine[i].y() + fine[i + 1].y()),
                       0.5 * std::abs(fine[i + 1].y() - fine[i].y()) + reach / min_metric};
      strand.s_min = std::min(strand.s_min, seg.s_min);
      strand.s_max = std::max(strand.s_max, seg.s_max);
      strand.segments.push_back(seg);
    }
  }
  return strand;
}

BeadRowShape
makeBeadRowShape(const BeadRowDecoration& br, double length, const std::function<double(double)>& metric,
                 const std::string& who)
{
  require(!br.path.empty() && br.count >= 1 && br.count <= 100000 && finite(br.bead_radius) && br.bead_radius > 0. &&
              br.bead_radius <= 100. && finite(br.height) && br.height > 0.,
          who, "a bead row needs a path, a count in [1, 1e5], a bead radius in (0, 100] and a positive height");
  for (const Eigen::Vector2d& q : br.path)
    require(q.allFinite() && std::abs(q.x()) <= 10. && std::abs(q.y()) <= 100., who,
            "a bead row path point must be finite, |s| <= 10 lengths, |theta| <= 100 rad");
  BeadRowShape row;
  row.bead_radius = br.bead_radius;
  row.height = std::min(br.height, kMaximumBeadAspect * br.bead_radius);
  row.sphere_radius = (row.bead_radius * row.bead_radius + row.height * row.height) / (2. * row.height);
  // Centres evenly spaced by arc length along the path (theta measured at the mean radius).
  std::vector<Eigen::Vector2d> pts;
  for (const Eigen::Vector2d& q : br.path)
    pts.emplace_back(q.x() * length, q.y());
  std::vector<double> cumulative{0.};
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
  {
    const Eigen::Vector2d d(pts[i + 1].x() - pts[i].x(),
                            (pts[i + 1].y() - pts[i].y()) * metric(0.5 * (pts[i].x() + pts[i + 1].x())));
    cumulative.push_back(cumulative.back() + d.norm());
  }
  row.s_min = std::numeric_limits<double>::max();
  row.s_max = std::numeric_limits<double>::lowest();
  for (int i = 0; i < br.count; ++i)
  {
    const double target = cumulative.back() * (i + 0.5) / br.count;
    std::size_t j = 0;
    while (j + 2 < cumulative.size() && cumulative[j + 1] < target)
      ++j;
    Eigen::Vector2d c = pts[j];
    if (j + 1 < pts.size())
    {
      const double span = cumulative[j + 1] - cumulative[j];
      const double t = span > 0. ? (target - cumulative[j]) / span : 0.;
      c = pts[j] + t * (pts[j + 1] - pts[j]);
    }
    row.centres.push_back(c);
    row.s_min = std::min(row.s_min, c.x() - row.bead_radius);
    row.s_max = std::max(row.s_max, c.x() + row.bead_radius);
  }
  return row;
}

// ---------------------------------------------------------------------------------------------
double
bandAmplitude(const BandShape& band, double theta)
{
  return band.height * (1. + band.ornament_amplitude * std::cos(band.ornament_count * theta));
}

double
bandShape(const BandShape& band, double s, double theta, double m)
{
  double shape = std::clamp((band.half_width - std::abs(s - band.centre)) / band.bevel, 0., 1.);
  if (shape > 0. && band.gap_half > 0.)
  {
    const double arc = (std::abs(wrapAngle(theta - band.gap_centre)) - band.gap_half) * m;
    shape = std::min(shape, std::clamp(arc / band.bevel, 0., 1.));
  }
  return shape;
}

double
strandDistance(const StrandShape& strand, double s, double theta, double m, double extra)
{
  double best = std::numeric_limits<double>::infinity();
  for (const ChartSegment& seg : strand.segments)
  {
    if (s < seg.s_min - extra || s > seg.s_max + extra)
      continue;
    const double offset = wrapAngle(theta - seg.theta_mid);
    if (std::abs(offset) > seg.theta_reach + extra / strand.min_metric)
      continue;
    const double t = seg.theta_mid + offset;
    best = std::min(best, segmentDistance(Eigen::Vector2d(s, t * m), Eigen::Vector2d(seg.a.x(), seg.a.y() * m),
                                          Eigen::Vector2d(seg.b.x(), seg.b.y() * m)));
  }
  return best;
}

double
strandShape(const StrandShape& strand, double s, double theta, double m)
{
  const double d = strandDistance(strand, s, theta, m, 0.);
  return std::isfinite(d) ? strandProfile(d / strand.half_width) : 0.;
}

double
beadDistance(const BeadRowShape& row, double s, double theta, double m, double extra)
{
  double best = std::numeric_limits<double>::infinity();
  const double reach = row.bead_radius + extra;
  for (const Eigen::Vector2d& c : row.centres)
  {
    const double ds = s - c.x();
    if (std::abs(ds) >= reach)
      continue;
    const double dt = wrapAngle(theta - c.y()) * m;
    best = std::min(best, std::sqrt(ds * ds + dt * dt));
  }
  return best;
}

double
beadShape(const BeadRowShape& row, double s, double theta, double m)
{
  const double d = beadDistance(row, s, theta, m, 0.);
  if (!(d < row.bead_radius))
    return 0.;
  const double h = std::sqrt(row.sphere_radius * row.sphere_radius - d * d) - (row.sphere_radius - row.height);
  return std::clamp(h / row.height, 0., 1.);
}

DecorationValue
DecorationShapes::evaluate(double s, double theta, double m) const
{
  DecorationValue v;
  std::uint32_t k = 0;
  auto offer = [&v, &k](double amplitude, double shape) {
    ++k;
    const double h = amplitude * shape;
    if (shape > 0. && h > v.height)
    {
      v.height = h;
      v.label = shape > 0.5 ? k : 0;
    }
  };
  for (const BandShape& band : bands)
  {
    const bool near = std::abs(s - band.centre) < band.half_width;
    offer(bandAmplitude(band, theta), near ? bandShape(band, s, theta, m) : 0.);
  }
  for (const StrandShape& strand : strands)
    offer(strand.height, s > strand.s_min && s < strand.s_max ? strandShape(strand, s, theta, m) : 0.);
  for (const BeadRowShape& row : bead_rows)
    offer(row.height, s > row.s_min && s < row.s_max ? beadShape(row, s, theta, m) : 0.);
  return v;
}
}  // namespace detail
}  // namespace pcl_decoration
