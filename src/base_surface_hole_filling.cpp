#include <pcl_decoration/impl/base_surface_hole_filling.hpp>
#include "detail/instantiate.h"
#include "detail/cell_sort.h"
#include <pcl_decoration/impl/unit_hash.h>

#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_decoration
{
ParameterTable<HoleFillingParameters>
parameterFields(const HoleFillingParameters*)
{
  using P = HoleFillingParameters;
  return {
      numberField("cell_size", "", "", &P::cell_size, finiteIn(atLeast(0)), "side of the fine chart cells", "g / 2"),
      numberField("density_cell_size", "", "", &P::density_cell_size, finiteIn(atLeast(0)),
                  "side of the cells the density is measured in", "8 g"),
      numberField("hole_radius", "", "", &P::hole_radius, finiteIn(above(0)),
                  "a hole: farther than this many local spacings from the background"),
      numberField("min_hole_size", "", "", &P::min_hole_size, finiteIn(atLeast(0)),
                  "smallest hole filled, in points at the density"),
      numberField("seed", "", "", &P::seed, ParameterRange(), "of the jitter of the generated points")};
}

namespace
{
constexpr double kTwoPi = 2. * M_PI;
/** \brief A hole of at least this many points' area (a disc over 3 spacings wide) is a real one:
 *  a uniform random sampling of 10^5 points has no gap near that size. The density is measured
 *  outside those. */
constexpr double kLargeHole = 8.;

/** \brief Uniform in [0, 1) for cell (a, b), the seed and a counter. */
double
unitHash(std::uint64_t a, std::uint64_t b, std::uint32_t seed, std::uint64_t salt)
{
  return detail::unitHash(a, b, static_cast<std::uint64_t>(seed) << 32 | salt);
}

/** \brief The chart grid: fine cells (rows along s, columns around theta, periodic) grouped in
 *  blocks of block x block into density cells. */
struct ChartGrid
{
  double s0 = 0., ds = 1., dtheta = 1.;
  long rows = 0, cols = 0, block = 1;
  long coarse_rows = 0, coarse_cols = 0;

  long
  row(double s) const
  {
    return std::clamp(static_cast<long>(std::floor((s - s0) / ds)), 0L, rows - 1);
  }
  long
  col(double theta) const
  {
    const long j = static_cast<long>(std::floor(theta / dtheta));
    return ((j % cols) + cols) % cols;
  }
  long
  wrap(long j) const
  {
    return ((j % cols) + cols) % cols;
  }
  long
  previous(long j) const
  {
    return j == 0 ? cols - 1 : j - 1;
  }
  long
  next(long j) const
  {
    return j + 1 == cols ? 0 : j + 1;
  }
  long
  coarse(long i, long j) const
  {
    return (i / block) * coarse_cols + j / block;
  }
};

/** \brief Metric of the surface in a density cell: arc length per unit s and per radian, and the
 *  area element. */
struct Metric
{
  double along = 1., around = 1., area = 1.;
};

/** \brief The surface metric at (s, theta) by central differences over \a ds, \a dtheta. */
Metric
metricAt(const BSplineSurface& surface, double s, double theta, double ds, double dtheta)
{
  const Eigen::Vector3d ps = (surface.point(s + ds, theta) - surface.point(s - ds, theta)) / (2. * ds);
  const Eigen::Vector3d pt = (surface.point(s, theta + dtheta) - surface.point(s, theta - dtheta)) / (2. * dtheta);
  Metric m;
  m.along = ps.norm();
  m.around = pt.norm();
  m.area = ps.cross(pt).norm();
  return m;
}

/** \brief Median of \a values (reordered); NaN when empty. */
double
median(std::vector<double>& values)
{
  if (values.empty())
    return std::numeric_limits<double>::quiet_NaN();
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

/** \brief Sorts \a points by fine cell (stably; \a cell_of: each one's cell) and returns where each
 *  cell's run starts: the members of cell c are points[start[c] .. start[c + 1]). */
std::vector<std::size_t>
sortPointsByCell(std::vector<Eigen::Vector2d>& points, const std::vector<long>& cell_of, long cell_count)
{
  std::vector<std::size_t> order;
  std::vector<std::size_t> start = detail::sortByCell(cell_of, static_cast<std::size_t>(cell_count), order);
  std::vector<Eigen::Vector2d> sorted(points.size());
  for (std::size_t m = 0; m < order.size(); ++m)
    sorted[m] = points[order[m]];
  points = std::move(sorted);
  return start;
}

/** \brief Everything the filling steps share. */
struct Filler
{
  const BSplineSurface& surface;
  const HoleFillingParameters& parameters;
  ChartGrid grid;
  std::vector<Metric> metric;             ///< per density cell
  std::vector<double> density;            ///< per density cell, smoothed
  std::vector<long> first_row, last_row;  ///< scanned rows per density column
  std::vector<Eigen::Vector2d> bg;        ///< background chart points, by fine cell
  std::vector<std::size_t> bg_start;      ///< per fine cell: where its run in bg starts
  std::vector<char> hole;                 ///< per fine cell: no background point within the hole radius
  std::vector<char> large;                ///< per fine cell: in a hole of at least kLargeHole points
  std::vector<char> clear;                ///< per fine cell: no background point within half the hole radius
  std::vector<float> radius, expected;    ///< per fine cell: hole radius (arc length), points at the density
  std::vector<float> reach;               ///< per density cell: the largest radius of its cells and its neighbours'
  std::vector<Eigen::Vector2d> generated;
  std::vector<int> gen_head, gen_next;  ///< generated points per fine cell (linked lists)

  Filler(const BSplineSurface& base, const HoleFillingParameters& options, const ChartGrid& cells)
    : surface(base), parameters(options), grid(cells)
  {}

  double
  centreS(long i) const
  {
    return grid.s0 + (static_cast<double>(i) + 0.5) * grid.ds;
  }
  double
  centreTheta(long j) const
  {
    return (static_cast<double>(j) + 0.5) * grid.dtheta;
  }
  bool
  scanned(long i, long j) const
  {
    const long jc = j / grid.block;
    return i >= first_row[jc] && i <= last_row[jc];
  }

  /** \brief Two neighbouring density cells (rows or columns) and the weight of the second. */
  struct Lerp
  {
    long first, second;
    double weight;
  };
  /** \brief The density rows around s (clamped at the ends). */
  Lerp
  alongLerp(double s) const
  {
    const double x =
        std::clamp((s - grid.s0) / (grid.ds * grid.block) - 0.5, 0., static_cast<double>(grid.coarse_rows - 1));
    const long i0 = std::min(static_cast<long>(x), grid.coarse_rows - 1);
    return {i0, std::min(i0 + 1, grid.coarse_rows - 1), x - i0};
  }
  /** \brief The density columns around theta (periodic around). */
  Lerp
  aroundLerp(double theta) const
  {
    const double y = theta / (grid.dtheta * grid.block) - 0.5;
    const long jf = static_cast<long>(std::floor(y));
    const long j0 = ((jf % grid.coarse_cols) + grid.coarse_cols) % grid.coarse_cols;
    return {j0, (j0 + 1) % grid.coarse_cols, y - jf};
  }
  /** \brief Density bilinear over the density cell centres. */
  double
  densityAt(const Lerp& a, const Lerp& b) const
  {
    const auto d = [&](long i, long j) { return density[i * grid.coarse_cols + j]; };
    const double u = a.weight, v = b.weight;
    return (1. - u) * ((1. - v) * d(a.first, b.first) + v * d(a.first, b.second)) +
           u * ((1. - v) * d(a.second, b.first) + v * d(a.second, b.second));
  }

  /** \brief Hole radius (arc length) at a fine cell. */
  double
  radiusAt(long i, long j) const
  {
    return radius[i * grid.cols + j];
  }

  /** \brief The smallest distance (metric of the cell (i, j)) from (s, theta) to a point of the
   *  lists \a visit enumerates, if below \a r (else a value above r); the cells are searched in
   *  rings outwards, and the search stops at a point within \a stop. \a visit (cell, callback)
   *  calls callback with each member's chart position. */
  template <typename Visit>
  double
  nearest(long i, long j, double s, double theta, double r, double stop, const Visit& visit) const
  {
    const Metric& m = metric[grid.coarse(i, j)];
    const long reach_s = static_cast<long>(std::ceil(r / (m.along * grid.ds)));
    const long reach_t = std::min((grid.cols - 1) / 2, static_cast<long>(std::ceil(r / (m.around * grid.dtheta))));
    double best = (r * 1.0001) * (r * 1.0001);
    const double stop2 = stop * stop;
    const auto scan = [&](long a, long b) {
      visit(a * grid.cols + grid.wrap(b), [&](const Eigen::Vector2d& q) {
        double dt = q(1) - theta;
        dt = dt > M_PI ? dt - kTwoPi : dt < -M_PI ? dt + kTwoPi : dt;
        const double x = (q(0) - s) * m.along, y = dt * m.around;
        best = std::min(best, x * x + y * y);
      });
    };
    const long a_lo = std::max(0L, i - reach_s), a_hi = std::min(grid.rows - 1, i + reach_s);
    for (long ring = 0; ring <= std::max(reach_s, reach_t) && best > stop2; ++ring)
      for (long a = std::max(a_lo, i - ring); a <= std::min(a_hi, i + ring); ++a)
      {
        const bool edge_row = a == i - ring || a == i + ring;
        const long b_lo = j - std::min(ring, reach_t), b_hi = j + std::min(ring, reach_t);
        if (edge_row)
          for (long b = b_lo; b <= b_hi; ++b)
            scan(a, b);
        else if (ring <= reach_t)
        {
          scan(a, j - ring);
          if (ring > 0)
            scan(a, j + ring);
        }
      }
    return std::sqrt(best);
  }
  /** \brief Whether a point of the lists \a visit enumerates lies within \a r of (s, theta). */
  template <typename Visit>
  bool
  anyWithin(long i, long j, double s, double theta, double r, const Visit& visit) const
  {
    return nearest(i, j, s, theta, r, r, visit) <= r;
  }

  template <typename Callback>
  void
  visitBackground(long cell, const Callback& callback) const
  {
    for (std::size_t k = bg_start[cell]; k < bg_start[cell + 1]; ++k)
      callback(bg[k]);
  }
  template <typename Callback>
  void
  visitGenerated(long cell, const Callback& callback) const
  {
    for (int k = gen_head[cell]; k >= 0; k = gen_next[k])
      callback(generated[k]);
  }

  void
  emit(long cell, const Eigen::Vector2d& c)
  {
    gen_next.push_back(gen_head[cell]);
    gen_head[cell] = static_cast<int>(generated.size());
    generated.push_back(c);
  }

  /** \brief Points a fine cell holds at the local density. */
  double
  expectedPoints(long i, long j) const
  {
    return expected[i * grid.cols + j];
  }

  /** \brief Density per density cell from the background counts of the cells with no removed point,
   *  per area not in a hole (the hole mask, when set: a scan hole's edge cells count their scanned
   *  part only). */
  bool measureDensity(const std::vector<double>& bg_count, const std::vector<double>& removed_count);
  /** \brief Per fine cell its hole radius and the points it holds at the density; per density
   *  cell the largest radius around it. */
  void scales();
  /** \brief The rows of cells a background point in density cell \a coarse can mark along s. */
  long
  reachAlong(long coarse) const
  {
    return static_cast<long>(std::ceil(reach[coarse] / (metric[coarse].along * grid.ds)));
  }
  /** \brief The holes: the scanned cells no background point covers (see markCoverage). */
  void markHoles();
  /** \brief Per fine cell whether a background point lies within its radius (\a covered) and within
   *  half of it (\a near). */
  void markCoverage(std::vector<char>& covered, std::vector<char>& near) const;
  /** \brief The marks of background point \a q in the masks of a share of rows (\a covered and
   *  \a near, from fine cell \a offset on); \a across: its offsets around (memory reused). */
  void markPoint(const Eigen::Vector2d& q, long offset, std::vector<double>& across, std::vector<char>& covered,
                 std::vector<char>& near) const;
  /** \brief The hole and clear masks from the coverage masks. */
  void holesFromCoverage(const std::vector<char>& covered, const std::vector<char>& near);
  /** \brief Clears the holes too small to be a gap of the scan and marks the large ones. */
  void dropSmallHoles();
  /** \brief The hole component of \a seed (8-neighbours, periodic around) into \a members, marked
   *  in \a seen; returns the points its area holds at the local density. */
  double holeComponent(long seed, std::vector<char>& seen, std::vector<long>& stack, std::vector<long>& members) const;
  /** \brief Grows each large hole by one cell where no background point lies within half the radius. */
  void growLargeHoles();
  void diffuse();
  void cover();
  /** \brief The scanned rows per density column, the background points by fine cell and the
   *  background and removed counts per density cell, from the usable chart points. */
  void readScan(const Eigen::Matrix2Xd& chart, const std::vector<char>& background,
                const std::vector<Eigen::Index>& usable, std::size_t bg_total, std::vector<double>& bg_count,
                std::vector<double>& removed_count);
  /** \brief Density, holes; then the density again without the holes' area, and the holes at it;
   *  the hole points. */
  void fill(const std::vector<double>& bg_count, const std::vector<double>& removed_count);
};

bool
Filler::measureDensity(const std::vector<double>& bg_count, const std::vector<double>& removed_count)
{
  const std::vector<double> before = density;
  const long cr = grid.coarse_rows, cc = grid.coarse_cols;
  const double cs = grid.ds * grid.block, ct = grid.dtheta * grid.block;
  metric.resize(cr * cc);
  std::vector<double> raw(cr * cc, std::numeric_limits<double>::quiet_NaN());
  for (long ic = 0; ic < cr; ++ic)
    for (long jc = 0; jc < cc; ++jc)
    {
      const long c = ic * cc + jc;
      metric[c] = metricAt(surface, grid.s0 + (ic + 0.5) * cs, (jc + 0.5) * ct, 0.25 * cs, 0.25 * ct);
      const bool inside = ic * grid.block >= first_row[jc] && (ic + 1) * grid.block - 1 <= last_row[jc];
      double open = 1.;
      if (!large.empty())
      {
        long holes = 0;
        for (long i = ic * grid.block; i < (ic + 1) * grid.block; ++i)
          for (long j = jc * grid.block; j < (jc + 1) * grid.block; ++j)
            holes += large[i * grid.cols + j];
        open = 1. - static_cast<double>(holes) / static_cast<double>(grid.block * grid.block);
      }
      if (inside && removed_count[c] == 0. && bg_count[c] > 0. && metric[c].area > 0. && open > 0.25)
        raw[c] = bg_count[c] / (metric[c].area * cs * ct * open);
    }
  // Median over the usable cells of the 3 x 3 neighbourhood, widened where there are fewer than 3.
  density.assign(cr * cc, 0.);
  std::vector<double> window;
  for (long ic = 0; ic < cr; ++ic)
    for (long jc = 0; jc < cc; ++jc)
    {
      for (long w = 1; w <= std::max(cr, cc); ++w)
      {
        window.clear();
        const long wt = std::min(w, (cc - 1) / 2);
        for (long a = std::max(0L, ic - w); a <= std::min(cr - 1, ic + w); ++a)
          for (long b = jc - wt; b <= jc + wt; ++b)
          {
            const double d = raw[a * cc + ((b % cc) + cc) % cc];
            if (std::isfinite(d))
              window.push_back(d);
          }
        if (window.size() >= 3 || (w >= std::max(cr, cc) && !window.empty()))
          break;
      }
      density[ic * cc + jc] = median(window);
    }
  return density != before;
}

void
Filler::scales()
{
  const long cells = grid.rows * grid.cols;
  radius.assign(cells, 0.f);
  expected.assign(cells, 0.f);
  std::vector<Lerp> around(static_cast<std::size_t>(grid.cols));
  for (long j = 0; j < grid.cols; ++j)
    around[j] = aroundLerp(centreTheta(j));
  std::vector<float> own(grid.coarse_rows * grid.coarse_cols, 0.f);  // the largest radius per density cell
#pragma omp parallel for schedule(static)
  for (long i = 0; i < grid.rows; ++i)
  {
    const Lerp along = alongLerp(centreS(i));
    for (long j = 0; j < grid.cols; ++j)
    {
      const double rho = std::max(densityAt(along, around[j]), 1e-300);
      radius[i * grid.cols + j] = static_cast<float>(parameters.hole_radius / std::sqrt(rho));
      expected[i * grid.cols + j] = static_cast<float>(rho * metric[grid.coarse(i, j)].area * grid.ds * grid.dtheta);
    }
  }
  for (long i = 0; i < grid.rows; ++i)
    for (long j = 0; j < grid.cols; ++j)
    {
      float& largest = own[grid.coarse(i, j)];
      largest = std::max(largest, radius[i * grid.cols + j]);
    }
  // The farthest any cell's radius reaches around each density cell (its own and its neighbours').
  reach.assign(own.size(), 0.f);
  for (long ic = 0; ic < grid.coarse_rows; ++ic)
    for (long jc = 0; jc < grid.coarse_cols; ++jc)
      for (long a = std::max(0L, ic - 1); a <= std::min(grid.coarse_rows - 1, ic + 1); ++a)
        for (long b = jc - 1; b <= jc + 1; ++b)
        {
          const long k = ic * grid.coarse_cols + jc;
          reach[k] = std::max(
              reach[k], own[a * grid.coarse_cols + ((b % grid.coarse_cols) + grid.coarse_cols) % grid.coarse_cols]);
        }
}

/** \brief Marks a run of cells in one row: \a covered where the point lies within the cell's
 *  radius, \a near within half of it (\a x, \a y: its offsets along and around to their centres). */
void
markRun(const double* y, long count, double x, const float* radius, char* covered, char* near)
{
  for (long n = 0; n < count; ++n)
  {
    const double d2 = x * x + y[n] * y[n], r2 = static_cast<double>(radius[n]) * radius[n];
    covered[n] |= d2 <= r2;
    near[n] |= d2 <= 0.25 * r2;
  }
}

void
Filler::markHoles()
{
  // Every background point marks the cells whose centre lies within their radius (and within
  // half of it) of it; the unmarked scanned cells are the holes.
  scales();
  std::vector<char> covered, near;
  markCoverage(covered, near);
  holesFromCoverage(covered, near);
}

void
Filler::markCoverage(std::vector<char>& covered, std::vector<char>& near) const
{
  const long cells = grid.rows * grid.cols;
  // The marks are ORs, so any split of the points gives the same masks: shares of rows of cells,
  // each marked by its own points (in cell order: the cells a point marks are near the last
  // one's) in masks of its own over the rows it reaches, merged after.
  covered.assign(cells, 0);
  near.assign(cells, 0);
  long farthest = 0;
  for (long coarse = 0; coarse < grid.coarse_rows * grid.coarse_cols; ++coarse)
    farthest = std::max(farthest, reachAlong(coarse));
  constexpr long shares = 8;
#pragma omp parallel for schedule(dynamic, 1)
  for (long share = 0; share < shares; ++share)
  {
    const long row_lo = grid.rows * share / shares, row_hi = grid.rows * (share + 1) / shares;
    const long span_lo = std::max(0L, row_lo - farthest), span_hi = std::min(grid.rows, row_hi + farthest);
    const long offset = span_lo * grid.cols, span = (span_hi - span_lo) * grid.cols;
    std::vector<char> own_covered(span, 0), own_near(span, 0);
    std::vector<double> across;  // the point's offsets around (arc length) to the columns of its window
    for (std::size_t k = bg_start[row_lo * grid.cols]; k < bg_start[row_hi * grid.cols]; ++k)
      markPoint(bg[k], offset, across, own_covered, own_near);
#pragma omp critical(pcl_decoration_mark_holes)
    for (long c = 0; c < span; ++c)
    {
      covered[offset + c] |= own_covered[c];
      near[offset + c] |= own_near[c];
    }
  }
}

void
Filler::markPoint(const Eigen::Vector2d& q, long offset, std::vector<double>& across, std::vector<char>& covered,
                  std::vector<char>& near) const
{
  const long i0 = grid.row(q(0)), j0 = grid.col(q(1));
  const long coarse = grid.coarse(i0, j0);
  const Metric& m = metric[coarse];
  const long reach_s = reachAlong(coarse);
  const long reach_t =
      std::min((grid.cols - 1) / 2, static_cast<long>(std::ceil(reach[coarse] / (m.around * grid.dtheta))));
  const long j_first = grid.wrap(j0 - reach_t);
  across.resize(static_cast<std::size_t>(2 * reach_t + 1));
  double y = (centreTheta(j0 - reach_t) - q(1)) * m.around;
  for (double& a : across)
    a = y, y += grid.dtheta * m.around;
  // Within the density cells around the point's own (the window reaches no farther), no
  // cell's radius exceeds reach[coarse]: cells beyond it from the point are passed over (with
  // a margin far above rounding, so the marks are those of the whole window).
  const bool bounded = reach_s <= grid.block && reach_t <= grid.block;
  const double outer2 = bounded ? (1. + 1e-9) * reach[coarse] * reach[coarse] : std::numeric_limits<double>::infinity();
  for (long i = std::max(0L, i0 - reach_s); i <= std::min(grid.rows - 1, i0 + reach_s); ++i)
  {
    const double x = (centreS(i) - q(0)) * m.along;
    if (!(x * x <= outer2))
      continue;
    const double half = std::sqrt(outer2 - x * x);
    const auto n_lo = std::lower_bound(across.begin(), across.end(), -half) - across.begin();
    const auto n_hi = std::upper_bound(across.begin(), across.end(), half) - across.begin();
    // Columns j_first + n, split where they wrap around.
    const long row = i * grid.cols - offset;
    for (long n = n_lo; n < n_hi;)
    {
      const long j = (j_first + n) % grid.cols, run = std::min<long>(n_hi - n, grid.cols - j);
      markRun(&across[static_cast<std::size_t>(n)], run, x, &radius[row + offset + j], &covered[row + j],
              &near[row + j]);
      n += run;
    }
  }
}

void
Filler::holesFromCoverage(const std::vector<char>& covered, const std::vector<char>& near)
{
  const long cells = grid.rows * grid.cols;
  hole.assign(cells, 0);
  clear.assign(cells, 0);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < grid.rows; ++i)
    for (long j = 0; j < grid.cols; ++j)
    {
      // Not within the radius of the scan's ends along the axis: half its disc lies off the scan.
      const long jc = j / grid.block, c = i * grid.cols + j;
      const double along = metric[grid.coarse(i, j)].along * grid.ds;
      if (!scanned(i, j) || (i - first_row[jc] + 0.5) * along < radius[c] ||
          (last_row[jc] - i + 0.5) * along < radius[c])
        continue;
      hole[c] = !covered[c];
      clear[c] = !near[c];
    }
}

void
Filler::dropSmallHoles()
{
  large.assign(grid.rows * grid.cols, 0);
  // Connected hole cells (8-neighbours, periodic around); a component whose area holds fewer than
  // min_hole_size points at the local density is a gap of the scan's own sampling.
  const long cells = grid.rows * grid.cols;
  std::vector<char> seen(cells, 0);
  std::vector<long> stack, members;
  for (long seed = 0; seed < cells; ++seed)
  {
    if (!hole[seed] || seen[seed])
      continue;
    const double expected = holeComponent(seed, seen, stack, members);
    if (expected < parameters.min_hole_size)
      for (const long c : members)
        hole[c] = 0;
    else if (expected >= kLargeHole)
      for (const long c : members)
        large[c] = 1;
  }
  growLargeHoles();
}

double
Filler::holeComponent(long seed, std::vector<char>& seen, std::vector<long>& stack, std::vector<long>& members) const
{
  members.clear();
  stack.assign(1, seed);
  seen[seed] = 1;
  double expected = 0.;
  while (!stack.empty())
  {
    const long c = stack.back();
    stack.pop_back();
    members.push_back(c);
    const long i = c / grid.cols, j = c % grid.cols;
    expected += expectedPoints(i, j);
    const long around[3] = {grid.previous(j), j, grid.next(j)};
    for (long a = std::max(0L, i - 1); a <= std::min(grid.rows - 1, i + 1); ++a)
      for (const long b : around)
      {
        const long e = a * grid.cols + b;
        if (hole[e] && !seen[e])
        {
          seen[e] = 1;
          stack.push_back(e);
        }
      }
  }
  return expected;
}

void
Filler::growLargeHoles()
{
  // A large hole reaches one cell further where no background point lies within half the radius:
  // its edge cells' centres are a radius from the background, which would leave a band of lower
  // density around it.
  const long cells = grid.rows * grid.cols;
  std::vector<long> grown;
  for (long c = 0; c < cells; ++c)
  {
    if (!large[c])
      continue;
    const long i = c / grid.cols, j = c % grid.cols;
    const long around[3] = {grid.previous(j), j, grid.next(j)};
    for (long a = std::max(0L, i - 1); a <= std::min(grid.rows - 1, i + 1); ++a)
      for (const long b : around)
      {
        const long e = a * grid.cols + b;
        if (!large[e] && clear[e])
          grown.push_back(e);
      }
  }
  for (const long e : grown)
    hole[e] = large[e] = 1;
}

void
Filler::diffuse()
{
  // Floyd-Steinberg over the hole cells, serpentine rows; the error of a cell with no hole
  // neighbour ahead is carried to the next hole cell, so the count matches the density.
  const long cols = grid.cols;
  std::vector<double> current(cols, 0.), next(cols, 0.);
  double carry = 0.;
  for (long i = 0; i < grid.rows; ++i)
  {
    const bool forward = i % 2 == 0;
    const long step = forward ? 1 : -1;
    std::swap(current, next);
    std::fill(next.begin(), next.end(), 0.);
    for (long n = 0; n < cols; ++n)
    {
      const long j = forward ? n : cols - 1 - n;
      const long cell = i * cols + j;
      if (!hole[cell])
        continue;
      const double s = centreS(i), theta = centreTheta(j);
      double value = expectedPoints(i, j) + current[j] + carry;
      carry = 0.;
      const long count = std::max(0L, static_cast<long>(std::floor(value + 0.5)));
      for (long k = 0; k < count; ++k)
      {
        const double u = unitHash(i, j, parameters.seed, 2 * k), v = unitHash(i, j, parameters.seed, 2 * k + 1);
        emit(cell, Eigen::Vector2d(s + (u - 0.5) * 0.5 * grid.ds, theta + (v - 0.5) * 0.5 * grid.dtheta));
      }
      value -= static_cast<double>(count);
      // Targets: ahead in this row (7), behind, below, ahead in the next row (3, 5, 1).
      const bool has_ahead = n + 1 < cols && hole[i * cols + grid.wrap(j + step)];
      const bool has_next = i + 1 < grid.rows;
      const double w_ahead = has_ahead ? 7. : 0.;
      const double w_b = has_next && hole[(i + 1) * cols + grid.wrap(j - step)] ? 3. : 0.;
      const double w_c = has_next && hole[(i + 1) * cols + j] ? 5. : 0.;
      const double w_d = has_next && hole[(i + 1) * cols + grid.wrap(j + step)] ? 1. : 0.;
      const double total = w_ahead + w_b + w_c + w_d;
      if (total == 0.)
      {
        carry = value;
        continue;
      }
      current[grid.wrap(j + step)] += value * w_ahead / total;
      next[grid.wrap(j - step)] += value * w_b / total;
      next[j] += value * w_c / total;
      next[grid.wrap(j + step)] += value * w_d / total;
    }
  }
}

void
Filler::cover()
{
  // The corners and the centre of every hole cell (each corner once, in raster order): a probe
  // farther than the hole radius from every point gets one. A spot between covered probes lies
  // within about the hole radius of a point (measured: at most 0.95 spacings on the presets).
  const auto visit_all = [this](long cell, const auto& callback) {
    visitBackground(cell, callback);
    visitGenerated(cell, callback);
  };
  const auto probe = [&](long i, long j, double s, double theta) {
    if (!anyWithin(i, j, s, theta, radiusAt(i, j), visit_all))
      emit(i * grid.cols + j, Eigen::Vector2d(s, theta));
  };
  for (long i = 0; i <= grid.rows; ++i)
    for (long j = 0; j < grid.cols; ++j)
    {
      const long below = std::max(0L, i - 1), above = std::min(grid.rows - 1, i);
      const bool corner = hole[below * grid.cols + j] || hole[below * grid.cols + grid.wrap(j - 1)] ||
                          hole[above * grid.cols + j] || hole[above * grid.cols + grid.wrap(j - 1)];
      if (corner)  // registered in the cell above and ahead of the corner
        probe(above, j, grid.s0 + static_cast<double>(i) * grid.ds, static_cast<double>(j) * grid.dtheta);
      if (i < grid.rows && hole[i * grid.cols + j])
        probe(i, j, centreS(i), centreTheta(j));
    }
}
void
Filler::readScan(const Eigen::Matrix2Xd& chart, const std::vector<char>& background,
                 const std::vector<Eigen::Index>& usable, std::size_t bg_total, std::vector<double>& bg_count,
                 std::vector<double>& removed_count)
{
  const long cr = grid.coarse_rows, cc = grid.coarse_cols;
  first_row.assign(cc, grid.rows);
  last_row.assign(cc, -1);
  bg_count.assign(cr * cc, 0.);
  removed_count.assign(cr * cc, 0.);
  std::vector<long> bg_cell;
  bg.reserve(bg_total);
  bg_cell.reserve(bg_total);
  for (const Eigen::Index k : usable)
  {
    const long i = grid.row(chart(0, k)), j = grid.col(chart(1, k));
    const long jc = j / grid.block;
    first_row[jc] = std::min(first_row[jc], i);
    last_row[jc] = std::max(last_row[jc], i);
    if (background[k])
    {
      ++bg_count[grid.coarse(i, j)];
      bg.emplace_back(chart(0, k), chart(1, k));
      bg_cell.push_back(i * grid.cols + j);
    }
    else
      ++removed_count[grid.coarse(i, j)];
  }
  bg_start = sortPointsByCell(bg, bg_cell, grid.rows * grid.cols);
}

void
Filler::fill(const std::vector<double>& bg_count, const std::vector<double>& removed_count)
{
  measureDensity(bg_count, removed_count);
  markHoles();
  dropSmallHoles();
  if (measureDensity(bg_count, removed_count))
  {
    markHoles();
    dropSmallHoles();
  }
  gen_head.assign(grid.rows * grid.cols, -1);
  diffuse();
  cover();
}

/** \brief The chart points with finite coordinates, how many of them are background, and their
 *  extent along s. */
struct ScannedPoints
{
  std::vector<Eigen::Index> usable;
  std::size_t background = 0;
  double s_lo = std::numeric_limits<double>::infinity(), s_hi = -std::numeric_limits<double>::infinity();
};

ScannedPoints
scannedPoints(const Eigen::Matrix2Xd& chart, const std::vector<char>& background)
{
  ScannedPoints scan;
  for (Eigen::Index k = 0; k < chart.cols(); ++k)
    if (chart.col(k).allFinite())
    {
      scan.usable.push_back(k);
      scan.background += background[k] != 0;
      scan.s_lo = std::min(scan.s_lo, chart(0, k));
      scan.s_hi = std::max(scan.s_hi, chart(0, k));
    }
  return scan;
}

/** \brief The chart grid over [\a s_lo, \a s_hi] at the overall spacing \a mean_spacing (the
 *  parameters' cell sizes, or half a spacing and eight spacings) on a surface of \a radius. */
ChartGrid
fillGrid(const HoleFillingParameters& p, double radius, double s_lo, double s_hi, double mean_spacing)
{
  const double cell = p.cell_size > 0. ? p.cell_size : 0.5 * mean_spacing;
  const double coarse = p.density_cell_size > 0. ? p.density_cell_size : 8. * mean_spacing;
  ChartGrid grid;
  grid.block = std::max(2L, std::lround(coarse / cell));
  grid.coarse_cols = std::max(3L, std::lround(kTwoPi * radius / (cell * grid.block)));
  grid.coarse_rows = std::max(1L, static_cast<long>(std::ceil((s_hi - s_lo) / (cell * grid.block))));
  grid.cols = grid.coarse_cols * grid.block;
  grid.rows = grid.coarse_rows * grid.block;
  grid.s0 = s_lo;
  grid.ds = (s_hi - s_lo) / static_cast<double>(grid.rows) * (1. + 1e-12);
  grid.dtheta = kTwoPi / static_cast<double>(grid.cols);
  return grid;
}

/** \brief The points and normals on the surface at the chart positions \a chart (their angles
 *  brought into [0, 2 pi)), each on its own: any thread count gives the same cloud. */
void
surfacePoints(const BSplineSurface& surface, std::vector<Eigen::Vector2d>& chart,
              pcl::PointCloud<pcl::PointNormal>& output)
{
  output.resize(chart.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(chart.size()); ++k)
  {
    double theta = chart[k](1);
    theta -= kTwoPi * std::floor(theta / kTwoPi);
    chart[k](1) = theta;
    const Eigen::Vector3d q = surface.point(chart[k](0), theta), n = surface.normal(chart[k](0), theta);
    pcl::PointNormal& out = output[k];
    out.getVector3fMap() = q.cast<float>();
    out.getNormalVector3fMap() = n.cast<float>();
    out.curvature = 0.f;
  }
  output.width = static_cast<std::uint32_t>(output.size());
  output.height = 1;
  output.is_dense = true;
}
}  // namespace

namespace detail
{
bool
fillChartHoles(const BSplineSurface& surface, const Eigen::Matrix2Xd& chart, const std::vector<char>& background,
               const HoleFillingParameters& parameters, pcl::PointCloud<pcl::PointNormal>& output,
               std::vector<Eigen::Vector2d>& chart_out, double& mean_spacing, std::string& error)
{
  output.clear();
  chart_out.clear();
  mean_spacing = 0.;
  const HoleFillingParameters& p = parameters;
  error = firstOutOfRange(parameterTable<HoleFillingParameters>(), p);
  if (!error.empty())
    return false;
  if (surface.empty())
  {
    error = "no base surface";
    return false;
  }
  // Finite chart points; the scanned length along the axis.
  const ScannedPoints scan = scannedPoints(chart, background);
  const double s_lo = scan.s_lo, s_hi = scan.s_hi;
  if (scan.background < 10)
  {
    error = "too few background points (" + std::to_string(scan.background) + ")";
    return false;
  }
  const double radius = surface.getRadius() > 0. ? surface.getRadius() : surface.radius(0.5 * (s_lo + s_hi), 0.);
  if (!(radius > 0.) || !(s_hi > s_lo))
  {
    error = "the base surface has no positive radius, or the points no extent along it";
    return false;
  }
  // Overall spacing g from the scanned area, then the grid.
  mean_spacing = std::sqrt(kTwoPi * radius * (s_hi - s_lo) / static_cast<double>(scan.background));
  const ChartGrid grid = fillGrid(p, radius, s_lo, s_hi, mean_spacing);
  if (static_cast<double>(grid.rows) * static_cast<double>(grid.cols) > 2e8)
  {
    error = "the cells are too small for the cloud's extent (more than 2e8 cells)";
    return false;
  }
  Filler filler(surface, p, grid);
  std::vector<double> bg_count, removed_count;
  filler.readScan(chart, background, scan.usable, scan.background, bg_count, removed_count);
  filler.fill(bg_count, removed_count);
  chart_out = std::move(filler.generated);
  surfacePoints(surface, chart_out, output);
  return true;
}
}  // namespace detail
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::BaseSurfaceHoleFilling)
