#include <pcl_decoration/standard_form_template.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_decoration
{
Profile
standardFormProfile(const StandardForm& form, double radius, double spacing, bool rising)
{
  Profile profile;
  if (!(form.a > 0.) || !(form.b > form.a) || !(form.level > 0.) || !(radius > 0.) || !(spacing > 0.))
    return profile;
  const double extent = form.b + radius;
  if (!(2. * extent / spacing <= 1e7))  // a window or radius absurdly wide for the spacing
    return profile;
  const auto count = static_cast<std::size_t>(std::ceil(2. * extent / spacing)) + 1;
  profile.l.resize(count);
  profile.d.resize(count);
  for (std::size_t k = 0; k < count; ++k)
  {
    const double l = -extent + 2. * extent * static_cast<double>(k) / static_cast<double>(count - 1);
    // The linear step of Fig. 7 (c): 0 before -a, d_l after a, a ramp in between.
    const double x = rising ? l : -l;
    const double ramp = std::clamp((x + form.a) / (2. * form.a), 0., 1.);
    profile.l[k] = static_cast<float>(l);
    profile.d[k] = static_cast<float>(form.level * ramp);
  }
  return profile;
}

std::vector<float>
standardFormTemplate(const StandardForm& form, double radius, double spacing, bool signed_angle, bool rising)
{
  if (form.half_samples < 1)
    return {};
  const Profile profile = standardFormProfile(form, radius, spacing, rising);
  if (profile.size() == 0)
    return {};
  const DifferentiationGraph graph = computeDifferentiationGraph(profile, radius, signed_angle);
  return resampleGraph(graph, 0., form.b, form.half_samples, !signed_angle);
}

float
graphValueAt(const DifferentiationGraph& graph, double l, bool use_magnitude)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::size_t n = graph.size();
  if (n == 0 || graph.alpha.size() != n)
    return nan;
  const auto value = [&](std::size_t k) { return use_magnitude ? std::abs(graph.alpha[k]) : graph.alpha[k]; };
  double x = l;
  if (graph.periodic())
    x -= std::floor((x - graph.l.front()) / graph.period) * graph.period;
  else if (x < graph.l.front() || x > graph.l.back())
    return nan;
  // The samples around x: right = first sample beyond x (wrapping round a ring).
  const std::size_t right =
      static_cast<std::size_t>(std::upper_bound(graph.l.begin(), graph.l.end(), x) - graph.l.begin());
  std::size_t lo = right == 0 ? (graph.periodic() ? n - 1 : 0) : right - 1;
  std::size_t hi = right == n ? (graph.periodic() ? 0 : n - 1) : right;
  double l_lo = graph.l[lo], l_hi = graph.l[hi];
  if (graph.periodic())
  {
    if (right == 0)
      l_lo -= graph.period;
    if (right == n)
      l_hi += graph.period;
  }
  const float v_lo = value(lo), v_hi = value(hi);
  if (!std::isfinite(v_lo))
    return v_hi;
  if (!std::isfinite(v_hi) || !(l_hi > l_lo))
    return v_lo;
  const double t = std::clamp((x - l_lo) / (l_hi - l_lo), 0., 1.);
  return static_cast<float>((1. - t) * v_lo + t * v_hi);
}

std::vector<float>
resampleGraph(const DifferentiationGraph& graph, double centre, double half_width, int half_samples, bool use_magnitude)
{
  if (half_samples < 1 || !(half_width > 0.))
    return {};
  std::vector<float> u(2 * static_cast<std::size_t>(half_samples) + 1);
  for (int i = -half_samples; i <= half_samples; ++i)
    u[i + half_samples] = graphValueAt(graph, centre + half_width * i / half_samples, use_magnitude);
  return u;
}

double
templateCorrelation(const std::vector<float>& u, const std::vector<float>& s)
{
  if (u.size() != s.size() || u.empty())
    return 0.;
  Eigen::ArrayXd uu(u.size()), ss(u.size());
  Eigen::Index valid = 0;
  for (std::size_t i = 0; i < u.size(); ++i)
    if (std::isfinite(u[i]) && std::isfinite(s[i]))
    {
      uu[valid] = u[i];
      ss[valid] = s[i];
      ++valid;
    }
  if (3 * valid < 2 * static_cast<Eigen::Index>(u.size()) || valid < 2)
    return 0.;
  const Eigen::ArrayXd du = uu.head(valid) - uu.head(valid).mean();
  const Eigen::ArrayXd ds = ss.head(valid) - ss.head(valid).mean();
  const double norm = std::sqrt(du.square().sum() * ds.square().sum());
  if (!(norm > 0.))
    return 0.;
  return (du * ds).sum() / norm;
}
}  // namespace pcl_decoration
