#include <pcl_decoration/impl/height_refinement.hpp>
#include "detail/chart_cells.h"
#include "detail/instantiate.h"
#include "detail/nearest_in_grid.h"
#include "detail/cell_sort.h"
#include <pcl_decoration/impl/union_find.h>

#include <pcl/point_types.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <memory>
#include <cstdint>
#include <cstring>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

namespace pcl_decoration
{
ParameterTable<HeightRefinementParameters>
parameterFields(const HeightRefinementParameters*)
{
  using P = HeightRefinementParameters;
  return {
      numberField("smoothing_neighbours", "smoothing-neighbours", "K", &P::smoothing_neighbours, between(2, 1000),
                  "k_s, neighbours averaged for blobs"),
      numberField("label_neighbours", "label-neighbours", "K", &P::label_neighbours, between(1, 1000),
                  "k_l, neighbours averaged for the label"),
      numberField("smoothing_reach", "smoothing-reach", "D", &P::smoothing_reach, finiteIn(atLeast(0)),
                  "smallest reach of the k_s neighbours; a denser cloud's blobs are\nfound on a sample that reaches it",
                  "0.05 R"),
      numberField("blob_threshold", "blob-threshold", "D", &P::blob_threshold, atLeast(0),
                  "smoothed height of blob points", "max(4 sigma / sqrt k_s, 0.012 R)"),
      numberField("min_blob_area", "min-blob-area", "A", &P::min_blob_area, atLeast(0), "smallest blob area",
                  "0.01 R^2"),
      numberField("min_peak", "min-peak", "D", &P::min_peak, atLeast(0), "smallest blob peak", "max(3 sigma, 0.02 R)"),
      numberField("peak_radius", "peak-radius", "D", &P::peak_radius, finiteIn(atLeast(0)), "reach of the local peak",
                  "0.3 R"),
      numberField("peak_percentile", "peak-percentile", "P", &P::peak_percentile, between(0, 1),
                  "percentile that is a peak"),
      numberField("peak_fraction", "peak-fraction", "F", &P::peak_fraction, between(0, 1, true, true),
                  "decoration above F of the local peak"),
      numberField("stray_factor", "stray-factor", "F", &P::stray_factor, above(1),
                  "strays: k_l-th neighbour beyond F x median"),
      numberField("height_weight", "height-weight", "W", &P::height_weight, between(0, 1),
                  "weight of the height in the neighbour search, in [0, 1];\n1: the 3D nearest",
                  "min(1, a / (2 sigma)), a the point spacing"),
      switchField<P>("body_filter", "no-body-filter", &P::body_filter, false,
                     "keep every part (default: parts of smooth anatomy, a hand, a foot,\n"
                     "a crease or a limb's end are dropped; see HeightRefinementParameters)"),
      numberField("max_rim_rise", "max-rim-rise", "L", &P::max_rim_rise, finiteIn(atLeast(0)),
                  "a part whose rim climbs over more than L is body", "0.45 R"),
      numberField(
          "min_rim_slope", "min-rim-slope", "S", &P::min_rim_slope, finiteIn(atLeast(0)),
          "a low part's rim must be steeper than S (a third of it for a part\nstanding --proud-height or more)"),
      numberField("proud_height", "proud-height", "H", &P::proud_height, finiteIn(atLeast(0)),
                  "a part this high needs a third of --min-rim-slope", "0.1 R"),
      numberField("max_part_height", "max-part-height", "H", &P::max_part_height, finiteIn(atLeast(0)),
                  "a part standing higher is R-sized anatomy", "0.4 R"),
      numberField("end_zone", "end-zone", "L", &P::end_zone, finiteIn(atLeast(0)),
                  "a part at either end of the limb within L is the end", "0.3 R"),
      numberField("max_part_width", "max-part-width", "W", &P::max_part_width, finiteIn(atLeast(0)),
                  "a part's regions wider than W are body", "0.8 R"),
      numberField("max_soft_rim_rise", "max-soft-rim-rise", "L", &P::max_soft_rim_rise, finiteIn(atLeast(0)),
                  "a part whose rim is flatter than --min-rim-slope and climbs\nover more than L is body", "0.4 R"),
      numberField("min_hump_plateau", "min-hump-plateau", "F", &P::min_hump_plateau, between(0, 1, false, true),
                  "a hump higher than 0.6 --max-part-height whose median height is\nunder F of its top is body "
                  "(a foot's ball; 0: off)")};
}

namespace
{
/** \brief The q-quantile of \a values (reordered), 0 when empty. */
float
percentile(std::vector<float>& values, double q)
{
  if (values.empty())
    return 0.f;
  const std::size_t k =
      std::min(values.size() - 1, static_cast<std::size_t>(q * static_cast<double>(values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

/** \brief Squared distance between points \a i and \a j, computed as the neighbour search does
 *  (the same float operations in the same order: the same bits). */
float
sqrDistance(const Eigen::Matrix3Xf& points, std::size_t i, int j)
{
  const auto a = static_cast<Eigen::Index>(i), b = static_cast<Eigen::Index>(j);
  const float dx = points(0, b) - points(0, a), dy = points(1, b) - points(1, a), dz = points(2, b) - points(2, a);
  return dx * dx + dy * dy + dz * dz;
}

/** \brief Mean height over the first \a count neighbours of point \a i that are not strays (the
 *  point's own height if all are). */
float
neighbourhoodHeight(const Eigen::VectorXd& heights, const detail::NeighbourTable& neighbours,
                    const std::vector<char>& strays, std::size_t i, int k, int count)
{
  double sum = 0.;
  int used = 0;
  for (int j = 0; j < count; ++j)
  {
    const int g = neighbours[i * k + j];
    if (!strays[g])
    {
      sum += heights(g);
      ++used;
    }
  }
  return static_cast<float>(used > 0 ? sum / used : heights(static_cast<Eigen::Index>(i)));
}

/** \brief Points sorted into a grid of cells over the chart (s, theta): cell (i_s, i_theta) holds
 *  the points [start[c], start[c + 1]) of the sorted order, c = i_s * cells_theta + i_theta, with
 *  their coordinates stored by component so that a cell's distances are computed in one sweep.
 *  Cells are longer along s where the chart's s is compressed in 3D (the inside of a bend), so that
 *  a block of cells clears the same 3D distance, `inner` per cell, in both directions. */
struct ChartGrid
{
  static constexpr double chord_clearance = 0.98;
  double s_min = 0., cell = 1., cell_arc = 1.;  ///< cell lengths along s and around (at the smallest radius)
  double inner = 1.;                            ///< 3D distance cleared by each ring of cells
  long cells_s = 1, cells_theta = 1;
  std::vector<std::size_t> start;
  // Per-point tables in huge pages: fresh memory filled once (a 4 KB page fault per 1000 points
  // cost more than the sort itself).
  detail::HugePageVector<int> order;      ///< point index of each sorted slot
  detail::HugePageVector<float> x, y, z;  ///< coordinates of the sorted points

  /** \brief Cells about 0.75 times the k-th neighbour distance on a surface of the mean density:
   *  the first block, two cells around, then clears 1.5 times that distance with fewer candidates
   *  than one ring of larger cells. */
  static double
  nominalSide(const Eigen::Matrix2Xd& chart, double min_base_radius, int k)
  {
    const double length = std::max(chart.row(0).maxCoeff() - chart.row(0).minCoeff(), 1e-12);
    const double mean_area = length * 2. * M_PI * min_base_radius / static_cast<double>(chart.cols());
    return std::max(0.75 * std::sqrt(k * mean_area / M_PI), 1e-12 * length);
  }

  /** \brief The grid of cells \a side long around (at the smallest radius), longer along s by 1 / clearance. */
  ChartGrid(const Eigen::Matrix3Xf& points, const Eigen::Matrix2Xd& chart, double min_base_radius, double clearance,
            double side)
  {
    const Eigen::Index n = points.cols();
    s_min = chart.row(0).minCoeff();
    const double length = std::max(chart.row(0).maxCoeff() - s_min, 1e-12);
    cells_theta = std::max(1L, static_cast<long>(2. * M_PI * min_base_radius / side));
    cell_arc = 2. * M_PI * min_base_radius / static_cast<double>(cells_theta);
    inner = chord_clearance * side;  // around: a chord is at most 2 % shorter than its arc here
    cell = inner / clearance;
    cells_s = static_cast<long>(length / cell) + 1;
    detail::HugePageVector<long> point_cell(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i)
      point_cell[i] = cellOf(chart.col(i));
    start = detail::sortByCell(point_cell, static_cast<std::size_t>(cells_s * cells_theta), order);
    x.resize(static_cast<std::size_t>(n));
    y.resize(static_cast<std::size_t>(n));
    z.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
    for (Eigen::Index m = 0; m < n; ++m)
    {
      x[m] = points(0, order[m]);
      y[m] = points(1, order[m]);
      z[m] = points(2, order[m]);
    }
  }

  /** \brief The run [first, first + length) of a coordinate table. */
  static Eigen::Map<const Eigen::ArrayXf>
  run(const detail::HugePageVector<float>& table, std::size_t first, Eigen::Index length)
  {
    return Eigen::Map<const Eigen::ArrayXf>(table.data() + first, length);
  }

  /** \brief Fractional cell coordinates of a chart position. */
  Eigen::Vector2d
  cellPosition(const Eigen::Vector2d& c) const
  {
    return {(c(0) - s_min) / cell, c(1) / (2. * M_PI) * static_cast<double>(cells_theta)};
  }

  long
  cellOf(const Eigen::Vector2d& c) const
  {
    const Eigen::Vector2d f = cellPosition(c);
    const long is = std::clamp(static_cast<long>(f(0)), 0L, cells_s - 1);
    const long it = std::clamp(static_cast<long>(f(1)), 0L, cells_theta - 1);
    return is * cells_theta + it;
  }
};

/** \brief A candidate neighbour as one sortable key: the bits of its (non-negative) squared
 *  distance, which order like the distances, above its index, so ties go to the smaller index. */
std::uint64_t
neighbourKey(float sqr_distance, int index)
{
  std::uint32_t bits;
  std::memcpy(&bits, &sqr_distance, sizeof bits);
  return (static_cast<std::uint64_t>(bits) << 32) | static_cast<std::uint32_t>(index);
}

float
keyDistance(std::uint64_t key)
{
  const auto bits = static_cast<std::uint32_t>(key >> 32);
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

/** \brief The candidates of a block of cells, gathered once for all the points of its centre cell. */
struct CandidateBlock
{
  Eigen::ArrayXf x, y, z, distance;
  std::vector<int> index;
  std::vector<std::uint64_t> keys;

  /** \brief Gather the cells within Chebyshev distance \a reach of cell (is, it), cyclic around theta. */
  void
  gather(const ChartGrid& grid, long is, long it, long reach)
  {
    const long ct = grid.cells_theta;
    const bool wraps = 2 * reach + 1 >= ct;
    // Column ranges of one row: [it - reach, it + reach] split at the seam, or the whole row.
    std::pair<long, long> ranges[2] = {{0, ct - 1}, {0, -1}};
    if (!wraps)
    {
      const long lo = it - reach, hi = it + reach;
      if (lo < 0)
        ranges[0] = {0, hi}, ranges[1] = {lo + ct, ct - 1};
      else if (hi >= ct)
        ranges[0] = {lo, ct - 1}, ranges[1] = {0, hi - ct};
      else
        ranges[0] = {lo, hi};
    }
    std::size_t count = 0;
    const long a0 = std::max(0L, is - reach), a1 = std::min(grid.cells_s - 1, is + reach);
    for (long a = a0; a <= a1; ++a)
      for (const auto& [lo, hi] : ranges)
        if (lo <= hi)
          count += grid.start[a * ct + hi + 1] - grid.start[a * ct + lo];
    const Eigen::Index size = static_cast<Eigen::Index>(count);
    x.resize(size);
    y.resize(size);
    z.resize(size);
    distance.resize(size);
    index.resize(count);
    keys.resize(count);
    Eigen::Index at = 0;
    for (long a = a0; a <= a1; ++a)
      for (const auto& [lo, hi] : ranges)
        if (lo <= hi)
        {
          const auto first = static_cast<Eigen::Index>(grid.start[a * ct + lo]);
          const auto length = static_cast<Eigen::Index>(grid.start[a * ct + hi + 1]) - first;
          x.segment(at, length) = ChartGrid::run(grid.x, first, length);
          y.segment(at, length) = ChartGrid::run(grid.y, first, length);
          z.segment(at, length) = ChartGrid::run(grid.z, first, length);
          std::copy_n(grid.order.begin() + first, length, index.begin() + at);
          at += length;
        }
  }

  /** \brief The k nearest of the gathered candidates to p, sorted, and the k-th squared distance
   *  (infinite when fewer than k were gathered). Candidates farther than \a bound (squared; an
   *  upper bound of the k-th distance, e.g. from the k nearest of a nearby point) are
   *  passed over; all are taken when fewer than k lie within it. */
  float
  nearest(float px, float py, float pz, int k, float bound = std::numeric_limits<float>::infinity())
  {
    const std::size_t count = index.size();
    if (count < static_cast<std::size_t>(k))
      return std::numeric_limits<float>::infinity();
    distance = (x - px).square() + (y - py).square() + (z - pz).square();
    // The selection below costs per candidate kept, a count far less: where the bound keeps more
    // than twice k, a bound shrunk in proportion (the candidates lie on a surface: their number
    // within a squared distance grows about linearly in it) replaces it if it still keeps k.
    if (std::isfinite(bound))
    {
      const auto within = [&](float t) { return static_cast<std::size_t>((distance <= t).count()); };
      const std::size_t loose = within(bound);
      if (loose > 2 * static_cast<std::size_t>(k))
      {
        const float tight = bound * (1.5f * static_cast<float>(k) / static_cast<float>(loose));
        if (within(tight) >= static_cast<std::size_t>(k))
          bound = tight;
      }
    }
    std::size_t kept = 0;
    for (std::size_t m = 0; m < count; ++m)  // branch-free: whether a candidate is within is unpredictable
    {
      const float d = distance(static_cast<Eigen::Index>(m));
      keys[kept] = neighbourKey(d, index[m]);
      kept += d <= bound;
    }
    if (kept < static_cast<std::size_t>(k))
    {
      kept = count;
      for (std::size_t m = 0; m < count; ++m)
        keys[m] = neighbourKey(distance(static_cast<Eigen::Index>(m)), index[m]);
    }
    std::nth_element(keys.begin(), keys.begin() + (k - 1), keys.begin() + static_cast<std::ptrdiff_t>(kept));
    std::sort(keys.begin(), keys.begin() + (k - 1));
    return keyDistance(keys[k - 1]);
  }
};

/** \brief The extent along the second coordinate of the rectangle {a u + c w : a in [a0, a1],
 *  |c| <= h} (u a unit vector, w = u turned a quarter) within the band s0 <= first coordinate <= s1,
 *  in \a t_lo, \a t_hi; false when they do not meet. The extremes of a convex polygon cut by a band
 *  lie at its corners inside the band or where its edges cross the band's sides. */
bool
rectangleSpanInBand(const Eigen::Vector2d& u, double a0, double a1, double h, double s0, double s1, double& t_lo,
                    double& t_hi)
{
  const Eigen::Vector2d w(-u(1), u(0));
  const Eigen::Vector2d corner[4] = {a0 * u - h * w, a1 * u - h * w, a1 * u + h * w, a0 * u + h * w};
  t_lo = std::numeric_limits<double>::infinity();
  t_hi = -t_lo;
  for (int e = 0; e < 4; ++e)
  {
    const Eigen::Vector2d& p = corner[e];
    const Eigen::Vector2d& q = corner[(e + 1) % 4];
    if (p(0) >= s0 && p(0) <= s1)
    {
      t_lo = std::min(t_lo, p(1));
      t_hi = std::max(t_hi, p(1));
    }
    for (const double side : {s0, s1})
      if ((p(0) - side) * (q(0) - side) < 0.)
      {
        const double t = p(1) + (q(1) - p(1)) * (side - p(0)) / (q(0) - p(0));
        t_lo = std::min(t_lo, t);
        t_hi = std::max(t_hi, t);
      }
  }
  return t_lo <= t_hi;
}

/** \brief Height at the foot of point \a i on its neighbourhood: a noisy point on a slope lies off
 *  its true spot along the normal, so the mean height around it is that of a spot shifted
 *  tangentially. A plane through the neighbours (PCA) gives the foot; a linear least-squares fit
 *  of the neighbours' heights over that plane, evaluated at the foot, gives its height. Falls back
 *  to the mean on a degenerate neighbourhood. */
float
footHeight(const Eigen::Matrix3Xf& points, const Eigen::VectorXd& heights, const detail::NeighbourTable& neighbours,
           const std::vector<char>& strays, std::size_t i, int k, int count)
{
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  int used = 0;
  for (int j = 0; j < count; ++j)
  {
    const int g = neighbours[i * k + j];
    if (!strays[g])
    {
      mean += points.col(g);
      ++used;
    }
  }
  const float fallback = neighbourhoodHeight(heights, neighbours, strays, i, k, count);
  if (used < 4)
    return fallback;
  mean /= static_cast<float>(used);
  Eigen::Matrix3f covariance = Eigen::Matrix3f::Zero();
  for (int j = 0; j < count; ++j)
  {
    const int g = neighbours[i * k + j];
    if (!strays[g])
    {
      const Eigen::Vector3f d = points.col(g) - mean;
      covariance += d * d.transpose();
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eigen;
  eigen.computeDirect(covariance);
  const Eigen::Vector3f t1 = eigen.eigenvectors().col(2), t2 = eigen.eigenvectors().col(1);
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int j = 0; j < count; ++j)
  {
    const int g = neighbours[i * k + j];
    if (strays[g])
      continue;
    const Eigen::Vector3f d = points.col(g) - mean;
    const Eigen::Vector3d x(1., d.dot(t1), d.dot(t2));
    normal += x * x.transpose();
    rhs += heights(g) * x;
  }
  Eigen::LDLT<Eigen::Matrix3d> solver(normal);
  if (solver.info() != Eigen::Success || !(solver.vectorD().minCoeff() > 1e-12 * normal.trace()))
    return fallback;
  const Eigen::Vector3d c = solver.solve(rhs);
  const Eigen::Vector3f d = points.col(static_cast<Eigen::Index>(i)) - mean;
  const float value = static_cast<float>(c(0) + c(1) * d.dot(t1) + c(2) * d.dot(t2));
  return std::isfinite(value) ? value : fallback;
}

/** \brief The chart offset (along s, around at \a radius) from chart position \a from to \a to. */
Eigen::Vector2d
chartOffset(const Eigen::Matrix2Xd& chart, std::size_t from, double s, double theta, double radius)
{
  double dt = theta - chart(1, static_cast<Eigen::Index>(from));
  if (dt >= M_PI)  // both angles in [0, 2 pi): one turn at most
    dt -= 2. * M_PI;
  else if (dt <= -M_PI)
    dt += 2. * M_PI;
  return Eigen::Vector2d(s - chart(0, static_cast<Eigen::Index>(from)), dt * radius);
}

/** \brief Gradient of the smoothed height at point \a i in the chart (per unit length along s and
 *  around at \a radius): least squares over its first \a count neighbours that are not strays;
 *  zero on a degenerate neighbourhood. */
Eigen::Vector2d
smoothedGradient(const Eigen::Matrix2Xd& chart, const std::vector<float>& smoothed,
                 const detail::NeighbourTable& neighbours, const std::vector<char>& strays, std::size_t i, int k,
                 int count, double radius)
{
  Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  for (int j = 1; j < count; ++j)
  {
    const std::size_t g = static_cast<std::size_t>(neighbours[i * k + j]);
    if (strays[g])
      continue;
    const Eigen::Vector2d d = chartOffset(chart, i, chart(0, g), chart(1, g), radius);
    a += d * d.transpose();
    b += (smoothed[g] - smoothed[i]) * d;
  }
  if (a.determinant() > 1e-9 * a.trace() * a.trace())
    return a.ldlt().solve(b);
  return Eigen::Vector2d::Zero();
}

/** \brief What tells a labelled part of the body (an elbow, a hand, a foot, a muscle, a scan's
 *  facet crease, a crop's cut end) from a decoration, measured on its rim (see
 *  HeightRefinementParameters::body_filter). */
struct PartShape
{
  float peak = 0.f;       ///< 95th percentile of the part's smoothed heights
  float rim_slope = 0.f;  ///< median slope of the smoothed height at the rim points
  float rim_rise = 0.f;   ///< median over the rim points of twice the smoothed height over the slope
  float reach = 0.f;      ///< median distance of the rim points' k_s-th neighbour: the smoothing's radius
  float s_low = 0.f, s_median = 0.f, s_high = 0.f;  ///< 1st, 50th and 99th percentiles of s
  bool has_rim = false;
};

/** \brief The parts of the labelled points (connected through their first \a ks neighbours, strays
 *  left out): the part of each point (-1 unlabelled) and each point's rim flag (labelled, with an
 *  unlabelled neighbour that is not a stray). Returns the number of parts. */
int
labelledParts(const std::vector<std::uint32_t>& labels, const detail::NeighbourTable& neighbours,
              const std::vector<char>& strays, int k, int ks, std::vector<int>& part, std::vector<char>& rim)
{
  const std::size_t n = labels.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  rim.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (labels[i] && !strays[i])
      for (int j = 1; j < ks; ++j)
      {
        const int g = neighbours[i * k + j];
        if (strays[g])
          continue;
        if (!labels[g])
        {
          rim[i] = 1;
          continue;
        }
        const int a = detail::findRoot(parent, static_cast<int>(i)), b = detail::findRoot(parent, g);
        if (a != b)
          parent[std::max(a, b)] = std::min(a, b);
      }
  part.assign(n, -1);
  std::vector<int> root_part(n, -1);
  int count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (labels[i] && !strays[i])
    {
      const int root = detail::findRoot(parent, static_cast<int>(i));
      if (root_part[root] < 0)
        root_part[root] = count++;
      part[i] = root_part[root];
    }
  return count;
}

/** \brief The shape of each of \a count parts (labelledParts) from the smoothed heights and their
 *  gradient at the rim points. */
std::vector<PartShape>
partShapes(const Eigen::Matrix2Xd& chart, const std::vector<float>& smoothed, const std::vector<float>& spread,
           const detail::NeighbourTable& neighbours, const std::vector<char>& strays, int k, int ks, double radius,
           const std::vector<int>& part, const std::vector<char>& rim, int count)
{
  std::vector<std::vector<float>> heights(count), slopes(count), rises(count), along(count), reaches(count);
  for (std::size_t i = 0; i < part.size(); ++i)
  {
    const int c = part[i];
    if (c < 0)
      continue;
    heights[c].push_back(smoothed[i]);
    along[c].push_back(static_cast<float>(chart(0, static_cast<Eigen::Index>(i))));
    if (!rim[i])
      continue;
    const double slope = smoothedGradient(chart, smoothed, neighbours, strays, i, k, ks, radius).norm();
    slopes[c].push_back(static_cast<float>(slope));
    reaches[c].push_back(std::sqrt(spread[i]));
    rises[c].push_back(slope > 0. ? static_cast<float>(2. * smoothed[i] / slope) : std::numeric_limits<float>::max());
  }
  std::vector<PartShape> shapes(count);
  for (int c = 0; c < count; ++c)
  {
    PartShape& shape = shapes[c];
    shape.peak = percentile(heights[c], 0.95);
    shape.has_rim = !slopes[c].empty();
    shape.rim_slope = percentile(slopes[c], 0.5);
    shape.rim_rise = percentile(rises[c], 0.5);
    shape.reach = percentile(reaches[c], 0.5);
    shape.s_low = percentile(along[c], 0.01);
    shape.s_median = percentile(along[c], 0.5);
    shape.s_high = percentile(along[c], 0.99);
  }
  return shapes;
}

/** \brief The height from which a part needs only a third of min_rim_slope
 *  (HeightRefinementParameters::proud_height). */
double
proudHeight(const HeightRefinementParameters& p, double radius)
{
  return p.proud_height > 0. ? p.proud_height : 0.1 * radius;
}

/** \brief The height above which a part is R-sized anatomy (HeightRefinementParameters::max_part_height). */
double
tallestPart(const HeightRefinementParameters& p, double radius)
{
  return p.max_part_height > 0. ? p.max_part_height : 0.4 * radius;
}

/** \brief Whether a part's rim is both soft and long (HeightRefinementParameters::max_soft_rim_rise):
 *  flatter than min_rim_slope and rising over more than max_soft_rim_rise (never below 4 times the
 *  smoothing's reach, as the rise limit of isBody), the flank of a hump (a foot's sole: a slope of
 *  0.22 over 0.42 R) rather than a soft-edged decoration's (0.15-0.19 over 0.36-0.37 R). */
bool
isSoftHump(const PartShape& shape, const HeightRefinementParameters& p, double radius)
{
  const double soft_rise = p.max_soft_rim_rise > 0. ? p.max_soft_rim_rise : 0.4 * radius;
  return shape.rim_slope < p.min_rim_slope && shape.rim_rise > std::max(soft_rise, 4. * shape.reach);
}

/** \brief The slope a part's rim must exceed (HeightRefinementParameters::min_rim_slope): a third of
 *  it for a part standing proud_height or more; for a lower one at most three quarters of the slope
 *  the smoothing leaves of a sharp step of the part's height (about peak / (2 reach)). */
double
minRimSlope(const PartShape& shape, const HeightRefinementParameters& p, double radius)
{
  const double step_slope = shape.reach > 0.f ? 0.375 * shape.peak / shape.reach : p.min_rim_slope;
  return shape.peak >= proudHeight(p, radius) ? p.min_rim_slope / 3. : std::min(p.min_rim_slope, step_slope);
}

/** \brief Whether a part of shape \a shape is body rather than decoration (the rules of
 *  HeightRefinementParameters::body_filter), on a limb spanning [\a limb_low, \a limb_high] along s. */
bool
isBody(const PartShape& shape, const HeightRefinementParameters& p, double radius, double limb_low, double limb_high)
{
  const double max_rise = p.max_rim_rise > 0. ? p.max_rim_rise : 0.45 * radius;
  const double tallest = tallestPart(p, radius);
  const double zone = p.end_zone > 0. ? p.end_zone : 0.3 * radius;
  // The smoothing (a mean over a disc of radius `reach`, the gradient fitted over the same disc)
  // blurs a sharp step of height H into a rim rise of about 3 reach (measured: 0.2 R at a reach of
  // 0.065 R, 0.6-0.7 R at 0.2 R) and a rim slope of about H / (2 reach): the rise limit never falls
  // below one and a half times the former, and a low part's slope is asked for at most three
  // quarters of the latter (a sparse cloud blurs every step).
  const double rise_limit = std::max(max_rise, 4.5 * shape.reach);
  const double min_slope = minRimSlope(shape, p, radius);
  const bool at_low_end = shape.s_low < limb_low + zone && shape.s_median < limb_low + 5. * zone;
  const bool at_high_end = shape.s_high > limb_high - zone && shape.s_median > limb_high - 5. * zone;
  return !shape.has_rim || shape.rim_rise > rise_limit || isSoftHump(shape, p, radius) || shape.rim_slope < min_slope ||
         shape.peak > tallest || at_low_end || at_high_end;
}

/** \brief Each labelled point's distance from the nearest of the \a sources (points of its own
 *  part, labelledParts), along the first \a ks neighbours within the part (3D edge lengths,
 *  Dijkstra), up to \a reach; infinity off the parts and where no source lies within reach. */
std::vector<float>
partDistances(const Eigen::Matrix3Xf& points, const detail::NeighbourTable& neighbours, int k, int ks,
              const std::vector<int>& part, const std::vector<char>& sources, float reach)
{
  const std::size_t n = part.size();
  std::vector<float> distance(n, std::numeric_limits<float>::infinity());
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> front;  // ties by index
  for (std::size_t i = 0; i < n; ++i)
    if (part[i] >= 0 && sources[i])
    {
      distance[i] = 0.f;
      front.emplace(0.f, static_cast<int>(i));
    }
  while (!front.empty())
  {
    const auto [d, i] = front.top();
    front.pop();
    if (d > distance[i])
      continue;
    for (int j = 1; j < ks; ++j)
    {
      const int g = neighbours[static_cast<std::size_t>(i) * k + j];
      if (part[g] != part[i])
        continue;
      const float e = d + std::sqrt(sqrDistance(points, static_cast<std::size_t>(i), g));
      if (e < distance[g] && e <= reach)
      {
        distance[g] = e;
        front.emplace(e, g);
      }
    }
  }
  return distance;
}

/** \brief Clears the labels of the parts' wide regions (HeightRefinementParameters::max_part_width;
 *  the parts of \a part, -1 off them): the morphological opening of each part by a disc of radius
 *  \a half_width, the points within
 *  half_width (along the part) of a point farther than half_width from the part's rim. A band, a
 *  cord, a bead is narrower; a foot's sole or instep is not. Returns whether a label was cleared. */
bool
clearWideRegions(const Eigen::Matrix3Xf& points, const detail::NeighbourTable& neighbours, int k, int ks,
                 const std::vector<int>& part, const std::vector<char>& rim, double half_width,
                 std::vector<std::uint32_t>& labels)
{
  const float reach = static_cast<float>(half_width);
  const std::vector<float> inside =
      partDistances(points, neighbours, k, ks, part, rim, std::numeric_limits<float>::max());
  std::vector<char> core(part.size(), 0);
  bool any = false;
  for (std::size_t i = 0; i < part.size(); ++i)
    if (part[i] >= 0 && std::isfinite(inside[i]) && inside[i] > reach)
    {
      core[i] = 1;
      any = true;
    }
  if (!any)
    return false;
  const std::vector<float> near = partDistances(points, neighbours, k, ks, part, core, reach);
  for (std::size_t i = 0; i < part.size(); ++i)
    if (std::isfinite(near[i]))
      labels[i] = 0;
  return true;
}

/** \brief The smoothed height's slope above which a labelled point is a step (clearTallTops). The
 *  median slope at the rim of a band or a bead on the grafted child's leg is 0.57-0.91, at that of
 *  the foot ball's skirt 0.20-0.29; the steep points must cut the band from the ball it joins. */
constexpr double kStepSlope = 0.6;

/** \brief The smoothed height's slope above which a labelled point parts the pieces that
 *  clearSoftPieces judges: lower than kStepSlope, so that a swelling of the body that a cord or a
 *  band crosses comes apart from it where the decoration's flank meets it. */
constexpr double kPieceSlope = 0.35;

/** \brief Per point, whether it is a labelled step: a labelled point, not a stray, whose smoothed
 *  height's slope exceeds \a slope (kStepSlope, kPieceSlope). A point's slope does not depend on
 *  the labels, and the body filter only clears labels: found once, the steps serve each of its
 *  rules. */
std::vector<char>
stepPoints(const Eigen::Matrix2Xd& chart, const std::vector<float>& smoothed, const detail::NeighbourTable& neighbours,
           const std::vector<char>& strays, int k, int ks, double radius, const std::vector<std::uint32_t>& labels,
           double slope)
{
  std::vector<char> step(labels.size(), 0);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] && !strays[i])
      step[i] = smoothedGradient(chart, smoothed, neighbours, strays, i, k, ks, radius).norm() > slope;
  return step;
}

/** \brief The basin (root in \a parent) that most of \a roots (one per neighbour, possibly merged
 *  since) lie in; among equals the first by \a before. */
template <typename Before>
int
mostFrequentRoot(std::vector<int>& parent, std::vector<int>& roots, const Before& before)
{
  for (int& root : roots)
    root = detail::findRoot(parent, root);
  std::sort(roots.begin(), roots.end());
  int best = roots.front(), best_count = 0;
  for (std::size_t a = 0; a < roots.size();)
  {
    std::size_t b = a;
    while (b < roots.size() && roots[b] == roots[a])
      ++b;
    const int count = static_cast<int>(b - a);
    if (count > best_count || (count == best_count && before(roots[a], best)))
    {
      best = roots[a];
      best_count = count;
    }
    a = b;
  }
  return best;
}

/** \brief Clears the labels of the smooth humps (HeightRefinementParameters::min_hump_plateau). The
 *  labelled points but the \a step points fall into the basins of the smoothed height's maxima: a
 *  watershed from the top down over the first \a ks neighbours, where a basin whose maximum stands
 *  less than \a prominence above the saddle at which it meets a higher one joins it, and a point
 *  joins the basin that most of its neighbours reached so far lie in. A basin whose maximum exceeds
 *  \a tall and whose median height is under \a plateau of its maximum is a swelling of the body (a
 *  foot's ball), not decoration, which stands on a plateau. Unlike the rules on parts, a hump that
 *  joins a band is cleared while the band keeps its labels: the band's step, which no basin
 *  crosses, parts the band's plateau from the hump and from the skirt below it (a basin that
 *  flowed down the step took the skirt, and the band was judged by the skirt's heights). */
void
clearSmoothHumps(const std::vector<float>& smoothed, const std::vector<char>& step,
                 const detail::NeighbourTable& neighbours, const std::vector<char>& strays, int k, int ks, double tall,
                 double plateau, double prominence, std::vector<std::uint32_t>& labels)
{
  std::vector<int> order;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] && !strays[i] && !step[i])
      order.push_back(static_cast<int>(i));
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return smoothed[a] > smoothed[b] || (smoothed[a] == smoothed[b] && a < b); });
  std::vector<int> parent(labels.size(), -1);  // -1: not reached yet
  std::vector<float> top(labels.size(), 0.f);  // a basin's maximum, at its root
  auto higher = [&top](int a, int b) { return top[a] > top[b] || (top[a] == top[b] && a < b); };
  std::vector<int> roots;
  for (const int i : order)
  {
    roots.clear();  // the basin of each neighbour reached so far
    for (int j = 1; j < ks; ++j)
    {
      const int g = neighbours[static_cast<std::size_t>(i) * k + j];
      if (parent[g] >= 0)
        roots.push_back(detail::findRoot(parent, g));
    }
    if (roots.empty())  // a maximum: a new basin
    {
      parent[i] = i;
      top[i] = smoothed[i];
      continue;
    }
    const int highest = *std::min_element(roots.begin(), roots.end(), higher);
    for (const int root : roots)
      if (root != highest && top[root] - smoothed[i] < prominence)
        parent[root] = highest;
    parent[i] = mostFrequentRoot(parent, roots, higher);
  }
  std::vector<int> hump(labels.size(), -1);  // index of each tall basin's root
  std::vector<std::vector<float>> heights;
  std::vector<float> maxima;  // each tall basin's top
  for (const int i : order)
  {
    const int root = detail::findRoot(parent, i);
    if (!(top[root] > tall))
      continue;
    if (hump[root] < 0)
    {
      hump[root] = static_cast<int>(heights.size());
      heights.emplace_back();
      maxima.push_back(top[root]);
    }
    heights[hump[root]].push_back(smoothed[i]);
  }
  std::vector<char> smooth(heights.size());
  for (std::size_t b = 0; b < heights.size(); ++b)
    smooth[b] = percentile(heights[b], 0.5) < plateau * maxima[b];
  for (const int i : order)
  {
    const int b = hump[detail::findRoot(parent, i)];
    if (b >= 0 && smooth[b])
      labels[i] = 0;
  }
}

/** \brief Per part (labelledParts' \a part and \a rim, \a count parts): the share of its rim points
 *  that have one of their first \a ks neighbours among the \a marked points (0 for a part without
 *  rim). */
std::vector<double>
rimShareBordering(const std::vector<int>& part, const std::vector<char>& rim, const std::vector<std::uint32_t>& marked,
                  const detail::NeighbourTable& neighbours, int k, int ks, int count)
{
  std::vector<int> rims(count, 0), bordering(count, 0);
  for (std::size_t i = 0; i < part.size(); ++i)
  {
    if (part[i] < 0 || !rim[i])
      continue;
    ++rims[part[i]];
    for (int j = 1; j < ks; ++j)
      if (marked[neighbours[i * k + j]])
      {
        ++bordering[part[i]];
        break;
      }
  }
  std::vector<double> share(count, 0.);
  for (int c = 0; c < count; ++c)
    if (rims[c] > 0)
      share[c] = static_cast<double>(bordering[c]) / rims[c];
  return share;
}

/** \brief A piece whose rim borders cleared points over more than this share of it is their flank
 *  (a ring round an ankle bone's core: 0.44-0.70), not a piece of decoration they had joined (a
 *  band or a cord joined to a foot: 0-0.15). */
constexpr double kFlankShare = 0.3;

/** \brief The points labelled in \a before and not in \a after. */
std::vector<std::uint32_t>
clearedBetween(const std::vector<std::uint32_t>& before, const std::vector<std::uint32_t>& after)
{
  std::vector<std::uint32_t> cleared(before.size());
  for (std::size_t i = 0; i < before.size(); ++i)
    cleared[i] = before[i] && !after[i];
  return cleared;
}

/** \brief The pairs (a, b) of parts (labelledParts' \a part) with part a body and part b not
 *  (\a body) that an unlabelled point, not a stray, has both among its first \a ks neighbours:
 *  parts a gap of one point apart. Ascending. */
std::vector<std::pair<int, int>>
partsAcrossAGap(const std::vector<int>& part, const std::vector<char>& body, const detail::NeighbourTable& neighbours,
                const std::vector<char>& strays, int k, int ks)
{
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> near;
  for (std::size_t i = 0; i < part.size(); ++i)
  {
    if (part[i] >= 0 || strays[i])
      continue;
    near.clear();
    for (int j = 1; j < ks; ++j)
    {
      const int g = neighbours[i * k + j];
      if (part[g] >= 0)
        near.push_back(part[g]);
    }
    for (const int a : near)
      for (const int b : near)
        if (body[a] && !body[b])
          pairs.emplace_back(a, b);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

/** \brief Clears the labels of the parts that are body (isBody), then those of the wide regions of
 *  the parts left (clearWideRegions), then those of the pieces left that are body or the cleared
 *  regions' flanks. */
void
clearBodyParts(const Eigen::Matrix3Xf& points, const Eigen::Matrix2Xd& chart, const std::vector<float>& smoothed,
               const std::vector<float>& spread, const detail::NeighbourTable& neighbours,
               const std::vector<char>& strays, int k, int ks, double radius,
               const HeightRefinementParameters& parameters, std::vector<std::uint32_t>& labels)
{
  std::vector<int> part;
  std::vector<char> rim;
  const int count = labelledParts(labels, neighbours, strays, k, ks, part, rim);
  if (count == 0)
    return;
  const std::vector<PartShape> shapes =
      partShapes(chart, smoothed, spread, neighbours, strays, k, ks, radius, part, rim, count);
  // The limb's extent along s: its points' 0.2 and 99.8 percentiles (strays past the ends left out).
  std::vector<float> along(labels.size());
  for (std::size_t i = 0; i < along.size(); ++i)
    along[i] = static_cast<float>(chart(0, static_cast<Eigen::Index>(i)));
  const double limb_low = percentile(along, 0.002), limb_high = percentile(along, 0.998);
  std::vector<char> body(count);
  for (int c = 0; c < count; ++c)
    body[c] = isBody(shapes[c], parameters, radius, limb_low, limb_high);
  // A part split off decoration by a gap of one point is judged with it, as it would have been
  // joined (docs/design.md §6.5 (11)): the two halves of a garter band that one point parts.
  std::vector<char> rescued(count, 0);
  for (const auto& [a, b] : partsAcrossAGap(part, body, neighbours, strays, k, ks))
  {
    if (rescued[a] || !(shapes[a].peak >= proudHeight(parameters, radius)))
      continue;
    std::vector<int> both(part.size(), -1);
    for (std::size_t i = 0; i < part.size(); ++i)
      if (part[i] == a || part[i] == b)
        both[i] = 0;
    const PartShape joined = partShapes(chart, smoothed, spread, neighbours, strays, k, ks, radius, both, rim, 1)[0];
    rescued[a] = !isBody(joined, parameters, radius, limb_low, limb_high);
  }
  for (int c = 0; c < count; ++c)
    body[c] = body[c] && !rescued[c];
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (part[i] >= 0 && body[part[i]])
      labels[i] = 0;
  // The wide regions of the parts left whose rim is no sharp step (it rises over more than 0.6 of
  // max_rim_rise, 0.27 R; a sharp step's rise is about the smoothing's width: the presets 0.19-0.26
  // R, a band 0.95 R wide 0.20-0.23 R): a foot's sole (0.42 R), also where it joined a band or a
  // cord (0.29-0.42 R). They are cleared, and the pieces left judged by the same rules.
  const double half_width = 0.5 * (parameters.max_part_width > 0. ? parameters.max_part_width : 0.8 * radius);
  const double soft_rim = 0.6 * (parameters.max_rim_rise > 0. ? parameters.max_rim_rise : 0.45 * radius);
  bool open = false;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (part[i] >= 0 && (body[part[i]] || !(shapes[part[i]].rim_rise > soft_rim)))
      part[i] = -1;
    else if (part[i] >= 0)
      open = true;
  if (!open)
    return;
  const std::vector<std::uint32_t> opened = labels;
  if (!clearWideRegions(points, neighbours, k, ks, part, rim, half_width, labels))
    return;
  const int pieces = labelledParts(labels, neighbours, strays, k, ks, part, rim);
  if (pieces == 0)
    return;
  const std::vector<PartShape> piece_shapes =
      partShapes(chart, smoothed, spread, neighbours, strays, k, ks, radius, part, rim, pieces);
  const std::vector<double> flank =
      rimShareBordering(part, rim, clearedBetween(opened, labels), neighbours, k, ks, pieces);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (part[i] >= 0 &&
        (isBody(piece_shapes[part[i]], parameters, radius, limb_low, limb_high) || flank[part[i]] > kFlankShare))
      labels[i] = 0;
}

/** \brief The smoothed heights of each of the groups \a group (0 .. count - 1, -1 for none). */
std::vector<std::vector<float>>
groupHeights(const std::vector<int>& group, const std::vector<float>& smoothed, int count)
{
  std::vector<std::vector<float>> heights(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < group.size(); ++i)
    if (group[i] >= 0)
      heights[group[i]].push_back(smoothed[i]);
  return heights;
}

/** \brief The pieces of the labelled points cut at their steps (\a step, stepPoints): the pieces
 *  of the labelled points off them (labelledParts), each step point then joining the piece it
 *  borders first (a breadth-first spread through the first \a ks neighbours, in index order); -1
 *  off them. */
std::vector<int>
piecesBetweenSteps(const std::vector<char>& step, const detail::NeighbourTable& neighbours,
                   const std::vector<char>& strays, int k, int ks, const std::vector<std::uint32_t>& labels)
{
  const std::size_t n = labels.size();
  std::vector<std::uint32_t> flat(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    flat[i] = labels[i] && !strays[i] && !step[i];
  std::vector<int> piece;
  std::vector<char> rim;
  labelledParts(flat, neighbours, strays, k, ks, piece, rim);
  std::vector<int> front, next;
  for (std::size_t i = 0; i < n; ++i)
    if (piece[i] >= 0)
      front.push_back(static_cast<int>(i));
  while (!front.empty())
  {
    next.clear();
    for (const int i : front)
      for (int j = 1; j < ks; ++j)
      {
        const int g = neighbours[static_cast<std::size_t>(i) * k + j];
        if (step[g] && labels[g] && piece[g] < 0)
        {
          piece[g] = piece[i];
          next.push_back(g);
        }
      }
    std::sort(next.begin(), next.end());
    front.swap(next);
  }
  return piece;
}

/** \brief Clears the R-sized tops that join decoration across its step (docs/design.md §6.5 (9)). A
 *  band laid over a foot's ball makes one part of both, which passes as decoration by the band's
 *  sharp rim. Cut at its steps (piecesBetweenSteps), a piece standing higher than max_part_height
 *  (its 95th percentile) is R-sized anatomy, as a whole part would be (isBody), and a part left
 *  that borders the cleared tops over more than kFlankShare of its rim is their flank. */
void
clearTallTops(const std::vector<float>& smoothed, const std::vector<char>& step,
              const detail::NeighbourTable& neighbours, const std::vector<char>& strays, int k, int ks, double radius,
              const HeightRefinementParameters& parameters, std::vector<std::uint32_t>& labels)
{
  const std::vector<int> piece = piecesBetweenSteps(step, neighbours, strays, k, ks, labels);
  const int count = piece.empty() ? 0 : *std::max_element(piece.begin(), piece.end()) + 1;
  std::vector<std::vector<float>> heights = groupHeights(piece, smoothed, count);
  const double tallest = tallestPart(parameters, radius);
  std::vector<char> tall(static_cast<std::size_t>(count));
  for (int c = 0; c < count; ++c)
    tall[c] = percentile(heights[c], 0.95) > tallest;
  if (std::find(tall.begin(), tall.end(), 1) == tall.end())
    return;
  const std::vector<std::uint32_t> before = labels;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (piece[i] >= 0 && tall[piece[i]])
      labels[i] = 0;
  std::vector<int> part;
  std::vector<char> rim;
  const int parts = labelledParts(labels, neighbours, strays, k, ks, part, rim);
  const std::vector<double> flank =
      rimShareBordering(part, rim, clearedBetween(before, labels), neighbours, k, ks, parts);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (part[i] >= 0 && flank[part[i]] > kFlankShare)
      labels[i] = 0;
}

/** \brief Clears the soft pieces of the parts (docs/design.md §6.5 (12)): cut at the points steeper
 *  than kPieceSlope (piecesBetweenSteps), a piece whose rim is flatter than a part of its height
 *  may have (minRimSlope) is a swelling of the body that joined decoration, as a whole part of
 *  that shape would be (isBody). A piece with no rim of its own (inside steps) is left. */
void
clearSoftPieces(const Eigen::Matrix2Xd& chart, const std::vector<float>& smoothed, const std::vector<float>& spread,
                const detail::NeighbourTable& neighbours, const std::vector<char>& strays, int k, int ks, double radius,
                const HeightRefinementParameters& parameters, std::vector<std::uint32_t>& labels)
{
  const std::vector<char> steep = stepPoints(chart, smoothed, neighbours, strays, k, ks, radius, labels, kPieceSlope);
  const std::vector<int> piece = piecesBetweenSteps(steep, neighbours, strays, k, ks, labels);
  const int count = piece.empty() ? 0 : *std::max_element(piece.begin(), piece.end()) + 1;
  if (count == 0)
    return;
  std::vector<int> part;
  std::vector<char> rim;
  const int parts = labelledParts(labels, neighbours, strays, k, ks, part, rim);
  const std::vector<PartShape> shapes =
      partShapes(chart, smoothed, spread, neighbours, strays, k, ks, radius, piece, rim, count);
  // A piece that is mostly rim is a sliver between steps (a valley of a band's ornament, a flank),
  // not a swelling with a top of its own.
  std::vector<std::size_t> size(static_cast<std::size_t>(count), 0), rim_size(static_cast<std::size_t>(count), 0);
  for (std::size_t i = 0; i < piece.size(); ++i)
    if (piece[i] >= 0)
    {
      ++size[piece[i]];
      rim_size[piece[i]] += rim[i] ? 1 : 0;
    }
  std::vector<char> soft(static_cast<std::size_t>(count));
  for (int c = 0; c < count; ++c)
    soft[c] = shapes[c].has_rim && 2 * rim_size[c] < size[c] &&
              shapes[c].rim_slope < minRimSlope(shapes[c], parameters, radius);
  std::vector<std::uint32_t> cleared = labels;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (piece[i] >= 0 && soft[piece[i]])
      cleared[i] = 0;
  // A soft piece that held its part together stays: the part it leaves must still be one (a part
  // is one piece of decoration, which a swelling beside it does not hold together).
  std::vector<int> after;
  std::vector<char> after_rim;
  labelledParts(cleared, neighbours, strays, k, ks, after, after_rim);
  std::vector<int> first(static_cast<std::size_t>(parts), -1);
  std::vector<char> split(static_cast<std::size_t>(parts), 0);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (part[i] >= 0 && after[i] >= 0)
    {
      if (first[part[i]] < 0)
        first[part[i]] = after[i];
      else if (first[part[i]] != after[i])
        split[part[i]] = 1;
    }
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (part[i] >= 0 && !split[part[i]])
      labels[i] = cleared[i];
}

/** \brief Clears the labels of the parts (labelledParts) whose peak (95th percentile of their
 *  smoothed heights) exceeds \a tall and whose median height is under \a plateau of it: a smooth
 *  hump, as clearSmoothHumps finds them among the basins, judged whole (a foot's ball whose
 *  watershed falls into several basins). Run after clearTallTops: a tall top that joined a band
 *  would have made the band's part one, and the band would have gone with it. */
void
clearSmoothParts(const std::vector<float>& smoothed, const detail::NeighbourTable& neighbours,
                 const std::vector<char>& strays, int k, int ks, double tall, double plateau,
                 std::vector<std::uint32_t>& labels)
{
  std::vector<int> part;
  std::vector<char> rim;
  const int count = labelledParts(labels, neighbours, strays, k, ks, part, rim);
  std::vector<std::vector<float>> heights = groupHeights(part, smoothed, count);
  std::vector<char> smooth(static_cast<std::size_t>(count));
  for (int c = 0; c < count; ++c)
  {
    const float peak = percentile(heights[c], 0.95);
    smooth[c] = peak > tall && percentile(heights[c], 0.5) < plateau * peak;
  }
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (part[i] >= 0 && smooth[part[i]])
      labels[i] = 0;
}

/** \brief The body filter (HeightRefinementParameters::body_filter): finds the steps once
 *  (stepPoints), clears the labels of the smooth humps (clearSmoothHumps, a hump standing less
 *  than \a min_peak above its saddle joining its neighbour), then those of the parts that are
 *  body (clearBodyParts), then the tall tops that joined decoration (clearTallTops), then the
 *  smooth humps among the whole parts left (clearSmoothParts), then the soft swellings that joined
 *  decoration (clearSoftPieces). */
void
dropBodyParts(const Eigen::Matrix3Xf& points, const Eigen::Matrix2Xd& chart, const std::vector<float>& smoothed,
              const std::vector<float>& spread, const detail::NeighbourTable& neighbours,
              const std::vector<char>& strays, int k, int ks, double radius, double min_peak,
              const HeightRefinementParameters& parameters, std::vector<std::uint32_t>& labels)
{
  const double tall_hump = 0.6 * tallestPart(parameters, radius);
  const std::vector<char> step = stepPoints(chart, smoothed, neighbours, strays, k, ks, radius, labels, kStepSlope);
  if (parameters.min_hump_plateau > 0.)
    clearSmoothHumps(smoothed, step, neighbours, strays, k, ks, tall_hump, parameters.min_hump_plateau, min_peak,
                     labels);
  clearBodyParts(points, chart, smoothed, spread, neighbours, strays, k, ks, radius, parameters, labels);
  clearTallTops(smoothed, step, neighbours, strays, k, ks, radius, parameters, labels);
  if (parameters.min_hump_plateau > 0.)
    clearSmoothParts(smoothed, neighbours, strays, k, ks, tall_hump, parameters.min_hump_plateau, labels);
  clearSoftPieces(chart, smoothed, spread, neighbours, strays, k, ks, radius, parameters, labels);
}

/** \brief The k nearest of sorted point \a q in cell \a c (its keys sorted in the block returned in \a used,
 *  if given) and its k-th squared distance: from \a block, its cell's candidates within
 *  first_reach, widened ring by ring (into \a wider) until the k-th distance lies within the
 *  block's clearance. \a bound: an upper bound of the k-th squared distance, or infinity. */
float
kNearest(const ChartGrid& grid, Eigen::Index q, long c, int k, long first_reach, CandidateBlock& block,
         CandidateBlock& wider, float bound, const CandidateBlock** used)
{
  const long widest = std::max(grid.cells_s, grid.cells_theta);
  const float x = grid.x[q], y = grid.y[q], z = grid.z[q];
  float kth = block.nearest(x, y, z, k, bound);
  const CandidateBlock* held = &block;
  const auto clears = [&](long reach) { return kth <= static_cast<float>(reach * grid.inner * reach * grid.inner); };
  for (long reach = first_reach; !clears(reach) && reach < widest;)
  {
    // The k-th distance found bounds the true one: the block that clears it holds the k nearest
    // (one ring more while fewer than k were found). A stray point far off the surface gets its
    // block at once, not ring by ring.
    long next = reach + 1;
    if (std::isfinite(kth))
    {
      next = std::max(next,
                      static_cast<long>(std::min(std::ceil(std::sqrt(kth) / grid.inner), static_cast<double>(widest))));
      while (next < widest && !clears(next))
        ++next;
    }
    reach = std::min(next, widest);
    wider.gather(grid, c / grid.cells_theta, c % grid.cells_theta, reach);
    kth = wider.nearest(x, y, z, k, 1.001f * kth);  // the block's k-th bounds the wider one's
    held = &wider;
  }
  if (used)
    *used = held;
  return kth;
}

}  // namespace

namespace detail
{
/* The candidates of a point are the points of the cells around its own on a grid over the chart
 * (s, theta), gathered once per cell; the block is widened until the k-th distance lies within its
 * clearance: a chart distance (arc length at the smallest base radius) exceeds the 3D distance by
 * at most 1 / clearance, so the result is the exact k nearest. */
void
surfaceNeighbours(const Eigen::Matrix3Xf& points, const Eigen::Matrix2Xd& chart, double min_base_radius,
                  double clearance, int k, NeighbourTable& neighbours, std::vector<float>* sqr_distances)
{
  const Eigen::Index n = points.cols();
  const long first_reach = 2;
  // The k-th distance exceeds the surface estimate where the noise thickens the shell (a dense scan
  // of a noisy surface): the cells are sized so that 90 % of a sample of points need no wider block.
  // The result is exact whatever the cells; only the cost depends on them.
  double side = ChartGrid::nominalSide(chart, min_base_radius, k);
  auto grid_ptr = std::make_unique<ChartGrid>(points, chart, min_base_radius, clearance, side);
  {
    std::vector<float> sample;
    CandidateBlock block, wider;
    const Eigen::Index step = std::max<Eigen::Index>(1, n / 256);
    for (Eigen::Index q = 0; q < n; q += step)
    {
      const long c = grid_ptr->cellOf(chart.col(grid_ptr->order[q]));
      block.gather(*grid_ptr, c / grid_ptr->cells_theta, c % grid_ptr->cells_theta, first_reach);
      sample.push_back(std::sqrt(
          kNearest(*grid_ptr, q, c, k, first_reach, block, wider, std::numeric_limits<float>::infinity(), nullptr)));
    }
    const double needed = static_cast<double>(percentile(sample, 0.9)) / (first_reach * ChartGrid::chord_clearance);
    if (std::isfinite(needed) && needed > 1.05 * side)
    {
      side = needed;
      grid_ptr = std::make_unique<ChartGrid>(points, chart, min_base_radius, clearance, side);
    }
  }
  const ChartGrid& grid = *grid_ptr;
  neighbours.assign(static_cast<std::size_t>(n) * k, 0);
  if (sqr_distances)
    sqr_distances->assign(static_cast<std::size_t>(n) * k, 0.f);
  const long cell_count = grid.cells_s * grid.cells_theta;
#pragma omp parallel
  {
    CandidateBlock block, wider;
    std::vector<std::pair<Eigen::Index, float>> done;  // a point done and its k-th distance (squared)
#pragma omp for schedule(dynamic, 8)
    for (long c = 0; c < cell_count; ++c)
    {
      if (grid.start[c] == grid.start[c + 1])
        continue;
      block.gather(grid, c / grid.cells_theta, c % grid.cells_theta, first_reach);
      // The k nearest of a nearby point q already done are k points within |p - q| + (q's k-th
      // distance) of this one p: that bounds p's k-th distance (a bound too loose only costs time,
      // never a miss). q: the nearest of the points done so far in this cell and the last of the
      // thread's previous one.
      if (!done.empty())
        done.erase(done.begin(), done.end() - 1);
      for (std::size_t q = grid.start[c]; q < grid.start[c + 1]; ++q)
      {
        const auto m = static_cast<Eigen::Index>(q);
        const auto sqrTo = [&](float px, float py, float pz) {
          return (grid.x[m] - px) * (grid.x[m] - px) + (grid.y[m] - py) * (grid.y[m] - py) +
                 (grid.z[m] - pz) * (grid.z[m] - pz);
        };
        float bound = std::numeric_limits<float>::infinity();
        if (!done.empty())
        {
          float closest_distance = std::numeric_limits<float>::infinity(), closest_kth = 0.f;
          for (const auto& [p, kth] : done)
          {
            const float distance = sqrTo(grid.x[p], grid.y[p], grid.z[p]);
            if (distance < closest_distance)
              closest_distance = distance, closest_kth = kth;
          }
          const float reach = std::sqrt(closest_distance) + std::sqrt(closest_kth);
          bound = 1.001f * reach * reach;
        }
        const CandidateBlock* used = nullptr;
        const float kth = kNearest(grid, m, c, k, first_reach, block, wider, bound, &used);
        if (std::isfinite(kth))
          done.emplace_back(m, kth);
        const std::size_t row = static_cast<std::size_t>(grid.order[q]) * k;
        for (int j = 0; j < k; ++j)
          neighbours[row + j] = static_cast<int>(used->keys[j] & 0xffffffffu);
        if (sqr_distances)
          for (int j = 0; j < k; ++j)
            (*sqr_distances)[row + j] = keyDistance(used->keys[j]);
      }
    }
  }
}

double
chartClearance(const BSplineSurface& surface, double max_radius)
{
  // Curvature of the axis: turn of the tangent over a step of about a tenth of the radius.
  const double s0 = surface.getMinS(), s1 = surface.getMaxS();
  const double step = std::max((s1 - s0) / 1000., 0.1 * surface.getRadius());
  double kappa = 0.;
  Eigen::Matrix3d a, b;
  surface.centre(s0, a);
  for (double s = s0 + step; s <= s1 + 0.5 * step; s += step)
  {
    surface.centre(s, b);
    kappa = std::max(kappa, (b.col(0) - a.col(0)).norm() / step);
    a = b;
  }
  const double clearance = 1. - kappa * std::max(max_radius, 0.);
  return std::isfinite(clearance) ? std::clamp(clearance, 0.25, 1.) : 0.25;
}

std::vector<int>
chartCellOrder(const Eigen::Matrix2Xd& chart, double min_base_radius, double points_per_cell)
{
  const Eigen::Index n = chart.cols();
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  const double circumference = 2. * M_PI * min_base_radius;
  if (n == 0 || !chart.allFinite() || !std::isfinite(circumference) || !(circumference > 0.))
    return order;
  const double s_min = chart.row(0).minCoeff(), length = chart.row(0).maxCoeff() - s_min;
  if (!std::isfinite(length))
    return order;
  const auto cellsAt = [&](double side) { return (length / side + 1.) * (circumference / side + 1.); };
  double side = std::sqrt(std::max(length, 1e-12) * circumference * points_per_cell / static_cast<double>(n));
  if (!(side > 0.) || !std::isfinite(side))
    side = 1.;
  while (!(cellsAt(side) <= static_cast<double>(n) + points_per_cell))  // a huge or degenerate chart
    side *= 2.;
  const long cells_s = static_cast<long>(length / side) + 1;
  const long cells_theta = std::max(1L, static_cast<long>(circumference / side));
  std::vector<long> cell(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    cell[i] = std::clamp(static_cast<long>((chart(0, i) - s_min) / side), 0L, cells_s - 1) * cells_theta +
              std::clamp(static_cast<long>(chart(1, i) / (2. * M_PI) * static_cast<double>(cells_theta)), 0L,
                         cells_theta - 1);
  detail::sortByCell(cell, static_cast<std::size_t>(cells_s * cells_theta), order);
  return order;
}

ChartEntries
arrangeOnChart(const BSplineSurface& surface, const HugePageVector<Eigen::Vector4d>& located)
{
  const std::size_t count = located.size();
  std::vector<std::size_t> entry;
  entry.reserve(count);
  double min_base_radius = std::numeric_limits<double>::max(), max_radius = 0.;
  for (std::size_t e = 0; e < count; ++e)
    if (located[e].allFinite())
    {
      entry.push_back(e);
      min_base_radius = std::min(min_base_radius, located[e](3));
      max_radius = std::max(max_radius, located[e](2));
    }
  const std::size_t n = entry.size();
  // Where the limb ends in a closed shape (a foot, a fist) the base radius comes near zero, or below
  // it where the spline overshoots at the tip: the chart grid's columns are sized at a twentieth of
  // R at least (the neighbour search stays exact wherever the base is wider than that).
  min_base_radius = std::max(min_base_radius, 0.05 * surface.getRadius());
  // Strays past the base surface's ends (its fit leaves a far tail out) sit in the chart at most
  // two knot intervals beyond them: a chart as long as its farthest stray made every cell as large
  // (four strays up to 1.8e5 R off made the 90k arm's refinement 30 times slower). Chart distances
  // only shrink, so the neighbour search stays exact; the heights keep the true coordinates.
  const double knot = (surface.getMaxS() - surface.getMinS()) / surface.getIntervalsS();
  const double chart_lo = surface.getMinS() - 2. * knot, chart_hi = surface.getMaxS() + 2. * knot;
  Eigen::Matrix2Xd chart(2, static_cast<Eigen::Index>(n));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pf = 0; pf < static_cast<std::ptrdiff_t>(n); ++pf)
  {
    const Eigen::Vector4d& c = located[entry[static_cast<std::size_t>(pf)]];
    chart.col(pf) << std::clamp(c(0), chart_lo, chart_hi), c(1);
  }
  // The entries in a spatial order, so that the neighbour search, the smoothing and the strips read
  // neighbours near in memory (the indices' order need not be spatial); arrival keeps each one's
  // place in the indices' order, for what must not depend on the order.
  std::vector<int> arrival = chartCellOrder(chart, min_base_radius, 16.);
  chart = chart(Eigen::all, arrival).eval();
  {
    std::vector<std::size_t> placed(n);
    for (std::size_t f = 0; f < n; ++f)
      placed[f] = entry[static_cast<std::size_t>(arrival[f])];
    entry.swap(placed);
  }
  ChartEntries arranged;
  arranged.entry = std::move(entry);
  arranged.chart = std::move(chart);
  arranged.arrival = std::move(arrival);
  arranged.min_base_radius = min_base_radius;
  arranged.max_radius = max_radius;
  return arranged;
}

std::vector<char>
seedFlags(const pcl::Indices& indices, std::size_t cloud_size, const ChartEntries& arranged, const pcl::Indices& seeds)
{
  const std::size_t n = arranged.entry.size();
  // Serial: repeated indices keep their last entry in the indices' order.
  std::vector<int> position(cloud_size, -1), place(n);
  for (std::size_t f = 0; f < n; ++f)
    place[static_cast<std::size_t>(arranged.arrival[f])] = static_cast<int>(f);
  for (const int f : place)
    position[indices[arranged.entry[static_cast<std::size_t>(f)]]] = f;
  std::vector<char> flags(n, 0);
  for (const auto index : seeds)
    if (index >= 0 && static_cast<std::size_t>(index) < cloud_size && position[index] >= 0)
      flags[position[index]] = 1;
  return flags;
}

double
defaultHeightWeight(const Eigen::Matrix2Xd& chart, double radius, double sigma)
{
  if (chart.cols() == 0 || !(sigma > 0.) || !std::isfinite(sigma))
    return 1.;
  const double area = (chart.row(0).maxCoeff() - chart.row(0).minCoeff()) * 2. * M_PI * radius;
  const double spacing = std::sqrt(area / static_cast<double>(chart.cols()));
  const double weight = spacing / (2. * sigma);
  return weight < 1. ? weight : 1.;  // NaN (a non-finite extent or radius): 1, the 3D nearest
}

Eigen::Matrix3Xf
loweredPositions(const BSplineSurface& surface, const Eigen::Matrix3Xf& points, const Eigen::Matrix2Xd& chart,
                 const Eigen::VectorXd& heights, double weight)
{
  Eigen::Matrix3Xf lowered(3, points.cols());
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < points.cols(); ++i)
  {
    Eigen::Matrix3d frame;
    const Eigen::Vector3d p = points.col(i).cast<double>();
    const Eigen::Vector3d q = p - surface.centre(chart(0, i), frame);
    const Eigen::Vector3d radial = q - q.dot(frame.col(0)) * frame.col(0);
    const double r = radial.norm();
    if (r > 0.)
      lowered.col(i) = (p + (weight - 1.) * heights(i) / r * radial).cast<float>();
    else
      lowered.col(i) = points.col(i);
  }
  return lowered;
}

namespace
{
/** \brief What the blob analysis of a sample hands on to the points it stands for (refineByHeight
 *  on a dense cloud): per sample point, the height a point near it must exceed to be labelled
 *  without a local peak (peak_fraction of its blob's maximum) and with one (peak_fraction of its
 *  local peak; on a labelled part, of the peak of its own flank where that is lower:
 *  extendToFlankTops); infinity off the accepted blobs. \a body: labelled, then cleared by the body
 *  filter. \a flank: peak_fraction of the peak of the point's own flank, or of its valley's where
 *  that is lower (valleyPeak). */
struct BlobThresholds
{
  std::vector<float> above, local, flank;
  std::vector<char> body;
};

/** \brief The smoothed heights (the mean over each point's first \a ks neighbours that are not
 *  strays, into \a smoothed) and the blob points: those that are not strays and whose smoothed
 *  height exceeds \a blob_threshold. */
std::vector<char>
smoothHeights(const Eigen::VectorXd& heights, const NeighbourTable& neighbours, const std::vector<char>& strays, int k,
              int ks, double blob_threshold, std::vector<float>& smoothed)
{
  const std::size_t n = static_cast<std::size_t>(heights.size());
  std::vector<char> raised(n, 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pi = 0; pi < static_cast<std::ptrdiff_t>(n); ++pi)
  {
    const auto i = static_cast<std::size_t>(pi);
    smoothed[i] = neighbourhoodHeight(heights, neighbours, strays, i, k, ks);
    raised[i] = !strays[i] && smoothed[i] > blob_threshold;
  }
  return raised;
}

/** \brief The blobs: the raised points connected through their first \a ks neighbours. The blob of
 *  each point (-1 where not raised) into \a blob; returns the number of blobs. */
int
findBlobs(const std::vector<char>& raised, const NeighbourTable& neighbours, int k, int ks, std::vector<int>& blob)
{
  const std::size_t n = raised.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < n; ++i)
    if (raised[i])
      for (int j = 1; j < ks; ++j)
      {
        const int g = neighbours[i * k + j];
        if (!raised[g])
          continue;
        const int a = findRoot(parent, static_cast<int>(i)), b = findRoot(parent, g);
        if (a != b)
          parent[std::max(a, b)] = std::min(a, b);
      }
  blob.assign(n, -1);
  std::vector<int> root_blob(n, -1);
  int blob_count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (raised[i])
    {
      const int root = findRoot(parent, static_cast<int>(i));
      if (root_blob[root] < 0)
        root_blob[root] = blob_count++;
      blob[i] = root_blob[root];
    }
  return blob_count;
}

/** \brief The area point \a i stands for: the disc of its (ks - 1) nearest others, whose squared
 *  reach is \a spread[i] (neighbourhoods). */
double
pointArea(const std::vector<float>& spread, std::size_t i, int ks)
{
  return M_PI * spread[i] / (ks - 1);
}

/** \brief Which of the \a blob_count blobs are accepted: those of area at least \a min_area (each
 *  point standing for the disc of its (ks - 1) nearest) or holding a seed, whose peak_percentile of
 *  the smoothed heights exceeds \a min_peak. */
std::vector<char>
acceptBlobs(const std::vector<int>& blob, int blob_count, const std::vector<float>& spread,
            const std::vector<char>& seeds, const std::vector<float>& smoothed, int ks, double min_area,
            double min_peak, double peak_percentile)
{
  std::vector<double> area(blob_count, 0.);
  std::vector<char> seeded(blob_count, 0);
  std::vector<std::vector<float>> blob_heights(blob_count);
  for (std::size_t i = 0; i < blob.size(); ++i)
    if (blob[i] >= 0)
    {
      area[blob[i]] += pointArea(spread, i, ks);
      seeded[blob[i]] = seeded[blob[i]] || seeds[i];
      blob_heights[blob[i]].push_back(smoothed[i]);
    }
  std::vector<char> accepted(blob_count, 0);
  for (int b = 0; b < blob_count; ++b)
    accepted[b] = (area[b] >= min_area || seeded[b]) && percentile(blob_heights[b], peak_percentile) > min_peak;
  return accepted;
}

/** \brief The highest smoothed height of each accepted blob (0 for the others). */
std::vector<float>
blobMaxima(const std::vector<int>& blob, const std::vector<char>& accepted, const std::vector<float>& smoothed)
{
  std::vector<float> blob_max(accepted.size(), 0.f);
  for (std::size_t i = 0; i < blob.size(); ++i)
    if (blob[i] >= 0 && accepted[blob[i]])
      blob_max[blob[i]] = std::max(blob_max[blob[i]], smoothed[i]);
  return blob_max;
}

/** \brief The members of the local-peak strips (labelBlobs) in cells of the chart, with the strips'
 *  geometry: a strip from a point runs uphill along the gradient of the smoothed height,
 *  peak_radius long and a sixth of it wide (a disc of that radius where there is no gradient). */
struct PeakGrid
{
  /** \brief A member: its chart position, smoothed height and blob (a strip keeps its own blob's). */
  struct Member
  {
    double s, theta;
    float height;
    int blob;
  };
  double radius = 1., peak_radius = 1., half_width = 1.;
  double s_min = 0., cell = 1., cell_theta = 1.;
  double reach = 1.;  ///< cells from a point's own to the edge of its disc
  int around = 1;
  long cells_s = 1;
  std::vector<Member> members;                    ///< by cell, in column order within a cell
  std::vector<std::size_t> start;                 ///< the members [start[c], start[c + 1]) of cell c
  std::vector<std::pair<long, long>> point_cell;  ///< the cell (is, it) of each accepted blob point

  /** \brief The cell (is, it), cyclic around; -1 for a row outside the chart (which holds no members). */
  long
  index(long is, long it) const
  {
    if (is < 0 || is >= cells_s)
      return -1;
    return is * around + ((it % around) + around) % around;
  }

  /** \brief Cell offsets within the grid's own bounds (a row outside the chart holds nothing, a
   *  cyclic row has `around` columns): a radius far below the peak radius would overflow an int. */
  int
  rowOffset(double offset) const
  {
    return static_cast<int>(std::clamp(offset, -static_cast<double>(cells_s), static_cast<double>(cells_s)));
  }
  int
  columnOffset(double offset) const
  {
    return static_cast<int>(std::clamp(offset, -static_cast<double>(around + 1), static_cast<double>(around + 1)));
  }
};

/** \brief Every how many-th accepted blob point is a strip member. A strip's percentile needs a few
 *  hundred heights, not all: on a denser scan only every stride-th blob point (by a hash of its
 *  index: spatially random, deterministic) is a member, so that a strip holds about
 *  \a peak_members of them whatever the density (the cost stays linear). */
std::uint64_t
memberStride(const std::vector<int>& blob, const std::vector<char>& accepted, const std::vector<float>& spread, int ks,
             double peak_radius, double peak_members)
{
  const double strip_area = peak_radius * peak_radius / 6.;
  double point_area = 0.;
  std::size_t blob_points = 0;
  for (std::size_t i = 0; i < blob.size(); ++i)
    if (blob[i] >= 0 && accepted[blob[i]])
    {
      point_area += pointArea(spread, i, ks);
      ++blob_points;
    }
  return blob_points > 0 ? std::max<std::uint64_t>(
                               1, static_cast<std::uint64_t>(strip_area / (point_area / blob_points) / peak_members))
                         : 1;
}

/** \brief The local-peak grid of the accepted blobs. Cells half the strip wide (larger where that
 *  would make more than about 4 per point: a tiny given radius; the strips find the same members in
 *  any cells, only the cost changes). Cells a third of the strip long made a strip scan ten members
 *  for each it kept (1000 a point at 1M): these scan fewer (smaller ones cost more cell visits than
 *  they save). */
PeakGrid
peakGrid(const Eigen::Matrix2Xd& chart, const std::vector<int>& blob, const std::vector<char>& accepted,
         const std::vector<float>& spread, const std::vector<float>& smoothed, const std::vector<int>& arrival, int ks,
         double radius, double peak_radius)
{
  const std::size_t n = blob.size();
  const double peak_members = 50.;  // heights per strip for its percentile (the 90k presets: 20-40)
  PeakGrid grid;
  grid.radius = radius;
  grid.peak_radius = peak_radius;
  grid.half_width = peak_radius / 12.;
  grid.s_min = chart.row(0).minCoeff();
  const double s_length = chart.row(0).maxCoeff() - grid.s_min;
  const double most_cells = std::max(4. * static_cast<double>(n), 65536.);
  grid.cell = peak_radius / 12.;
  while ((s_length / grid.cell + 1.) * (2. * M_PI * radius / grid.cell + 1.) > most_cells)
    grid.cell *= 2.;
  grid.around = std::max(1, static_cast<int>(std::lround(2. * M_PI * radius / grid.cell)));
  grid.cell_theta = 2. * M_PI / grid.around;
  grid.cells_s = static_cast<long>(s_length / grid.cell) + 1;
  grid.reach = std::ceil(peak_radius / std::min(grid.cell, grid.cell_theta * radius));
  const std::uint64_t stride = memberStride(blob, accepted, spread, ks, peak_radius, peak_members);
  std::vector<PeakGrid::Member> members;
  std::vector<long> member_cell;
  grid.point_cell.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    if (blob[i] >= 0 && accepted[blob[i]])
    {
      grid.point_cell[i] = {static_cast<long>((chart(0, i) - grid.s_min) / grid.cell),
                            static_cast<long>(chart(1, i) / grid.cell_theta)};
      if ((static_cast<std::uint64_t>(arrival[i]) * 0x9E3779B97F4A7C15ull >> 32) % stride == 0)
      {
        members.push_back({chart(0, i), chart(1, i), smoothed[i], blob[i]});
        member_cell.push_back(grid.index(grid.point_cell[i].first, grid.point_cell[i].second));
      }
    }
  std::vector<std::size_t> order;
  grid.start = detail::sortByCell(member_cell, static_cast<std::size_t>(grid.cells_s * grid.around), order);
  grid.members.resize(members.size());
  for (std::size_t m = 0; m < order.size(); ++m)
    grid.members[m] = members[order[m]];
  return grid;
}

/** \brief A strip from a point: along the unit \a dir from \a from to \a to, half the grid's
 *  half_width across. */
struct StripExtent
{
  Eigen::Vector2d dir;
  double from, to;
};

/** \brief The cell offsets a strip from a point reaches (its disc where \a strip is null), along s
 *  [ds_lo, ds_hi] and around [dt_lo, dt_hi]: its bounding box; every column once on a thin limb. */
struct StripBox
{
  int ds_lo, ds_hi, dt_lo, dt_hi;
  bool every_column;
};

StripBox
stripBox(const PeakGrid& grid, const StripExtent* strip)
{
  StripBox box{grid.rowOffset(-grid.reach), grid.rowOffset(grid.reach), grid.columnOffset(-grid.reach),
               grid.columnOffset(grid.reach), false};
  if (strip)
  {
    const Eigen::Vector2d tip = strip->to * strip->dir, back = strip->from * strip->dir;
    const double margin = grid.half_width, arc = grid.cell_theta * grid.radius;
    box.ds_lo = grid.rowOffset(std::floor((std::min(tip(0), back(0)) - margin) / grid.cell) - 1.);
    box.ds_hi = grid.rowOffset(std::ceil((std::max(tip(0), back(0)) + margin) / grid.cell) + 1.);
    box.dt_lo = grid.columnOffset(std::floor((std::min(tip(1), back(1)) - margin) / arc) - 1.);
    box.dt_hi = grid.columnOffset(std::ceil((std::max(tip(1), back(1)) + margin) / arc) + 1.);
  }
  box.every_column = box.dt_hi - box.dt_lo + 1 > grid.around;
  if (box.every_column)
  {
    box.dt_lo = 0;
    box.dt_hi = grid.around - 1;
  }
  return box;
}

/** \brief The members of blob \a b in the strip \a strip from point \a i (with their distance
 *  along it, into \a along), or in its disc of the peak radius where \a strip is null (their
 *  heights, into \a heights). */
void
gatherMembers(const PeakGrid& grid, const Eigen::Matrix2Xd& chart, std::size_t i, int b, const StripExtent* strip,
              std::vector<std::pair<float, float>>& along, std::vector<float>& heights)
{
  const StripBox box = stripBox(grid, strip);
  const double peak_radius = grid.peak_radius, half_width = grid.half_width, arc = grid.cell_theta * grid.radius;
  const auto [is, it] = grid.point_cell[i];
  for (int ds = box.ds_lo; ds <= box.ds_hi; ++ds)
  {
    // A strip crosses only some of the box's cells of a row: those of its extent around within
    // the row's band along s (padded for rounding), one cell more on each side as for the box.
    int row_lo = box.dt_lo, row_hi = box.dt_hi;
    if (strip && !box.every_column)
    {
      const double pad = 1e-6 * peak_radius;
      const double band = grid.s_min + static_cast<double>(is + ds) * grid.cell - chart(0, i);
      double t_lo, t_hi;
      if (!rectangleSpanInBand(strip->dir, strip->from - pad, strip->to + pad, half_width + pad, band - pad,
                               band + grid.cell + pad, t_lo, t_hi))
        continue;
      row_lo = std::max(box.dt_lo, static_cast<int>(std::floor(t_lo / arc)) - 1);
      row_hi = std::min(box.dt_hi, static_cast<int>(std::ceil(t_hi / arc)) + 1);
    }
    for (int dt = row_lo; dt <= row_hi; ++dt)
    {
      const long c = grid.index(is + ds, it + dt);
      if (c < 0)
        continue;
      for (std::size_t m = grid.start[c]; m < grid.start[c + 1]; ++m)
      {
        const PeakGrid::Member& member = grid.members[m];
        if (member.blob != b)
          continue;
        const Eigen::Vector2d d = chartOffset(chart, i, member.s, member.theta, grid.radius);
        if (!strip)
        {
          if (d.squaredNorm() <= peak_radius * peak_radius)
            heights.push_back(member.height);
          continue;
        }
        const double distance = d.dot(strip->dir), across = std::abs(d(0) * strip->dir(1) - d(1) * strip->dir(0));
        if (distance >= strip->from && distance <= strip->to && across <= half_width)
          along.emplace_back(static_cast<float>(distance), member.height);
      }
    }
  }
}

/** \brief A strip's members as they lie along it (distance uphill, smoothed height), and the
 *  heights kept for the percentile: the memory of localPeak, reused between its calls. */
struct StripMembers
{
  std::vector<std::pair<float, float>> along;
  std::vector<float> heights;
};

/** \brief The slope of the smoothed height a flank must reach for flankEnd to end it: steeper than
 *  a band's ornament (0.36 at 30 % over eight periods) and than the swellings of a body (rim slopes
 *  0.06-0.2, docs/design.md §6.5), below a bevel's (1 on the grafts). */
constexpr double kSteepFlank = 0.5;

/** \brief The mean height of a strip's members in bins of \a bin along it from \a start, as many
 *  as cover [start, start + length] (the last one takes what lies beyond); NaN for an empty bin. */
std::vector<double>
binMeans(const std::vector<std::pair<float, float>>& along, double start, double bin, double length)
{
  const int bins = static_cast<int>(std::ceil(length / bin));
  std::vector<double> sum(static_cast<std::size_t>(bins), 0.);
  std::vector<int> count(static_cast<std::size_t>(bins), 0);
  for (const auto& [distance, height] : along)
  {
    const int b = std::clamp(static_cast<int>(std::floor((distance - start) / bin)), 0, bins - 1);
    sum[b] += height;
    ++count[b];
  }
  for (int b = 0; b < bins; ++b)
    sum[b] = count[b] > 0 ? sum[b] / count[b] : std::numeric_limits<double>::quiet_NaN();
  return sum;
}

/** \brief The bin of the highest mean of \a means (binMeans; the first of equals, 0 if all are empty). */
int
highestBin(const std::vector<double>& means)
{
  int top = 0;
  for (int b = 1; b < static_cast<int>(means.size()); ++b)
    if (!std::isnan(means[b]) && (std::isnan(means[top]) || means[b] > means[top]))
      top = b;
  return top;
}

/** \brief Where the flank a strip climbs ends: of its mean heights \a means in bins of \a bin from
 *  \a start (binMeans), the end of the first bin that rises less than half the steepest rise
 *  before it, once that rise exceeds \a min_slope times the bin (the bin that holds the top), where
 *  the strip's highest bin lies two bins or more past it; infinity where the strip climbs all the
 *  way (a dome) or never steeply, or tops out at the flank's end (a bead's cap, which flattens
 *  gradually towards its apex: cut there, the beads presets lost 0.003). A bevel rises steeply to its
 *  top, the ornament of a band's top or a taller neighbour beyond it more gently or not at all: the
 *  decoration's own profile through the point ends at the top of its flank. */
double
flankEnd(const std::vector<double>& means, double start, double bin, double min_slope)
{
  double steepest = 0., last_mean = 0.;
  int last = -1;
  for (int b = 0; b < static_cast<int>(means.size()); ++b)
  {
    if (std::isnan(means[b]))
      continue;
    if (last >= 0)
    {
      const double rise = (means[b] - last_mean) / (b - last);
      if (rise < 0.5 * steepest && steepest > min_slope * bin)
        return highestBin(means) >= b + 2 ? start + (b + 1) * bin : std::numeric_limits<double>::infinity();
      steepest = std::max(steepest, rise);
    }
    last = b;
    last_mean = means[b];
  }
  return std::numeric_limits<double>::infinity();
}

/** \brief The local peaks of point \a i of blob \a b: the peak_percentile (\a q) of its blob's
 *  members in its strip uphill along \a up (unit), and of those up to the top of the point's flank
 *  (flankEnd); both that of its disc where \a strip is false. */
std::pair<float, float>
localPeak(const PeakGrid& grid, const Eigen::Matrix2Xd& chart, std::size_t i, int b, const Eigen::Vector2d& up,
          bool strip, double q, StripMembers& members)
{
  const double peak_radius = grid.peak_radius, half_width = grid.half_width;
  const StripExtent extent{up, -half_width, peak_radius};
  members.along.clear();
  members.heights.clear();
  gatherMembers(grid, chart, i, b, strip ? &extent : nullptr, members.along, members.heights);
  if (!strip)
  {
    const float peak = percentile(members.heights, q);
    return {peak, peak};
  }
  for (const auto& [distance, height] : members.along)
    members.heights.push_back(height);
  const float peak = percentile(members.heights, q);
  const double bin = 2. * half_width;
  const double end =
      flankEnd(binMeans(members.along, -half_width, bin, peak_radius + half_width), -half_width, bin, kSteepFlank);
  members.heights.clear();
  for (const auto& [distance, height] : members.along)
    if (distance < end)
      members.heights.push_back(height);
  return {peak, percentile(members.heights, q)};
}

/** \brief How long, in peak radii, the blob must run across a valley for valleyPeak: a band's
 *  ornament groove runs across the band (0.8 R on the grafts, the line 0.6 R long), the saddle
 *  between two beads of a row only across the beads (0.3 R). */
constexpr double kValleyLength = 1.2;

/** \brief The peak of point \a i where it lies in a valley of its blob's top, else infinity: behind
 *  it (against \a up, unit) its blob's mean heights in bins as long as the strip is wide dip no
 *  lower than half its own smoothed height \a own and rise above it again, as in the groove of an
 *  ornamented band and unlike on a flank, which falls to the body. Its peak is then that of the
 *  valley's own profile, across it: the peak_percentile (\a q) of the blob's members on a line
 *  through the point perpendicular to \a up, a peak radius each way, where they span at least
 *  kValleyLength peak radii of it. */
float
valleyPeak(const PeakGrid& grid, const Eigen::Matrix2Xd& chart, std::size_t i, int b, const Eigen::Vector2d& up,
           float own, double q, StripMembers& members)
{
  const double peak_radius = grid.peak_radius, half_width = grid.half_width, bin = 2. * half_width;
  const StripExtent behind{-up, -half_width, peak_radius};
  members.along.clear();
  members.heights.clear();
  gatherMembers(grid, chart, i, b, &behind, members.along, members.heights);
  double lowest = std::numeric_limits<double>::infinity();
  bool rises_again = false;
  for (const double mean : binMeans(members.along, -half_width, bin, peak_radius + half_width))
    if (mean < lowest)
      lowest = mean;
    else if (mean > own)
      rises_again = true;
  if (!(lowest >= 0.5 * own) || !rises_again)
    return std::numeric_limits<float>::infinity();
  const StripExtent across{Eigen::Vector2d(-up(1), up(0)), -peak_radius, peak_radius};
  members.along.clear();
  gatherMembers(grid, chart, i, b, &across, members.along, members.heights);
  float nearest_end = std::numeric_limits<float>::infinity(), farthest_end = -nearest_end;
  for (const auto& [distance, height] : members.along)
  {
    members.heights.push_back(height);
    nearest_end = std::min(nearest_end, distance);
    farthest_end = std::max(farthest_end, distance);
  }
  if (!(farthest_end - nearest_end >= kValleyLength * peak_radius))
    return std::numeric_limits<float>::infinity();
  return percentile(members.heights, q);
}

/** \brief The labels of the accepted blobs' points (docs/design.md §6.4): above peak_fraction of
 *  their blob's maximum, or with a foot height above peak_fraction of their local peak (the
 *  ground truth's peak is that of the decoration's own profile through the point: a bevel's top at
 *  the same angle of an ornamented band, a bead's own apex). Into \a flank, also the points above
 *  peak_fraction of the peak of their own flank or valley (extendToFlankTops). With \a thresholds,
 *  also their thresholds (BlobThresholds). */
void
labelAboveLocalPeaks(const Eigen::Matrix3Xf& points, const Eigen::Matrix2Xd& chart, const Eigen::VectorXd& heights,
                     const NeighbourTable& neighbours, int k, const std::vector<char>& strays,
                     const std::vector<float>& smoothed, const std::vector<int>& blob,
                     const std::vector<char>& accepted, const std::vector<float>& blob_max, const PeakGrid& grid,
                     const HeightRefinementParameters& parameters, std::vector<std::uint32_t>& labels,
                     std::vector<char>& flank, BlobThresholds* thresholds)
{
  const int ks = parameters.smoothing_neighbours, kl = parameters.label_neighbours;
  const std::size_t n = blob.size();
#pragma omp parallel
  {
    StripMembers members;
#pragma omp for schedule(dynamic, 64)
    for (std::ptrdiff_t pi = 0; pi < static_cast<std::ptrdiff_t>(n); ++pi)
    {
      const std::size_t i = static_cast<std::size_t>(pi);
      if (blob[i] < 0 || !accepted[blob[i]] || strays[i])
        continue;
      const float label_height = neighbourhoodHeight(heights, neighbours, strays, i, k, kl);
      const float above = static_cast<float>(parameters.peak_fraction) * blob_max[blob[i]];
      if (label_height > above && !thresholds)  // above the fraction of the maximum: no local peak needed
      {
        labels[i] = 1;
        flank[i] = 1;
        continue;
      }
      Eigen::Vector2d up = smoothedGradient(chart, smoothed, neighbours, strays, i, k, ks, grid.radius);
      const bool strip = up.norm() > 0.;
      if (strip)
        up.normalize();
      const auto [peak, flank_peak] =
          localPeak(grid, chart, i, blob[i], up, strip, parameters.peak_percentile, members);
      const float fraction = static_cast<float>(parameters.peak_fraction);
      const float local = fraction * peak;
      if (thresholds)
      {
        thresholds->above[i] = above;
        thresholds->local[i] = local;
        thresholds->flank[i] = fraction * flank_peak;
      }
      const float foot = footHeight(points, heights, neighbours, strays, i, k, ks);
      labels[i] = label_height > above || foot > local;
      flank[i] = labels[i] || foot > fraction * flank_peak;
      // A valley's own profile is read only where the point stands at 0.7 of its threshold or more
      // (0.35 of its peak by default): lower, beside a cord or a swelling, the valleys are the
      // body's (the grafted leg).
      if (!flank[i] && strip && smoothed[i] >= 0.7f * local)
      {
        const float valley = valleyPeak(grid, chart, i, blob[i], up, smoothed[i], parameters.peak_percentile, members);
        flank[i] = foot > fraction * valley;
        if (thresholds)
          thresholds->flank[i] = std::min(thresholds->flank[i], fraction * valley);
      }
    }
  }
}

/** \brief The flanks of the labelled parts labelled up to their tops: from every point of a part
 *  covering at least \a min_area (its points' areas from their squared \a spread), through its
 *  \a ks neighbourhood, the points of \a flank (above half the peak of their own flank,
 *  labelAboveLocalPeaks). The body filter judges a part as the strip's peak labels it; a part it
 *  keeps then gets the rest of its bevels, while a speck (below a blob's smallest area) does not
 *  grow into one. */
void
extendToFlankTops(const std::vector<char>& flank, const detail::NeighbourTable& neighbours,
                  const std::vector<float>& spread, const std::vector<char>& strays, int k, int ks, double min_area,
                  std::vector<std::uint32_t>& labels)
{
  std::vector<int> part;
  std::vector<char> rim;
  const int parts = labelledParts(labels, neighbours, strays, k, ks, part, rim);
  std::vector<double> area(static_cast<std::size_t>(parts), 0.);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (part[i] >= 0)
      area[part[i]] += pointArea(spread, i, ks);
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (part[i] >= 0 && area[part[i]] >= min_area)
      queue.push_back(i);
  for (std::size_t head = 0; head < queue.size(); ++head)
  {
    const std::size_t i = queue[head];
    for (int j = 1; j < ks; ++j)
    {
      const int m = neighbours[i * k + j];
      if (labels[m] || !flank[m] || strays[m])
        continue;
      labels[m] = 1;
      queue.push_back(static_cast<std::size_t>(m));
    }
  }
}

/** \brief The blob analysis of refineByHeight (docs/design.md §6.4) on points with their
 *  neighbours (n x k, the first \a ks for the smoothing), squared spreads and stray flags: smoothed
 *  heights, blobs, their acceptance, local peaks, labels and the body filter. With \a thresholds,
 *  also every accepted blob point's thresholds (BlobThresholds). Returns the accepted blobs. */
int
labelBlobs(const Eigen::Matrix3Xf& points, const Eigen::Matrix2Xd& chart, const Eigen::VectorXd& heights,
           const std::vector<char>& seeds, const std::vector<int>& arrival, const NeighbourTable& neighbours, int k,
           const std::vector<float>& spread, const std::vector<char>& strays, double radius, double sigma,
           const HeightRefinementParameters& parameters, std::vector<std::uint32_t>& labels,
           std::vector<float>& smoothed, BlobThresholds* thresholds)
{
  const int ks = parameters.smoothing_neighbours;
  const std::size_t n = static_cast<std::size_t>(heights.size());
  labels.assign(n, 0);
  smoothed.assign(n, 0.f);
  if (thresholds)
  {
    thresholds->above.assign(n, std::numeric_limits<float>::infinity());
    thresholds->local.assign(n, std::numeric_limits<float>::infinity());
    thresholds->flank.assign(n, std::numeric_limits<float>::infinity());
    thresholds->body.assign(n, 0);
  }
  const double blob_threshold =
      parameters.blob_threshold > 0. ? parameters.blob_threshold : std::max(4. * sigma / std::sqrt(ks), 0.012 * radius);
  const double min_area = parameters.min_blob_area > 0. ? parameters.min_blob_area : 0.01 * radius * radius;
  const double min_peak = parameters.min_peak > 0. ? parameters.min_peak : std::max(3. * sigma, 0.02 * radius);
  // A strip longer than the limb's length plus its girth sees nothing more, and one below a
  // thousandth of the radius holds no neighbour: the bounds keep the cell counts finite (a huge or
  // tiny given radius would overflow them).
  const double chart_reach = chart.row(0).maxCoeff() - chart.row(0).minCoeff() + 2. * M_PI * radius;
  const double peak_radius =
      std::clamp(parameters.peak_radius > 0. ? parameters.peak_radius : 0.3 * radius, 1e-3 * radius, chart_reach);
  const std::vector<char> raised = smoothHeights(heights, neighbours, strays, k, ks, blob_threshold, smoothed);
  std::vector<int> blob;
  const int blob_count = findBlobs(raised, neighbours, k, ks, blob);
  const std::vector<char> accepted =
      acceptBlobs(blob, blob_count, spread, seeds, smoothed, ks, min_area, min_peak, parameters.peak_percentile);
  const int accepted_count = static_cast<int>(std::count(accepted.begin(), accepted.end(), 1));
  const PeakGrid grid = peakGrid(chart, blob, accepted, spread, smoothed, arrival, ks, radius, peak_radius);
  std::vector<char> flank(n, 0);
  labelAboveLocalPeaks(points, chart, heights, neighbours, k, strays, smoothed, blob, accepted,
                       blobMaxima(blob, accepted, smoothed), grid, parameters, labels, flank, thresholds);
  if (parameters.body_filter)
  {
    const std::vector<std::uint32_t> before = labels;
    dropBodyParts(points, chart, smoothed, spread, neighbours, strays, k, ks, radius, min_peak, parameters, labels);
    for (std::size_t i = 0; i < n; ++i)
      if (before[i] && !labels[i])
        flank[i] = 0;
    if (thresholds)
      for (std::size_t i = 0; i < n; ++i)
        thresholds->body[i] = before[i] && !labels[i];
  }
  extendToFlankTops(flank, neighbours, spread, strays, k, ks, min_area, labels);
  if (thresholds)
    for (std::size_t i = 0; i < n; ++i)
      if (labels[i])
        thresholds->local[i] = std::min(thresholds->local[i], thresholds->flank[i]);
  return accepted_count;
}

/** \brief The neighbourhoods of refineByHeight: every point's k nearest (in \a search, through the
 *  chart grid), the squared distance to its (ks - 1)-th in \a search (the area it stands for:
 *  where the search sees it) and its stray flag (its kl-th other neighbour, in 3D, farther than
 *  stray_factor times the median). Returns the stray limit (that squared distance). */
float
neighbourhoods(const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& search, const Eigen::Matrix2Xd& chart,
               double min_base_radius, double clearance, const HeightRefinementParameters& parameters, int k,
               NeighbourTable& neighbours, std::vector<float>& spread, std::vector<char>& strays)
{
  const int ks = parameters.smoothing_neighbours, kl = parameters.label_neighbours;
  const std::size_t n = static_cast<std::size_t>(points.cols());
  surfaceNeighbours(search, chart, min_base_radius, clearance, k, neighbours);
  // The two distances the refinement needs of the n x k (half the memory to fill).
  std::vector<float> far(n);
  spread.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t pi = 0; pi < static_cast<std::ptrdiff_t>(n); ++pi)
  {
    const auto i = static_cast<std::size_t>(pi);
    far[i] = sqrDistance(points, i, neighbours[i * k + kl]);
    spread[i] = sqrDistance(search, i, neighbours[i * k + ks - 1]);
  }
  std::vector<float> sorted = far;
  const float median = percentile(sorted, 0.5);
  const float limit = static_cast<float>(parameters.stray_factor * parameters.stray_factor) * median;
  strays.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    strays[i] = far[i] > limit;
  return limit;
}

/** \brief The sample of labelFromSample: in every occupied cell of the chart (\a side along s by
 *  about \a side of arc around at \a radius; the noise's thickness does not count), the point
 *  nearest to the cell's centre (ties by the coordinates of \a points). It depends on the geometry
 *  only: not on the points' order, the thread count, or a jitter far below the side. Columns in
 *  order. */
std::vector<Eigen::Index>
chartCellSample(const Eigen::Matrix3Xf& points, const Eigen::Matrix2Xd& chart, double radius, double side)
{
  struct Entry
  {
    long cell;
    double distance;
    Eigen::Index column;
  };
  const ChartCells cells(chart, radius, side);
  std::vector<Entry> entries(static_cast<std::size_t>(chart.cols()));
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < chart.cols(); ++i)
  {
    const Eigen::Vector2d f = cells.position(chart, i);
    const double cu = std::floor(f(0)), cv = std::floor(f(1));
    entries[static_cast<std::size_t>(i)] = {
        cells.key(f), (f(0) - cu - 0.5) * (f(0) - cu - 0.5) + (f(1) - cv - 0.5) * (f(1) - cv - 0.5), i};
  }
  std::sort(entries.begin(), entries.end(), [&](const Entry& a, const Entry& b) {
    if (a.cell != b.cell)
      return a.cell < b.cell;
    if (a.distance != b.distance)
      return a.distance < b.distance;
    const auto pa = points.col(a.column), pb = points.col(b.column);
    return std::lexicographical_compare(pa.data(), pa.data() + 3, pb.data(), pb.data() + 3);
  });
  std::vector<Eigen::Index> sample;
  for (std::size_t a = 0; a < entries.size(); ++a)
    if (a == 0 || entries[a].cell != entries[a - 1].cell)
      sample.push_back(entries[a].column);
  std::sort(sample.begin(), sample.end());
  return sample;
}

/** \brief The median distance to the (\a ks - 1)-th neighbour on the surface, from the density of
 *  the chart: the points counted in cells of 0.1 R by 0.1 R (around at \a radius), the median over
 *  the occupied cells (holes, fragments and the ends do not thin it). */
double
smoothingReach(const Eigen::Matrix2Xd& chart, double radius, int ks)
{
  const double cell = 0.1 * radius;
  const ChartCells cells(chart, radius, cell);
  std::vector<long> keys(static_cast<std::size_t>(chart.cols()));
  for (Eigen::Index i = 0; i < chart.cols(); ++i)
    keys[static_cast<std::size_t>(i)] = cells.key(cells.position(chart, i));
  std::sort(keys.begin(), keys.end());
  std::vector<float> counts;
  for (std::size_t a = 0; a < keys.size();)
  {
    std::size_t b = a;
    while (b < keys.size() && keys[b] == keys[a])
      ++b;
    counts.push_back(static_cast<float>(b - a));
    a = b;
  }
  const double density = percentile(counts, 0.5) / (cell * cell);
  return density > 0. ? std::sqrt((ks - 1) / (M_PI * density)) : std::numeric_limits<double>::infinity();
}

/** \brief The sample of labelFromSample with what its blob analysis found. */
struct LabelledSample
{
  Eigen::Matrix3Xf points, search;  ///< the sample's positions and search positions
  Eigen::VectorXd heights;
  std::vector<int> of;  ///< the sample index of each point of the cloud, -1 off the sample
  std::vector<std::uint32_t> labels;
  std::vector<float> smoothed;
  std::vector<char> strays;
  BlobThresholds thresholds;
  float stray_limit = 0.f;  ///< the squared distance to the k_l-th neighbour past which a point is a stray
  int accepted = 0;         ///< the accepted blobs
};

/** \brief The neighbourhoods and the blob analysis (labelBlobs) of the points \a sample of the
 *  cloud (their chart \a sample_chart), searched among themselves at the positions \a search. */
LabelledSample
analyseSample(const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& search, const Eigen::Matrix2Xd& sample_chart,
              const Eigen::VectorXd& heights, const std::vector<Eigen::Index>& sample, double min_base_radius,
              double clearance, const std::vector<char>& seeds, const std::vector<int>& arrival, double radius,
              double sigma, const HeightRefinementParameters& parameters, int k)
{
  const std::size_t n = static_cast<std::size_t>(heights.size()), m = sample.size();
  LabelledSample labelled;
  labelled.points = points(Eigen::all, sample);
  labelled.search = search(Eigen::all, sample);
  labelled.heights = heights(sample);
  std::vector<char> sample_seeds(m);
  std::vector<int> sample_arrival(m);
  labelled.of.assign(n, -1);
  for (std::size_t q = 0; q < m; ++q)
  {
    sample_seeds[q] = seeds[static_cast<std::size_t>(sample[q])];
    sample_arrival[q] = arrival[static_cast<std::size_t>(sample[q])];
    labelled.of[static_cast<std::size_t>(sample[q])] = static_cast<int>(q);
  }
  NeighbourTable sample_neighbours;
  std::vector<float> sample_spread;
  labelled.stray_limit = neighbourhoods(labelled.points, labelled.search, sample_chart, min_base_radius, clearance,
                                        parameters, k, sample_neighbours, sample_spread, labelled.strays);
  labelled.accepted = labelBlobs(labelled.points, sample_chart, labelled.heights, sample_seeds, sample_arrival,
                                 sample_neighbours, k, sample_spread, labelled.strays, radius, sigma, parameters,
                                 labelled.labels, labelled.smoothed, &labelled.thresholds);
  return labelled;
}

/** \brief A point's own neighbourhood off the sample: itself first, then its nearest sample points,
 *  as a neighbour table of one row (its memory reused between points). */
struct LocalNeighbourhood
{
  Eigen::Matrix3Xf points;
  Eigen::VectorXd heights;
  NeighbourTable table;
  std::vector<char> strays;

