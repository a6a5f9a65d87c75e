#include <pcl_decoration/decoration_candidates.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_decoration
{
namespace
{
/** \brief l - origin, wrapped into [0, period) on a ring. */
double
wrapped(double l, double origin, double period)
{
  const double x = l - origin;
  return period > 0. ? x - std::floor(x / period) * period : x;
}
}  // namespace

std::vector<ConcaveArea>
concaveAreas(const DifferentiationGraph& graph, double level)
{
  std::vector<ConcaveArea> runs;
  const std::size_t n = graph.size();
  if (n == 0 || graph.alpha.size() != n)
    return runs;
  const auto sign = [&](std::size_t k) -> int {
    const float a = graph.alpha[k];
    if (!std::isfinite(a) || std::abs(a) < 0.5 * level)
      return 0;
    return a > 0.f ? 1 : -1;
  };
  int run_sign = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    const int s = sign(k);
    if (s != 0 && s == run_sign)
    {
      ConcaveArea& run = runs.back();
      run.e_pos = k;
      if (std::abs(graph.alpha[k]) > std::abs(run.alpha))
      {
        run.e_min = k;
        run.alpha = graph.alpha[k];
      }
    }
    else if (s != 0)
      runs.push_back({k, k, k, graph.alpha[k]});
    run_sign = s;
  }
  // On a ring, a run through the end continues at the start.
  if (graph.periodic() && runs.size() >= 2 && runs.front().e_neg == 0 && runs.back().e_pos == n - 1 &&
      sign(0) == sign(n - 1))
  {
    ConcaveArea& last = runs.back();
    const ConcaveArea& first = runs.front();
    last.e_pos = first.e_pos;
    if (std::abs(first.alpha) > std::abs(last.alpha))
    {
      last.e_min = first.e_min;
      last.alpha = first.alpha;
    }
    runs.erase(runs.begin());
  }
  std::vector<ConcaveArea> areas;
  for (const ConcaveArea& run : runs)
    if (std::abs(run.alpha) >= level)
      areas.push_back(run);
  std::sort(areas.begin(), areas.end(), [](const ConcaveArea& x, const ConcaveArea& y) { return x.e_min < y.e_min; });
  return areas;
}

float
levelDifference(const DifferentiationGraph& graph, std::size_t foot, std::size_t top, bool start, double width,
                double* half_height)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::size_t n = graph.size();
  const int away = start ? -1 : 1;  // from the foot towards the background
  // Samples from \a from stepping by \a direction while within \a extent of it (round a ring).
  const auto walk = [&](std::size_t from, int direction, double extent, auto visit) {
    std::size_t k = from;
    double offset = 0.;  // unrolled l of k minus l of from
    for (std::size_t steps = 0; steps < n; ++steps)
    {
      if (direction < 0 && k == 0)
      {
        if (!graph.periodic())
          return;
        k = n - 1;
        offset -= graph.period;
      }
      else if (direction > 0 && k == n - 1)
      {
        if (!graph.periodic())
          return;
        k = 0;
        offset += graph.period;
      }
      else
        k = direction > 0 ? k + 1 : k - 1;
      const double x = graph.l[k] + offset - graph.l[from];
      if (std::abs(x) > extent)
        return;
      visit(x, graph.d[k]);
    }
  };
  // The background line d = c + g x, x measured from the foot.
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  int count = 0;
  const auto add = [&](double x, double d) {
    const Eigen::Vector2d row(1., x);
    normal += row * row.transpose();
    rhs += row * d;
    ++count;
  };
  add(0., graph.d[foot]);
  walk(foot, away, width, add);
  if (count < 4)
    return nan;
  const Eigen::Vector2d line = normal.ldlt().solve(rhs);
  // Heights above it beyond the top.
  double top_x = graph.l[top] - graph.l[foot];
  if (graph.periodic())
    top_x -= std::round(top_x / graph.period) * graph.period;
  std::vector<float> heights;
  const auto height = [&](double x, double d) {
    heights.push_back(static_cast<float>(d - line[0] - line[1] * (top_x + x)));
  };
  height(0., graph.d[top]);
  walk(top, -away, 0.5 * width, height);
  if (heights.size() < 3)
    return nan;
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  const float step = heights[heights.size() / 2];
  if (half_height)
  {
    // The median position of the samples between foot and top at a quarter to three quarters
    // of the step: the half-height point of the edge (its middle for a linear bevel).
    std::vector<double> middle;
    const auto collect = [&](double x, double d) {
      const double fraction = (d - line[0] - line[1] * x) / step;
      if (fraction >= 0.25 && fraction <= 0.75)
        middle.push_back(x);
    };
    walk(foot, -away, std::abs(top_x), collect);
    if (!middle.empty() && step > 0.f)
    {
      std::nth_element(middle.begin(), middle.begin() + middle.size() / 2, middle.end());
      *half_height = graph.l[foot] + middle[middle.size() / 2];
    }
    else
      *half_height = graph.l[foot] + 0.5 * top_x;
  }
  return step;
}

