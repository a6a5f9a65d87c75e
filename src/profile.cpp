#include <pcl_decoration/profile.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <vector>

namespace pcl_decoration
{
namespace
{
/** \brief Least-squares sums of one side's neighbours, in coordinates (x, y) relative to p_k. */
struct SideSums
{
  double count = 0., sx = 0., sy = 0., sxx = 0., sxy = 0., syy = 0.;

  /** \brief Take out the sums \a part of some of the points. */
  void
  remove(const SideSums& part)
  {
    count -= part.count;
    sx -= part.sx;
    sy -= part.sy;
    sxx -= part.sxx;
    sxy -= part.sxy;
    syy -= part.syy;
  }

  void
  remove(double x, double y)
  {
    count -= 1.;
    sx -= x;
    sy -= y;
    sxx -= x * x;
    sxy -= x * y;
    syy -= y * y;
  }

  /** \brief Unit direction of the total-least-squares line (the principal eigenvector of the
   *  scatter matrix), oriented so that its dot product with \a towards_sign * mean is positive;
   *  NaN when fewer than two points or no spread. */
  Eigen::Vector2d
  tangent(double towards_sign) const
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (count < 2.)
      return {nan, nan};
    const Eigen::Vector2d mean(sx / count, sy / count);
    const double a = sxx / count - mean.x() * mean.x();
    const double b = sxy / count - mean.x() * mean.y();
    const double c = syy / count - mean.y() * mean.y();
    if (!(a + c > 0.))
      return {nan, nan};
    // Largest eigenvalue of [[a, b], [b, c]] and its eigenvector, from the better-conditioned row.
    const double lambda = 0.5 * (a + c) + std::sqrt(0.25 * (a - c) * (a - c) + b * b);
    Eigen::Vector2d direction = a >= c ? Eigen::Vector2d(lambda - c, b) : Eigen::Vector2d(b, lambda - a);
    if (!(direction.squaredNorm() > 0.))
      direction = a >= c ? Eigen::Vector2d(1., 0.) : Eigen::Vector2d(0., 1.);
    direction.normalize();
    // The left side's points lie before p_k (towards -mean), the right side's after it (+mean).
    double orientation = towards_sign * direction.dot(mean);
    if (orientation == 0.)
      orientation = direction.x();
    return orientation < 0. ? Eigen::Vector2d(-direction) : direction;
  }
};

/** \brief The unrolled profile (for a ring one turn before and one after, shifted by the period)
 *  with prefix sums of its coordinates, taken from its first sample (so that the sums of a window
 *  cancel little): any window's least-squares sums in constant time. */
class UnrolledProfile
{
public:
  Eigen::ArrayXd l, d;

  UnrolledProfile(const Profile& profile)
  {
    const Eigen::Index n = static_cast<Eigen::Index>(profile.size());
    const Eigen::Index turns = profile.periodic() ? 3 : 1;
    l.resize(turns * n);
    d.resize(turns * n);
    const Eigen::Map<const Eigen::ArrayXf> pl(profile.l.data(), n), pd(profile.d.data(), n);
    for (Eigen::Index turn = 0; turn < turns; ++turn)
    {
      const double shift = static_cast<double>(turn - (turns == 3 ? 1 : 0)) * profile.period;
      l.segment(turn * n, n) = pl.cast<double>() + shift;
      d.segment(turn * n, n) = pd.cast<double>();
    }
    origin_ = {l(0), d(0)};
    const Eigen::ArrayXd u = l - origin_.x(), w = d - origin_.y();
    const Eigen::Index size = l.size();
    prefix_.setZero(5, size + 1);
    for (Eigen::Index v = 0; v < size; ++v)
      prefix_.col(v + 1) =
          prefix_.col(v) + Eigen::Array<double, 5, 1>(u(v), w(v), u(v) * u(v), u(v) * w(v), w(v) * w(v));
    const Eigen::Index blocks = (size + block_size - 1) / block_size;
    block_low.resize(blocks);
    block_high.resize(blocks);
    for (Eigen::Index b = 0; b < blocks; ++b)
    {
      const Eigen::Index first = b * block_size, length = std::min(block_size, size - first);
      block_low(b) = d.segment(first, length).minCoeff();
      block_high(b) = d.segment(first, length).maxCoeff();
    }
  }