  explicit LocalNeighbourhood(int k)
    : points(3, k), heights(k), table(static_cast<std::size_t>(k)), strays(static_cast<std::size_t>(k))
  {
    std::iota(table.begin(), table.end(), 0);
  }
};

/** \brief Whether the nearest of the sample points \a found that was labelled before the body
 *  filter was cleared by it (a part it cleared). */
bool
clearedByBodyFilter(const LabelledSample& sample, const std::vector<std::pair<float, int>>& found, int k)
{
  for (int j = 0; j < k - 1; ++j)
  {
    const auto q = static_cast<std::size_t>(found[static_cast<std::size_t>(j)].second);
    if (sample.labels[q] || sample.thresholds.body[q])
      return sample.thresholds.body[q];
  }
  return false;
}

/** \brief The label of point \a i off the sample, its k - 1 nearest sample points \a found (the
 *  first, \a nearest, on an accepted blob), and its stray flag into \a stray: a stray where its
 *  k_l-th is as far as a stray's of the sample; cleared as the body filter cleared the sample;
 *  otherwise labelled against the thresholds of the nearest. */
std::uint32_t
labelOffSample(const LabelledSample& sample, const Eigen::Matrix3Xf& points, const Eigen::VectorXd& heights,
               Eigen::Index i, std::size_t nearest, const std::vector<std::pair<float, int>>& found, int k,
               const HeightRefinementParameters& parameters, LocalNeighbourhood& local, char& stray)
{
  const int ks = parameters.smoothing_neighbours, kl = parameters.label_neighbours;
  local.points.col(0) = points.col(i);
  local.heights(0) = heights(i);
  local.strays[0] = 0;
  for (int j = 1; j < k; ++j)
  {
    const auto q = static_cast<Eigen::Index>(found[static_cast<std::size_t>(j - 1)].second);
    local.points.col(j) = sample.points.col(q);
    local.heights(j) = sample.heights(q);
    local.strays[static_cast<std::size_t>(j)] = sample.strays[static_cast<std::size_t>(q)];
  }
  stray = (local.points.col(kl) - local.points.col(0)).squaredNorm() > sample.stray_limit;
  if (stray || clearedByBodyFilter(sample, found, k))
    return 0;
  return neighbourhoodHeight(local.heights, local.table, local.strays, 0, k, kl) > sample.thresholds.above[nearest] ||
         footHeight(local.points, local.heights, local.table, local.strays, 0, k, ks) >
             sample.thresholds.local[nearest];
}

/** \brief refineByHeight on a dense cloud (docs/design.md §6.7): the points of a sample (a share \a
 *  point per chart cell of side \a side, chartCellSample) go through the whole blob analysis, and every point is then
 *  labelled as a point of the sample would be: its heights averaged over, and its foot fitted to,
 *  itself and its nearest sample points (searched at the sample's height weight), against the
 *  thresholds of the nearest; a
 *  stray where its k_l-th is as far as a stray's of the sample; cleared where the nearest labelled
 *  sample point was cleared by the body filter. Its smoothed height is the nearest's. Returns the
 *  sample's accepted blobs, or -2 when the sample is too small to stand for the cloud. */
int
labelFromSample(const BSplineSurface& surface, const Eigen::Matrix3Xf& points, const Eigen::Matrix2Xd& chart,
                const Eigen::VectorXd& heights, double min_base_radius, double clearance,
                const std::vector<char>& seeds, const std::vector<int>& arrival, double radius, double sigma,
                const HeightRefinementParameters& parameters, int k, double smoothing_reach, double side,
                std::vector<std::uint32_t>& labels, std::vector<float>& smoothed, std::vector<char>& strays)
{
  const std::size_t n = static_cast<std::size_t>(heights.size());
  const std::vector<Eigen::Index> sample_columns = chartCellSample(points, chart, radius, side);
  if (sample_columns.size() <= static_cast<std::size_t>(std::max(10 * k, 1000)))
    return -2;
  const Eigen::Matrix2Xd sample_chart = chart(Eigen::all, sample_columns);
  // Every point is searched for among the sample at the sample's own height weight (the weight of
  // the whole cloud's spacing would flatten the heights more than the sample's spacing asks for).
  const double weight =
      parameters.height_weight > 0. ? parameters.height_weight : defaultHeightWeight(sample_chart, radius, sigma);
  const Eigen::Matrix3Xf lowered =
      weight < 1. ? loweredPositions(surface, points, chart, heights, weight) : Eigen::Matrix3Xf();
  const Eigen::Matrix3Xf& search = weight < 1. ? lowered : points;  // no copy of the points at weight 1
  const LabelledSample sample = analyseSample(points, search, sample_chart, heights, sample_columns, min_base_radius,
                                              clearance, seeds, arrival, radius, sigma, parameters, k);

  const NearestInGrid grid(sample.search, smoothing_reach);
  labels.assign(n, 0);
  smoothed.assign(n, 0.f);
  strays.assign(n, 0);
#pragma omp parallel
  {
    std::vector<std::pair<float, int>> found;
    LocalNeighbourhood local(k);
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t pi = 0; pi < static_cast<std::ptrdiff_t>(n); ++pi)
    {
      const auto i = static_cast<std::size_t>(pi);
      const int own = sample.of[i];
      std::size_t nearest = static_cast<std::size_t>(own);
      if (own < 0)
      {
        grid.nearest(search.col(pi), 1, found);
        nearest = static_cast<std::size_t>(found[0].second);
      }
      smoothed[i] = sample.smoothed[nearest];
      if (!(sample.thresholds.above[nearest] < std::numeric_limits<float>::infinity()))
        continue;
      if (own >= 0)  // a sample point: as the sample labelled it, its neighbourhood the sample's own
      {
        strays[i] = sample.strays[nearest];
        labels[i] = sample.labels[nearest];
        continue;
      }
      grid.nearest(search.col(pi), k - 1, found);
      labels[i] = labelOffSample(sample, points, heights, pi, nearest, found, k, parameters, local, strays[i]);
    }
  }
  return sample.accepted;
}
}  // namespace