std::vector<DecorationCandidate>
decorationCandidates(const DifferentiationGraph& graph, const CandidateParameters& parameters,
                     const std::vector<float>& rising, const std::vector<float>& falling)
{
  std::vector<DecorationCandidate> candidates;
  const bool literal = parameters.rule == CandidateRule::EveryAreaEdge;
  const std::vector<ConcaveArea> areas = concaveAreas(graph, parameters.level);
  if (areas.empty())
    return candidates;
  const double period = graph.period;
  const auto similarity = [&](double l, bool start) {
    const std::vector<float> u = resampleGraph(graph, l, parameters.form.b, parameters.form.half_samples, literal);
    return static_cast<float>(templateCorrelation(u, start ? rising : falling));
  };
  if (literal)
  {
    for (const ConcaveArea& area : areas)
    {
      const double e_min = graph.l[area.e_min];
      candidates.push_back({graph.l[area.e_pos], true, e_min, similarity(graph.l[area.e_pos], true), 0.f});
      candidates.push_back({graph.l[area.e_neg], false, e_min, similarity(graph.l[area.e_neg], false), 0.f});
    }
  }
  else
  {
    // Consecutive bends of opposite sign close together: a foot and a top, i.e. one edge.
    const std::size_t pairs = graph.periodic() && areas.size() > 1 ? areas.size() : areas.size() - 1;
    for (std::size_t p = 0; p < pairs; ++p)
    {
      const ConcaveArea& first = areas[p];
      const ConcaveArea& second = areas[(p + 1) % areas.size()];
      if ((first.alpha > 0.f) == (second.alpha > 0.f))
        continue;
      const double l_first = graph.l[first.e_min];
      const double gap = wrapped(graph.l[second.e_min], l_first, period);
      if (!(gap > 0.) || gap > parameters.edge_width)
        continue;
      const bool start = first.alpha > 0.f;  // concave foot first: the profile rises
      const double foot = start ? l_first : l_first + gap;
      double l = l_first + 0.5 * gap;
      const float step = levelDifference(graph, start ? first.e_min : second.e_min, start ? second.e_min : first.e_min,
                                         start, parameters.radius, &l);
      if (!(step >= parameters.min_step))
        continue;
      candidates.push_back({l, start, foot, similarity(l, start), step});
    }
  }
  const double origin = graph.l.front();
  std::sort(candidates.begin(), candidates.end(), [&](const DecorationCandidate& x, const DecorationCandidate& y) {
    return wrapped(x.l, origin, period) < wrapped(y.l, origin, period);
  });
  return candidates;
}

std::vector<DecorationRegion>
decorationRegions(const std::vector<DecorationCandidate>& candidates, double threshold, double period,
                  double max_length, bool extend_to_minimum)
{
  std::vector<const DecorationCandidate*> accepted;
  for (const DecorationCandidate& candidate : candidates)
    if (candidate.mu > threshold)
      accepted.push_back(&candidate);
  std::vector<DecorationRegion> regions;
  const std::size_t n = accepted.size();
  const std::size_t pairs = period > 0. && n > 1 ? n : (n > 0 ? n - 1 : 0);
  for (std::size_t i = 0; i < pairs; ++i)
  {
    const DecorationCandidate& start = *accepted[i];
    const DecorationCandidate& end = *accepted[(i + 1) % n];
    if (!start.start || end.start)
      continue;
    const double length = wrapped(end.l, start.l, period);
    if (!(length > 0.) || (max_length > 0. && length > max_length))
      continue;
    DecorationRegion region{start.l, start.l + length, std::min(start.step, end.step)};
    if (extend_to_minimum)
    {
      region.start -= std::abs(start.l - start.e_min_l);
      region.end += std::abs(end.e_min_l - end.l);
    }
    regions.push_back(region);
  }
  return regions;
}