  static constexpr Eigen::Index block_size = 16;
  Eigen::ArrayXd block_low, block_high;  ///< extremes of d over each block of samples [b B, (b + 1) B)

  /** \brief The sums of the samples [first, last) in coordinates relative to sample \a i. */
  SideSums
  windowSums(Eigen::Index first, Eigen::Index last, Eigen::Index i) const
  {
    const Eigen::Array<double, 5, 1> s = prefix_.col(last) - prefix_.col(first);
    const double c = static_cast<double>(last - first), a = l(i) - origin_.x(), b = d(i) - origin_.y();
    SideSums sums;
    sums.count = c;
    sums.sx = s(0) - c * a;
    sums.sy = s(1) - c * b;
    sums.sxx = s(2) - 2. * a * s(0) + c * a * a;
    sums.sxy = s(3) - a * s(1) - b * s(0) + c * a * b;
    sums.syy = s(4) - 2. * b * s(1) + c * b * b;
    return sums;
  }

private:
  Eigen::Vector2d origin_;
  Eigen::Array<double, 5, Eigen::Dynamic> prefix_;
};

/** \brief The extremes of d over a window of samples whose both ends only move forward
 *  (monotone queues: constant time per sample on the whole). */
class WindowExtremes
{
public:
  /** \brief Move the window to [first, last). */
  void
  moveTo(const Eigen::ArrayXd& d, Eigen::Index first, Eigen::Index last)
  {
    for (next_ = std::max(next_, first); next_ < last; ++next_)
    {
      while (!high_.empty() && d(high_.back()) <= d(next_))
        high_.pop_back();
      high_.push_back(next_);
      while (!low_.empty() && d(low_.back()) >= d(next_))
        low_.pop_back();
      low_.push_back(next_);
    }
    while (!high_.empty() && high_.front() < first)
      high_.pop_front();
    while (!low_.empty() && low_.front() < first)
      low_.pop_front();
  }

  /** \brief The largest |d_v - d_i| over the window (0 when it is empty). */
  double
  extent(const Eigen::ArrayXd& d, Eigen::Index i) const
  {
    if (high_.empty())
      return 0.;
    return std::max(d(high_.front()) - d(i), d(i) - d(low_.front()));
  }

private:
  Eigen::Index next_ = 0;                ///< the first sample not yet queued
  std::deque<Eigen::Index> high_, low_;  ///< decreasing / increasing d, ascending index
};

/** \brief The sums of the neighbours of sample \a i among the samples [first, last) (all within r
 *  of it in l): those of the window less those outside the disc of radius r around it. Only
 *  samples farther in l than sqrt(r^2 - Y^2), Y the window's largest |d_v - d_i|, can lie
 *  outside: on a smooth stretch a thin rim at the window's far end, on a step all of it. The rim
 *  goes a block at a time: passed over where the block's own extent of d keeps it inside, its sums
 *  taken out at once where its gap in d keeps it outside, else its samples tested one by one. */
SideSums
discSums(const UnrolledProfile& profile, Eigen::Index first, Eigen::Index last, Eigen::Index i, double r2,
         WindowExtremes& window)
{
  window.moveTo(profile.d, first, last);
  if (first >= last)
    return {};
  SideSums sums = profile.windowSums(first, last, i);
  const Eigen::ArrayXd &l = profile.l, &d = profile.d;
  // A margin far above rounding: what passes it lies within r whatever the rounding.
  const double inner = r2 * (1. - 1e-12), outer = r2 * (1. + 1e-12);
  const auto extent = [&](Eigen::Index b) {
    return std::max(profile.block_high(b) - d(i), d(i) - profile.block_low(b));
  };
  const auto gap = [&](Eigen::Index b) {  // the least |d_v - d_i| over block b
    return std::max({profile.block_low(b) - d(i), d(i) - profile.block_high(b), 0.});
  };
  const double window_extent = window.extent(d, i);
  const double sure = inner > window_extent * window_extent ? std::sqrt(inner - window_extent * window_extent)
                                                            : -std::numeric_limits<double>::infinity();
  const auto test = [&](Eigen::Index v) {
    const double x = l(v) - l(i), y = d(v) - d(i);
    if (!(x * x + y * y <= r2))
      sums.remove(x, y);
  };
  // Block [start, end) of the rim, its farthest sample at l-distance x_far, its nearest at x_near:
  // all inside, all outside (its sums taken out at once), or each sample tested.
  const auto rimBlock = [&](Eigen::Index b, Eigen::Index start, Eigen::Index end, double x_far, double x_near) {
    if (x_far * x_far + extent(b) * extent(b) <= inner)
      return;
    if (x_near * x_near + gap(b) * gap(b) > outer)
      sums.remove(profile.windowSums(start, end, i));
    else
      for (Eigen::Index v = start; v < end; ++v)
        test(v);
  };
  const Eigen::Index block_size = UnrolledProfile::block_size;
  if (last <= i)  // the left side: its rim at its start
    for (Eigen::Index v = first; v < last && l(v) < l(i) - sure;)
    {
      const Eigen::Index b = v / block_size;
      Eigen::Index end = std::min(last, (b + 1) * block_size);
      while (end > v + 1 && !(l(end - 1) < l(i) - sure))
        --end;  // the rim's part of the block
      rimBlock(b, v, end, l(v) - l(i), l(end - 1) - l(i));
      v = end;
      if (end < std::min(last, (b + 1) * block_size))
        break;
    }
  else  // the right side: its rim at its end
    for (Eigen::Index v = last - 1; v >= first && l(v) > l(i) + sure;)
    {
      const Eigen::Index b = v / block_size;
      Eigen::Index start = std::max(first, b * block_size);
      while (start < v && !(l(start) > l(i) + sure))
        ++start;
      rimBlock(b, start, v + 1, l(v) - l(i), l(start) - l(i));
      if (start > std::max(first, b * block_size))
        break;
      v = start - 1;
    }
  return sums;
}
}  // namespace

