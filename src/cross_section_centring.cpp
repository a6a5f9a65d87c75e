#include <pcl_decoration/cross_section_centring.h>

#include <pcl/console/print.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace pcl_decoration
{
namespace
{
constexpr int kAngularBins = 16;
constexpr int kMinSlabPoints = 100;  ///< the fewest points a slab holds on average (the thickness is raised to that)

/** \brief ceil (\a extent / \a step) within [\a fewest, \a most] and below INT_MAX: a radius far
 *  below the extent (a cloud almost on a line, found by the fuzzer) would otherwise ask for more
 *  slabs than an int counts; more than a slab or so per point says nothing more. */
int
stepCount(float extent, float step, int fewest, Eigen::Index most)
{
  const double count = std::ceil(extent / step);  // in float, as the counts always were
  const Eigen::Index highest = std::clamp<Eigen::Index>(most, fewest, std::numeric_limits<int>::max() - 1);
  return static_cast<int>(std::clamp(count, static_cast<double>(fewest), static_cast<double>(highest)));
}

/** \brief The median of \a values (reorders a copy). */
float
median(std::vector<float> values)
{
  if (values.empty())
    return 0.f;
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

/** \brief The median of \a values (where \a mask, when given, is set), located by two rounds of
 *  a 1024-bin histogram (to a 2^-20 share of the values' range) and interpolated within its bin:
 *  linear in the count, so cheap on the large sections of dense clouds, and a function of the values
 *  alone, not of their order (an even stride of them would change with a permutation of the cloud). */
float
histogramMedian(const Eigen::ArrayXf& values, const Eigen::Array<bool, Eigen::Dynamic, 1>* mask = nullptr)
{
  constexpr int kBins = 1024;
  const Eigen::Index n = values.size();
  const auto used = [&](Eigen::Index i) { return !mask || (*mask)(i); };
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  Eigen::Index kept = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (used(i))
    {
      lo = std::min(lo, values(i));
      hi = std::max(hi, values(i));
      ++kept;
    }
  if (kept == 0)
    return 0.f;
  if (!(hi > lo))
    return lo;
  const double width = (static_cast<double>(hi) - lo) / kBins;
  const auto position = [&](Eigen::Index i) { return (values(i) - static_cast<double>(lo)) / width; };
  const auto coarseBin = [&](double x) { return std::min(kBins - 1, static_cast<int>(x)); };
  // The bin that holds the median, then the sub-bin within it, counting the values below.
  const double half = 0.5 * static_cast<double>(kept);
  const auto medianBin = [&](const std::array<Eigen::Index, kBins>& counts, double& below) {
    int k = 0;
    while (k < kBins - 1 && below + static_cast<double>(counts[k]) < half)
      below += static_cast<double>(counts[k++]);
    return k;
  };
  std::array<Eigen::Index, kBins> coarse{}, fine{};
  for (Eigen::Index i = 0; i < n; ++i)
    if (used(i))
      ++coarse[coarseBin(position(i))];
  double below = 0.;
  const int k = medianBin(coarse, below);
  for (Eigen::Index i = 0; i < n; ++i)
    if (used(i))
    {
      const double x = position(i);
      if (coarseBin(x) == k)
        ++fine[std::clamp(static_cast<int>((x - k) * kBins), 0, kBins - 1)];
    }
  const int j = medianBin(fine, below);
  const double within = (half - below) / std::max<double>(1., static_cast<double>(fine[j]));
  return static_cast<float>(lo + width * (k + (j + std::min(1., within)) / kBins));
}

/** \brief Index of the 16 equal angular sectors (22.5 degrees, counter-clockwise from +x) that
 *  holds the direction (x, y), without trigonometry. */
int
angularBin(float x, float y)
{
  constexpr float tan_22_5 = 0.41421356f, tan_67_5 = 2.41421356f;
  const float ax = std::abs(x), ay = std::abs(y);
  const int sub = ay < tan_22_5 * ax ? 0 : ay < ax ? 1 : ay < tan_67_5 * ax ? 2 : 3;  // within the quadrant
  if (x >= 0.f)
    return y >= 0.f ? sub : 15 - sub;
  return y >= 0.f ? 7 - sub : 8 + sub;
}

/** \brief The \a q quantile of \a values (reorders them). */
float
quantile(std::vector<float>& values, float q)
{
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(q * static_cast<float>(values.size())));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

/** \brief Projection of every point on the axis: branch, arc length s along it, distance from it. */
struct AxisProjection
{
  std::vector<int> branch;
  std::vector<float> s;
  std::vector<float> distance;
};

/** \brief Project the columns of \a p (3 x n, e.g. a map of a cloud's coordinates) on \a branches
 *  resampled every \a spacing: the nearest vertex (blocked matrix product), then along its tangent
 *  (beyond the ends too). */
template <typename Points>
AxisProjection
projectOnAxis(const Points& p, const std::vector<MedialBranch>& branches, float spacing)
{
  std::vector<Eigen::Vector3f> c, t;
  std::vector<float> s;
  std::vector<int> owner;
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    MedialBranch dense;
    dense.points = branches[b].points;
    dense = resampleBranch(dense, spacing);
    const Eigen::VectorXf arc = arcLengths(dense.points);
    const std::vector<Eigen::Vector3f> tangents = polylineTangents(dense.points);
    for (std::size_t k = 0; k < dense.points.size(); ++k)
    {
      c.push_back(dense.points[k]);
      t.push_back(tangents[k]);
      s.push_back(arc(k));
      owner.push_back(static_cast<int>(b));
    }
  }
  const Eigen::Index m = static_cast<Eigen::Index>(c.size()), n = p.cols();
  Eigen::Matrix3Xf stations(3, m);
  for (Eigen::Index k = 0; k < m; ++k)
    stations.col(k) = c[k];
  const Eigen::RowVectorXf station_norms = stations.colwise().squaredNorm();
  AxisProjection projection;
  projection.branch.resize(n);
  projection.s.resize(n);
  projection.distance.resize(n);
  constexpr Eigen::Index block = 1024;
#pragma omp parallel for schedule(static)
  for (Eigen::Index start = 0; start < n; start += block)
  {
    const Eigen::Index size = std::min(block, n - start);
    // |p - c|^2 - |p|^2 = |c|^2 - 2 p.c: the row minimum is the nearest station.
    const Eigen::MatrixXf d = (-2.f * p.middleCols(start, size).transpose() * stations).rowwise() + station_norms;
    for (Eigen::Index i = 0; i < size; ++i)
    {
      Eigen::Index k;
      d.row(i).minCoeff(&k);
      const Eigen::Vector3f offset = p.col(start + i) - c[k];
      const float along = offset.dot(t[k]);
      projection.branch[start + i] = owner[k];
      projection.s[start + i] = s[k] + along;
      projection.distance[start + i] = (offset - along * t[k]).norm();
    }
  }
  return projection;
}

/** \brief The points i of [0, n) with bucket (i) in [0, buckets), sorted into their buckets in
 *  ascending order: bucket b holds member[start[b]] ... member[start[b + 1] - 1]. A counting sort
 *  in fixed shares of [0, n) (the same result with any thread count), into one flat array. */
struct Buckets
{
  std::vector<std::size_t> start;
  std::vector<int> member;

  template <typename Bucket>
  Buckets(Eigen::Index n, int buckets, const Bucket& bucket)
  {
    constexpr int shares = 8;
    const auto first = [n](int k) { return n * k / shares; };
    // count(b, k): the members of bucket b in share k, then where share k's part of bucket b starts.
    Eigen::Matrix<std::size_t, Eigen::Dynamic, shares> count =
        Eigen::Matrix<std::size_t, Eigen::Dynamic, shares>::Zero(buckets, shares);
#pragma omp parallel for schedule(static)
    for (int k = 0; k < shares; ++k)
      for (Eigen::Index i = first(k); i < first(k + 1); ++i)
      {
        const int b = bucket(i);
        if (b >= 0 && b < buckets)
          ++count(b, k);
      }
    start.assign(static_cast<std::size_t>(buckets) + 1, 0);
    std::size_t total = 0;
    for (int b = 0; b < buckets; ++b)
    {
      start[b] = total;
      for (int k = 0; k < shares; ++k)
        total += std::exchange(count(b, k), total);
    }
    start[buckets] = total;
    member.resize(total);
#pragma omp parallel for schedule(static)
    for (int k = 0; k < shares; ++k)
      for (Eigen::Index i = first(k); i < first(k + 1); ++i)
      {
        const int b = bucket(i);
        if (b >= 0 && b < buckets)
          member[count(b, k)++] = static_cast<int>(i);
      }
  }

  std::size_t
  size(int b) const
  {
    return start[b + 1] - start[b];
  }

  const int*
  begin(int b) const
  {
    return member.data() + start[b];
  }
};

/** \brief A circle fitted to one cross-section. */
struct SectionFit
{
  bool valid = false;
  Eigen::Vector2f centre = Eigen::Vector2f::Zero();
  float radius = 0.f;
  int inliers = 0;
};

/** \brief Trimmed, angular-density-weighted algebraic circle fit to the points (u, v) of a
 *  cross-section plane; (0, 0) is the current axis. Valid when at least 12 inliers cover 3/4 of the
 *  angular bins around the centre. */
SectionFit
fitCrossSection(const Eigen::ArrayXf& u, const Eigen::ArrayXf& v, float trim, bool angular_weighting)
{
  SectionFit fit;
  const Eigen::Index n = u.size();
  if (n < 12)
    return fit;
  Eigen::ArrayXf dist = (u.square() + v.square()).sqrt();
  float a = 0.f, b = 0.f;
  float r = histogramMedian(dist);
  const float median_distance = r;
  Eigen::Array<bool, Eigen::Dynamic, 1> inlier = dist < 3.f * r;  // far strays out of the first fit
  Eigen::ArrayXf weight(n);
  std::vector<int> bin(n);
  int coverage = 0;
  for (int iteration = 0; iteration < 4; ++iteration)
  {
    std::array<int, kAngularBins> counts{};
    for (Eigen::Index i = 0; i < n; ++i)
    {
      bin[i] = angularBin(u(i) - a, v(i) - b);
      if (inlier(i))
        ++counts[bin[i]];
    }
    coverage = static_cast<int>(std::count_if(counts.begin(), counts.end(), [](int c) { return c > 0; }));
    for (Eigen::Index i = 0; i < n; ++i)
      weight(i) = inlier(i) ? (angular_weighting ? 1.f / static_cast<float>(counts[bin[i]]) : 1.f) : 0.f;
    // Kasa: u^2 + v^2 = 2 a u + 2 b v + c, weighted least squares, summed in double so that the
    // fit does not depend on the points' order.
    Eigen::Matrix<double, Eigen::Dynamic, 3> design(n, 3);
    design << u.cast<double>(), v.cast<double>(), Eigen::ArrayXd::Ones(n);
    const Eigen::Matrix<double, Eigen::Dynamic, 3> weighted = design.array().colwise() * weight.cast<double>();
    const Eigen::Matrix3d normal = weighted.transpose() * design;
    const Eigen::Vector3d rhs = weighted.transpose() * (u.square() + v.square()).cast<double>().matrix();
    const Eigen::Vector3d solution = normal.ldlt().solve(rhs);
    a = static_cast<float>(0.5 * solution(0));
    b = static_cast<float>(0.5 * solution(1));
    const float r2 = static_cast<float>(solution(2) + 0.25 * (solution(0) * solution(0) + solution(1) * solution(1)));
    if (!std::isfinite(r2) || !(r2 > 0.f))
      return fit;
    r = std::sqrt(r2);
    dist = ((u - a).square() + (v - b).square()).sqrt();
    const float sigma = std::max(1.4826f * histogramMedian((dist - r).abs(), &inlier), 1e-3f * r);
    inlier = (dist - r).abs() <= trim * sigma;
  }
  fit.inliers = static_cast<int>(inlier.count());
  fit.centre = Eigen::Vector2f(a, b);
  const double weight_sum = inlier.select(weight, 0.f).cast<double>().sum();
  fit.radius =
      weight_sum > 0. ? static_cast<float>(inlier.select(weight * dist, 0.f).cast<double>().sum() / weight_sum) : r;
  fit.valid = fit.inliers >= 12 && coverage >= (3 * kAngularBins) / 4 && fit.radius < 10.f * median_distance;
  return fit;
}

/** \brief Unit tangent of a polyline at arc length s (a chord of width 2 eps, extended beyond the ends). */
Eigen::Vector3f
tangentAt(const std::vector<Eigen::Vector3f>& polyline, const Eigen::VectorXf& arc, float s, float eps)
{
  const Eigen::Vector3f d = pointAtArcLength(polyline, arc, s + eps) - pointAtArcLength(polyline, arc, s - eps);
  return d.norm() > 0.f ? d.normalized() : Eigen::Vector3f::UnitX();
}

/** \brief The scales and options of one centring pass (CrossSectionCentring::centre). */
struct CentringScales
{
  float radius;          ///< the tube's radius
  float thickness;       ///< a slab's thickness along the axis
  float bandwidth;       ///< the smoothing bandwidth of the centres and radii
  float fork_margin;     ///< the length along a branch from a fork left unrefined
  float end_percentile;  ///< the percentile of the projection that is a free end
  float trim;            ///< the circle fit's trim threshold
  bool angular_weighting;
};

/** \brief The extent [\a s_lo, \a s_hi] along branch \a branch_index (of \a length) of the cloud:
 *  the percentiles of the projection of the points within 2 R of it at free ends, the fork at
 *  forks. False when fewer than 12 points lie near it or the extent is not thicker than a slab. */
bool
branchExtent(const AxisProjection& projection, const MedialBranch& branch, int branch_index, Eigen::Index n,
             float length, const CentringScales& scales, float& s_lo, float& s_hi)
{
  const Buckets near_points(n, 1, [&](Eigen::Index i) {
    return projection.branch[i] == branch_index && projection.distance[i] < 2.f * scales.radius ? 0 : -1;
  });
  std::vector<float> near(near_points.size(0));
  for (std::size_t k = 0; k < near.size(); ++k)
    near[k] = projection.s[near_points.begin(0)[k]];
  if (near.size() < 12)
    return false;
  s_lo = quantile(near, 1.f - scales.end_percentile);
  s_hi = quantile(near, scales.end_percentile);
  if (branch.start_at_fork)
    s_lo = 0.f;
  if (branch.end_at_fork)
    s_hi = length;
  return s_hi - s_lo > scales.thickness;
}

/** \brief The circles of a branch's slabs, each in the plane through the axis point at the slab's
 *  middle, with the planes (their axis point and their axes u, v). */
struct SlabFits
{
  std::vector<SectionFit> fits;
  std::vector<Eigen::Vector3f> centre, u, v;
};

/** \brief A circle per slab of \a branch (its arc lengths \a arc): the \a slabs slabs of length
 *  \a slab from \a s_lo, holding the points \a in_slab of \a p. */
template <typename Points>
SlabFits
fitSlabs(const Points& p, const MedialBranch& branch, const Eigen::VectorXf& arc, const Buckets& in_slab, float s_lo,
         float slab, int slabs, const CentringScales& scales)
{
  SlabFits slab_fits;
  slab_fits.fits.resize(slabs);
  slab_fits.centre.resize(slabs);
  slab_fits.u.resize(slabs);
  slab_fits.v.resize(slabs);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < slabs; ++k)
  {
    const float s_k = s_lo + (static_cast<float>(k) + 0.5f) * slab;
    slab_fits.centre[k] = pointAtArcLength(branch.points, arc, s_k);
    const Eigen::Vector3f t = tangentAt(branch.points, arc, s_k, 0.5f * scales.thickness);
    slab_fits.u[k] = t.unitOrthogonal();
    slab_fits.v[k] = t.cross(slab_fits.u[k]);
    const Eigen::Index count = static_cast<Eigen::Index>(in_slab.size(k));
    Eigen::ArrayXf u(count), v(count);
    for (Eigen::Index j = 0; j < count; ++j)
    {
      const Eigen::Vector3f offset = p.col(in_slab.begin(k)[j]) - slab_fits.centre[k];
      u(j) = offset.dot(slab_fits.u[k]);
      v(j) = offset.dot(slab_fits.v[k]);
    }
    slab_fits.fits[k] = fitCrossSection(u, v, scales.trim, scales.angular_weighting);
  }
  return slab_fits;
}

/** \brief A branch's stations: the arc length, centre, radius and inlier count of each valid slab fit. */
struct Stations
{
  std::vector<float> s, radius, count;
  std::vector<Eigen::Vector3f> centre;
};

/** \brief The stations of the fits of a branch's slabs (\a slab long from \a s_lo to \a s_hi), the
 *  slabs of its free ends left out; counts the slabs in \a slab_total and the valid ones in
 *  \a slab_valid, and adds their radii to \a all_radii. */
Stations
slabStations(const MedialBranch& branch, const SlabFits& slab_fits, float s_lo, float s_hi, float slab, float thickness,
             int& slab_total, int& slab_valid, std::vector<float>& all_radii)
{
  Stations stations;
  const std::vector<SectionFit>& fits = slab_fits.fits;
  for (int k = 0; k < static_cast<int>(fits.size()); ++k)
  {
    // Within a slab of a free end the cut of the tube is oblique to a tilted axis, so the
    // section is partial and pulls the fit sideways: leave it to the end extension.
    const float s_k = s_lo + (static_cast<float>(k) + 0.5f) * slab;
    if ((!branch.start_at_fork && s_k < s_lo + thickness) || (!branch.end_at_fork && s_k > s_hi - thickness))
      continue;
    ++slab_total;
    if (!fits[k].valid)
      continue;
    ++slab_valid;
    stations.s.push_back(s_k);
    stations.centre.push_back(slab_fits.centre[k] + fits[k].centre.x() * slab_fits.u[k] +
                              fits[k].centre.y() * slab_fits.v[k]);
    stations.radius.push_back(fits[k].radius);
    stations.count.push_back(static_cast<float>(fits[k].inliers));
    all_radii.push_back(fits[k].radius);
  }
  return stations;
}

/** \brief The refined polyline of a branch (of \a length) at the arc lengths \a s_new, into \a points:
 *  the smoothed centres of the stations (\a s_fit, weighted by \a weight) outside the fork margins,
 *  continued beyond the first and last of them. False when the branch is too short to refine
 *  away from its forks (then \a points are its own vertices). */
bool
refinedPoints(const MedialBranch& branch, float length, const Eigen::VectorXf& s_fit, const Eigen::VectorXf& weight,
              const std::vector<Eigen::Vector3f>& slab_centre, const Eigen::VectorXf& s_new,
              const CentringScales& scales, std::vector<Eigen::Vector3f>& points)
{
  const Eigen::Index valid = s_fit.size();
  const int steps = static_cast<int>(s_new.size()) - 1;
  // Smoothed centres between the first and the last fitted slab, outside the fork margins...
  const float keep_lo = branch.start_at_fork ? scales.fork_margin : -std::numeric_limits<float>::max();
  const float keep_hi = branch.end_at_fork ? length - scales.fork_margin : std::numeric_limits<float>::max();
  std::vector<Eigen::Index> used;
  for (Eigen::Index k = 0; k < valid; ++k)
    if (s_fit(k) >= keep_lo && s_fit(k) <= keep_hi)
      used.push_back(k);
  if (used.size() < 3)
  {
    points = branch.points;
    return false;
  }
  const Eigen::Index u = static_cast<Eigen::Index>(used.size());
  Eigen::VectorXf s_used(u), w_used(u);
  Eigen::MatrixXf centres(u, 3);
  for (Eigen::Index k = 0; k < u; ++k)
  {
    s_used(k) = s_fit(used[k]);
    w_used(k) = weight(used[k]);
    centres.row(k) = slab_centre[used[k]].transpose();
  }
  // ...continued beyond the first and last fitted slab by the same local quadratic (the end
  // tangent and curvature) at free ends, and straight along the tangent of the refined part
  // within the fork margins (each branch then reaches the fork along its own centreline).
  const float first = s_used(0), last = s_used(u - 1);
  Eigen::VectorXf s_eval(steps + 5);
  s_eval << s_new, first, first + 0.5f * scales.thickness, last - 0.5f * scales.thickness, last;
  const Eigen::MatrixXf smooth = localQuadraticRegression(s_used, centres, w_used, scales.bandwidth, s_eval);
  const Eigen::Vector3f start_point = smooth.row(steps + 1).transpose(), end_point = smooth.row(steps + 4).transpose();
  const Eigen::Vector3f start_tangent = (smooth.row(steps + 2) - smooth.row(steps + 1)).transpose().normalized();
  const Eigen::Vector3f end_tangent = (smooth.row(steps + 4) - smooth.row(steps + 3)).transpose().normalized();
  for (int k = 0; k <= steps; ++k)
  {
    const float s = s_new(k);
    if (branch.start_at_fork && s < first)
      points.push_back(start_point + (s - first) * start_tangent);
    else if (branch.end_at_fork && s > last)
      points.push_back(end_point + (s - last) * end_tangent);
    else
      points.push_back(smooth.row(k).transpose());
  }
  return true;
}

/** \brief Branch \a branch_index centred on the cloud \a p (\a n points, their \a projection on
 *  the axis): a circle per slab, then the new polyline every thickness / 4 of the old arc length
 *  (the smoothed centres with \a refine, else the old axis resampled) with its radii, into
 *  \a moved. False when the branch has too few points or valid sections. */
template <typename Points>
bool
centreBranch(const Points& p, Eigen::Index n, const AxisProjection& projection, const MedialBranch& branch,
             int branch_index, bool refine, const CentringScales& scales, int& slab_total, int& slab_valid,
             std::vector<float>& all_radii, MedialBranch& moved)
{
  const Eigen::VectorXf arc = arcLengths(branch.points);
  const float length = arc.tail<1>()(0), thickness = scales.thickness, radius = scales.radius;
  float s_lo = 0.f, s_hi = 0.f;
  if (!branchExtent(projection, branch, branch_index, n, length, scales, s_lo, s_hi))
    return false;
  const int slabs = stepCount(s_hi - s_lo, thickness, 1, n);
  const float slab = (s_hi - s_lo) / static_cast<float>(slabs);
  const Buckets in_slab(n, slabs, [&](Eigen::Index i) {
    if (projection.branch[i] != branch_index || !(projection.s[i] >= s_lo && projection.s[i] <= s_hi) ||
        !(projection.distance[i] < 3.f * radius))
      return -1;
    return std::min(slabs - 1, static_cast<int>((projection.s[i] - s_lo) / slab));
  });
  const SlabFits slab_fits = fitSlabs(p, branch, arc, in_slab, s_lo, slab, slabs, scales);
  const Stations stations =
      slabStations(branch, slab_fits, s_lo, s_hi, slab, thickness, slab_total, slab_valid, all_radii);
  const Eigen::Index valid = static_cast<Eigen::Index>(stations.s.size());
  if (valid < 3)
    return false;
  const Eigen::VectorXf s_fit = Eigen::Map<const Eigen::VectorXf>(stations.s.data(), valid);
  const float median_count = median(stations.count);
  const Eigen::VectorXf weight =
      (Eigen::Map<const Eigen::ArrayXf>(stations.count.data(), valid) / median_count).min(1.f).matrix();
  // The new polyline, every thickness / 4 of the old arc length.
  const int steps = stepCount(s_hi - s_lo, 0.25f * thickness, 2, 4 * n);
  Eigen::VectorXf s_new(steps + 1);
  for (int k = 0; k <= steps; ++k)
    s_new(k) = s_lo + (s_hi - s_lo) * static_cast<float>(k) / static_cast<float>(steps);
  moved = MedialBranch();
  bool kept_vertices = false;  // the branch's own vertices were kept (not the s_new grid)
  moved.start_at_fork = branch.start_at_fork;
  moved.end_at_fork = branch.end_at_fork;
  if (refine)
    kept_vertices = !refinedPoints(branch, length, s_fit, weight, stations.centre, s_new, scales, moved.points);
  else
    for (int k = 0; k <= steps; ++k)
      moved.points.push_back(pointAtArcLength(branch.points, arc, s_new(k)));
  // Radii at the new vertices, by their arc length along the old axis.
  const Eigen::VectorXf s_radius = kept_vertices ? Eigen::VectorXf(arc) : s_new;
  const Eigen::MatrixXf radii =
      localQuadraticRegression(s_fit, Eigen::Map<const Eigen::VectorXf>(stations.radius.data(), valid), weight,
                               scales.bandwidth, s_radius.cwiseMax(s_fit(0)).cwiseMin(s_fit(valid - 1)));
  moved.radii.assign(radii.data(), radii.data() + radii.size());
  return true;
}

/** \brief A fork whose other branches were dropped (too few points or sections) is a free end now:
 *  the next pass extends it to the cloud's end. An end meets another branch within \a meeting of
 *  one of its ends. */
void
freeLoneForks(std::vector<MedialBranch>& result, float meeting)
{
  const auto meetsAnother = [&result, meeting](std::size_t self, const Eigen::Vector3f& end) {
    for (std::size_t other = 0; other < result.size(); ++other)
      if (other != self && ((result[other].points.front() - end).norm() < meeting ||
                            (result[other].points.back() - end).norm() < meeting))
        return true;
    return false;
  };
  for (std::size_t b = 0; b < result.size(); ++b)
  {
    const bool start_meets = meetsAnother(b, result[b].points.front());
    const bool end_meets = meetsAnother(b, result[b].points.back());
    result[b].start_at_fork = result[b].start_at_fork && start_meets;
    result[b].end_at_fork = result[b].end_at_fork && end_meets;
  }
}
}  // namespace