int
refineByHeight(const BSplineSurface& surface, const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& search,
               const Eigen::Matrix2Xd& chart, const Eigen::VectorXd& heights, double min_base_radius, double clearance,
               const std::vector<char>& seeds, const std::vector<int>& arrival, double radius, double sigma,
               const HeightRefinementParameters& parameters, std::vector<std::uint32_t>& labels,
               std::vector<float>& smoothed, std::vector<char>& strays, std::string& error)
{
  error = firstOutOfRange(parameters);
  if (!error.empty())
    return -1;
  const int ks = parameters.smoothing_neighbours, kl = parameters.label_neighbours;
  const int k = std::max(ks, kl + 1);
  const std::size_t n = static_cast<std::size_t>(heights.size());
  if (error.empty() && n <= static_cast<std::size_t>(k))
    error = "too few finite points: " + std::to_string(n);
  if (error.empty() && (static_cast<std::size_t>(points.cols()) != n || search.cols() != points.cols()))
    error = "the positions do not match the heights";
  if (error.empty() && arrival.size() != n)
    error = "the arrival order has " + std::to_string(arrival.size()) + " entries for " + std::to_string(n) + " points";
  if (error.empty() && !(radius > 0. && min_base_radius > 0. && clearance > 0. && clearance <= 1.))
    error = "the base surface has no positive radius";
  if (!error.empty())
    return -1;
  // A dense scan: k_s neighbours span less of the surface as the density rises, and the blobs,
  // peaks and rims would read a sharper, noisier height. Below the smoothing reach the cloud is
  // labelled from a sample that reaches it (labelFromSample).
  const double reach = smoothingReach(chart, radius, ks);
  const double smoothing_reach = parameters.smoothing_reach > 0. ? parameters.smoothing_reach : 0.05 * radius;
  // The sample keeps one point per chart cell: a cloud with fewer than three points per cell on
  // average would leave a share of the cells empty (e^-3 = 5 % at three) and the sample patchy.
  if (reach < smoothing_reach / std::sqrt(3.))
  {
    // One point per chart cell of the side that leaves (k_s - 1) points within the reach.
    const double side = smoothing_reach * std::sqrt(M_PI / (ks - 1));
    const int accepted = labelFromSample(surface, points, chart, heights, min_base_radius, clearance, seeds, arrival,
                                         radius, sigma, parameters, k, smoothing_reach, side, labels, smoothed, strays);
    if (accepted != -2)
      return accepted;
  }
  NeighbourTable neighbours;
  std::vector<float> spread;
  neighbourhoods(points, search, chart, min_base_radius, clearance, parameters, k, neighbours, spread, strays);
  return labelBlobs(points, chart, heights, seeds, arrival, neighbours, k, spread, strays, radius, sigma, parameters,
                    labels, smoothed, nullptr);
}
}  // namespace detail
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::HeightRefinement)