std::vector<float>
tangentVariation(const Profile& profile, double radius, bool signed_angle)
{
  const std::size_t n = profile.size();
  if (n == 0 || !(radius > 0.) || profile.d.size() != n)
    return {};
  const bool periodic = profile.periodic();
  // A periodic neighbourhood must not reach round the ring onto itself.
  const double r = periodic ? std::min(radius, 0.5 * profile.period * (1. - 1e-9)) : radius;
  const double r2 = r * r;
  // Sample v of [0, n) sits at index v + offset of the unrolled profile.
  const UnrolledProfile unrolled(profile);
  const Eigen::ArrayXd& l = unrolled.l;
  const std::size_t offset = periodic ? n : 0, size = static_cast<std::size_t>(l.size());

  std::vector<float> alpha(n, std::numeric_limits<float>::quiet_NaN());
  std::size_t lo = 0, hi = 0;
  WindowExtremes left_window, right_window;
  for (std::size_t k = 0; k < n; ++k)
  {
    const std::size_t i = k + offset;
    // The window [lo, hi] holds the samples with |l - l_i| <= r, at most one turn around a ring.
    lo = std::max(lo, i + 1 - std::min(n, i + 1));
    while (lo < i && l(lo) < l(i) - r)
      ++lo;
    hi = std::max(hi, i);
    const std::size_t hi_end = std::min(size - 1, i + n - 1);
    while (hi < hi_end && l(hi + 1) <= l(i) + r)
      ++hi;
    const auto at = [](std::size_t v) { return static_cast<Eigen::Index>(v); };
    const SideSums left = discSums(unrolled, at(lo), at(i), at(i), r2, left_window);
    const SideSums right = discSums(unrolled, at(i + 1), at(hi + 1), at(i), r2, right_window);
    const Eigen::Vector2d v1 = left.tangent(-1.);
    const Eigen::Vector2d v2 = right.tangent(1.);
    if (!v1.allFinite() || !v2.allFinite())
      continue;
    const double cross = v1.x() * v2.y() - v1.y() * v2.x();
    const double angle = std::atan2(std::abs(cross), v1.dot(v2));  // Eq. 1
    alpha[k] = static_cast<float>(signed_angle && cross < 0. ? -angle : angle);
  }
  return alpha;
}

DifferentiationGraph
computeDifferentiationGraph(const Profile& profile, double radius, bool signed_angle)
{
  DifferentiationGraph graph;
  static_cast<Profile&>(graph) = profile;
  graph.alpha = tangentVariation(profile, radius, signed_angle);
  graph.signed_angle = signed_angle;
  return graph;
}
}  // namespace pcl_decoration