RegionHeights
regionHeights(const DifferentiationGraph& graph, const DecorationRegion& region, double background_width,
              double smoothing)
{
  RegionHeights result;
  const double length = region.end - region.start;
  if (!(length >= 0.) || !(background_width > 0.))
    return result;
  // Position of every sample measured from the start (unrolled round a ring towards the region).
  std::vector<std::pair<double, std::size_t>> inside;
  std::vector<double> x, d;
  for (std::size_t k = 0; k < graph.size(); ++k)
  {
    double offset = wrapped(graph.l[k], region.start, graph.period);
    if (graph.periodic() && offset > length && offset - length > graph.period - offset)
      offset -= graph.period;  // nearer before the start than after the end
    if (offset >= 0. && offset <= length)
      inside.emplace_back(offset, k);
    else if (offset >= -background_width && offset <= length + background_width && std::isfinite(graph.d[k]))
    {
      x.push_back(offset);
      d.push_back(graph.d[k]);
    }
  }
  std::sort(inside.begin(), inside.end());
  for (const auto& sample : inside)
    result.samples.push_back(sample.second);
  result.heights.assign(inside.size(), 0.f);
  // The background line, refitted without the samples standing clearly above it.
  std::vector<unsigned char> used(x.size(), 1);
  Eigen::Vector2d line = Eigen::Vector2d::Zero();
  bool fitted = false;
  for (int pass = 0; pass < 4; ++pass)
  {
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    std::size_t count = 0;
    for (std::size_t t = 0; t < x.size(); ++t)
      if (used[t])
      {
        const Eigen::Vector2d row(1., x[t]);
        normal += row * row.transpose();
        rhs += row * d[t];
        ++count;
      }
    if (count < 4)
      break;
    line = normal.ldlt().solve(rhs);
    fitted = true;
    std::vector<double> deviation;
    for (std::size_t t = 0; t < x.size(); ++t)
      if (used[t])
        deviation.push_back(std::abs(d[t] - line[0] - line[1] * x[t]));
    std::nth_element(deviation.begin(), deviation.begin() + deviation.size() / 2, deviation.end());
    const double sigma = 1.4826 * deviation[deviation.size() / 2];
    for (std::size_t t = 0; t < x.size(); ++t)
      used[t] = d[t] - line[0] - line[1] * x[t] <= 2. * sigma ? 1 : 0;
  }
  if (!fitted || inside.empty())
    return result;
  for (std::size_t t = 0; t < inside.size(); ++t)
    result.heights[t] = static_cast<float>(graph.d[inside[t].second] - line[0] - line[1] * inside[t].first);
  // The peak: the largest mean over a sliding window of the smoothing width (two pointers).
  double sum = 0.;
  std::size_t lo = 0, hi = 0;
  result.peak = -std::numeric_limits<float>::infinity();
  for (std::size_t t = 0; t < inside.size(); ++t)
  {
    while (hi < inside.size() && inside[hi].first <= inside[t].first + 0.5 * smoothing)
      sum += result.heights[hi++];
    while (inside[lo].first < inside[t].first - 0.5 * smoothing)
      sum -= result.heights[lo++];
    result.peak = std::max(result.peak, static_cast<float>(sum / static_cast<double>(hi - lo)));
  }
  result.measured = std::isfinite(result.peak);
  if (!result.measured)
  {
    result.heights.assign(inside.size(), 0.f);
    result.peak = 0.f;
  }
  return result;
}

void
markRegions(const DifferentiationGraph& graph, const std::vector<DecorationRegion>& regions,
            std::vector<unsigned char>& flags, std::vector<float>* heights)
{
  if (regions.empty())
    return;
  for (std::size_t k = 0; k < graph.size(); ++k)
    for (const DecorationRegion& region : regions)
    {
      const double x = wrapped(graph.l[k], region.start, graph.period);
      if (x >= 0. && x <= region.end - region.start)
      {
        flags[graph.indices[k]] = 1;
        if (heights)
          (*heights)[graph.indices[k]] = std::max((*heights)[graph.indices[k]], region.height);
      }
    }
}
}  // namespace pcl_decoration