bool
CrossSectionCentring::compute(std::vector<MedialBranch>& branches)
{
  radius_ = valid_fraction_ = 0.f;
  pass_count_ = 0;
  if (!input_ || input_->size() < 10)
  {
    PCL_ERROR("[pcl_decoration::CrossSectionCentring::compute] Fewer than 10 input points.\n");
    return false;
  }
  if (parameters_.centring_passes < 0 || parameters_.slab_thickness < 0.f || parameters_.smoothing_bandwidth < 0.f ||
      parameters_.fork_margin < 0.f || !(parameters_.end_percentile > 0.5f && parameters_.end_percentile <= 1.f) ||
      !(parameters_.trim_threshold > 0.f))
  {
    PCL_ERROR("[pcl_decoration::CrossSectionCentring::compute] Invalid parameter (passes %d, slab %g, "
              "bandwidth %g, percentile %g, trim %g).\n",
              parameters_.centring_passes, parameters_.slab_thickness, parameters_.smoothing_bandwidth,
              parameters_.end_percentile, parameters_.trim_threshold);
    return false;
  }
  std::vector<MedialBranch> work;
  for (const MedialBranch& branch : branches)
    if (branch.points.size() >= 2 && branch.length() > 0.f)
      work.push_back(branch);
  if (work.empty())
  {
    PCL_ERROR("[pcl_decoration::CrossSectionCentring::compute] No branch to centre.\n");
    return false;
  }
  for (int pass = 0; pass <= parameters_.centring_passes; ++pass)
  {
    if (!centre(work, pass < parameters_.centring_passes))
      return false;
    if (valid_fraction_ < 0.5f)
    {
      PCL_ERROR("[pcl_decoration::CrossSectionCentring::compute] Only %.1f %% of the cross-sections are "
                "tube-like.\n",
                100.f * valid_fraction_);
      return false;
    }
  }
  branches = std::move(work);
  return true;
}

