#include <pcl_decoration/impl/differentiation_graph_feature.hpp>

#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace pcl_decoration
{
namespace
{
/** \brief Least-squares sums of one side's neighbours, in coordinates (x, y) relative to p_k. */
struct SideSums
{
  int count = 0;
  double sx = 0., sy = 0., sxx = 0., sxy = 0., syy = 0.;

  void add(double x, double y)
  {
    ++count;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }

  /** \brief Unit direction of the total-least-squares line (the principal eigenvector of the
   *  scatter matrix), oriented so that its dot product with \a towards_sign * mean is positive;
   *  NaN when fewer than two points or no spread. */
  Eigen::Vector2d tangent(double towards_sign) const
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (count < 2)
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
  // The unrolled profile: for a ring, one turn before and one after, shifted by the period, so
  // that sample v of [0, n) sits at index v + offset.
  const std::size_t offset = periodic ? n : 0;
  std::vector<double> l(periodic ? 3 * n : n), d(l.size());
  for (std::size_t turn = 0; turn < l.size() / n; ++turn)
    for (std::size_t k = 0; k < n; ++k)
    {
      l[turn * n + k] = profile.l[k] + (static_cast<double>(turn) - (periodic ? 1. : 0.)) * profile.period;
      d[turn * n + k] = profile.d[k];
    }

  std::vector<float> alpha(n, std::numeric_limits<float>::quiet_NaN());
  std::size_t lo = 0, hi = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    const std::size_t i = k + offset;
    // The window [lo, hi] holds the samples with |l - l_i| <= r, at most one turn around a ring.
    lo = std::max(lo, i + 1 - std::min(n, i + 1));
    while (lo < i && l[lo] < l[i] - r)
      ++lo;
    hi = std::max(hi, i);
    const std::size_t hi_end = std::min(l.size() - 1, i + n - 1);
    while (hi < hi_end && l[hi + 1] <= l[i] + r)
      ++hi;
    SideSums left, right;
    for (std::size_t v = lo; v < i; ++v)
    {
      const double x = l[v] - l[i], y = d[v] - d[i];
      if (x * x + y * y <= r2)
        left.add(x, y);
    }
    for (std::size_t v = i + 1; v <= hi; ++v)
    {
      const double x = l[v] - l[i], y = d[v] - d[i];
      if (x * x + y * y <= r2)
        right.add(x, y);
    }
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
  return graph;
}
}  // namespace pcl_decoration

#define PCL_DECORATION_DIFFERENTIATION_GRAPH_INSTANTIATE(T)                                                        \
  template class pcl::Feature<T, pcl_decoration::TangentVariation>;                                                \
  template class pcl_decoration::DifferentiationGraphFeature<T, pcl_decoration::TangentVariation>;
PCL_DECORATION_DIFFERENTIATION_GRAPH_INSTANTIATE(pcl::PointXYZ)
PCL_DECORATION_DIFFERENTIATION_GRAPH_INSTANTIATE(pcl::PointXYZI)
PCL_DECORATION_DIFFERENTIATION_GRAPH_INSTANTIATE(pcl::PointXYZRGB)
PCL_DECORATION_DIFFERENTIATION_GRAPH_INSTANTIATE(pcl::PointNormal)
PCL_DECORATION_DIFFERENTIATION_GRAPH_INSTANTIATE(pcl::PointXYZL)
#undef PCL_DECORATION_DIFFERENTIATION_GRAPH_INSTANTIATE