bool
CrossSectionCentring::centre(std::vector<MedialBranch>& branches, bool refine)
{
  const Eigen::Index n = static_cast<Eigen::Index>(input_->size());
  const auto p = input_->getMatrixXfMap(3, 4, 0);
  float total_length = 0.f;
  for (const MedialBranch& branch : branches)
    total_length += branch.length();
  if (radius_ <= 0.f)  // first pass: the median distance from the initial axis
  {
    const AxisProjection first = projectOnAxis(p, branches, total_length / 64.f);
    radius_ = median(first.distance);
    if (!(radius_ > 0.f))
    {
      PCL_ERROR("[pcl_decoration::CrossSectionCentring::compute] The cloud has no extent around the axis.\n");
      return false;
    }
  }
  const float radius = radius_;
  // A slab is at least as thick as holds kMinSlabPoints points on average: a thinner one (a unit
  // slip in a given thickness, say, or the default's 0.5 R of a cloud almost on a line) would only
  // cost a slab, an axis station and a circle fit per few points, and memory per slab.
  const float thinnest =
      total_length * static_cast<float>(kMinSlabPoints) / static_cast<float>(std::max<Eigen::Index>(n, 1));
  const float thickness =
      std::max(parameters_.slab_thickness > 0.f ? parameters_.slab_thickness : 0.5f * radius, thinnest);
  const float bandwidth = parameters_.smoothing_bandwidth > 0.f ? parameters_.smoothing_bandwidth : radius;
  const float fork_margin = parameters_.fork_margin > 0.f ? parameters_.fork_margin : 2.f * radius;
  const CentringScales scales{radius,
                              thickness,
                              bandwidth,
                              fork_margin,
                              parameters_.end_percentile,
                              parameters_.trim_threshold,
                              parameters_.angular_weighting};
  const AxisProjection projection = projectOnAxis(p, branches, thickness);

  std::vector<float> all_radii;
  int slab_total = 0, slab_valid = 0;
  std::vector<MedialBranch> result;
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    MedialBranch moved;
    if (centreBranch(p, n, projection, branches[b], static_cast<int>(b), refine, scales, slab_total, slab_valid,
                     all_radii, moved))
      result.push_back(std::move(moved));
  }
  ++pass_count_;
  valid_fraction_ = static_cast<float>(slab_valid) / static_cast<float>(std::max(1, slab_total));
  if (result.empty())
  {
    PCL_ERROR("[pcl_decoration::CrossSectionCentring::compute] No tube-like cross-section found.\n");
    return false;
  }
  radius_ = median(all_radii);
  freeLoneForks(result, 2.f * radius_);
  branches = std::move(result);
  return true;
}
}  // namespace pcl_decoration
