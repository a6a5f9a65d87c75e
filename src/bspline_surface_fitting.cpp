#include <pcl_decoration/impl/bspline_surface_fitting.hpp>
#include "detail/instantiate.h"
#include "detail/cell_sort.h"
#include <pcl_decoration/impl/huge_page_allocator.h>

#include <pcl/point_types.h>

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>

namespace pcl_decoration
{
ParameterTable<BSplineSurfaceParameters>
parameterFields(const BSplineSurfaceParameters*)
{
  using P = BSplineSurfaceParameters;
  return {
      numberField("knot_spacing", "knot-spacing", "D", &P::knot_spacing, finiteIn(atLeast(0)),
                  "knot spacing along the axis", "0.75 R"),
      numberField("angular_knots", "angular-knots", "N", &P::angular_knots, atLeast(3),
                  "knot intervals around the limb"),
      numberField("smoothness", "smoothness", "L", &P::smoothness, finiteIn(atLeast(0)),
                  "second-difference penalty, relative"),
      numberField("upper_cut", "upper-cut", "K", &P::upper_cut, above(0), "residuals above +K sigma trimmed"),
      numberField("lower_cut", "lower-cut", "K", &P::lower_cut, above(0), "residuals below -K sigma trimmed"),
      numberField("max_rounds", "max-rounds", "N", &P::max_rounds, atLeast(1), "trimmed reweighting rounds at most")};
}

namespace
{
/** \brief The value of rank \a rank (0-based) of \a values, as std::nth_element would place it,
 *  found by counting: the values go into equal-width buckets between their extremes (the bucket
 *  index is monotone in the value, so the buckets keep the order), and only the bucket holding the
 *  rank is selected in. Two linear passes instead of a selection over all of them. */
double
valueOfRank(const std::vector<double>& values, std::size_t rank)
{
  constexpr std::size_t buckets = 4096;
  const auto [lowest, highest] = std::minmax_element(values.begin(), values.end());
  const double lo = *lowest, width = *highest - lo;
  if (!(width > 0.) || !std::isfinite(width))
  {
    std::vector<double> copy = values;
    std::nth_element(copy.begin(), copy.begin() + static_cast<std::ptrdiff_t>(rank), copy.end());
    return copy[rank];
  }
  const double scale = static_cast<double>(buckets) / width;
  const auto bucketOf = [&](double v) { return std::min(buckets - 1, static_cast<std::size_t>((v - lo) * scale)); };
  std::vector<std::size_t> count(buckets, 0);
  for (const double v : values)
    ++count[bucketOf(v)];
  std::size_t bucket = 0, before = 0;
  while (before + count[bucket] <= rank)
    before += count[bucket++];
  std::vector<double> inside;
  inside.reserve(count[bucket]);
  for (const double v : values)
    if (bucketOf(v) == bucket)
      inside.push_back(v);
  const auto at = inside.begin() + static_cast<std::ptrdiff_t>(rank - before);
  std::nth_element(inside.begin(), at, inside.end());
  return *at;
}

/** \brief Robust noise level: 1.4826 MAD of the residuals of the points with a positive weight
 *  (\a kept: scratch, reused from round to round). */
double
robustSigma(const Eigen::VectorXd& residuals, const Eigen::VectorXd& weights, std::vector<double>& kept)
{
  kept.clear();
  kept.reserve(static_cast<std::size_t>(residuals.size()));
  for (Eigen::Index k = 0; k < residuals.size(); ++k)
    if (weights(k) > 0.)
      kept.push_back(residuals(k));
  if (kept.empty())
    return 0.;
  const double centre = valueOfRank(kept, kept.size() / 2);
  for (double& e : kept)
    e = std::abs(e - centre);
  return 1.4826 * valueOfRank(kept, kept.size() / 2);
}

/** \brief Second-difference operator on the coefficient grid (i_s, i_theta), along s (open) and
 *  around theta (periodic), stacked: the P-spline penalty is its Gram matrix. */
Eigen::SparseMatrix<double>
secondDifferences(int rows_s, int columns_theta)
{
  std::vector<Eigen::Triplet<double>> triplets;
  int row = 0;
  const auto at = [columns_theta](int i, int j) { return i * columns_theta + (j + columns_theta) % columns_theta; };
  const auto difference = [&](int a, int b, int c) {
    triplets.emplace_back(row, a, 1.);
    triplets.emplace_back(row, b, -2.);
    triplets.emplace_back(row, c, 1.);
    ++row;
  };
  for (int i = 0; i < rows_s; ++i)
    for (int j = 0; j < columns_theta; ++j)
    {
      if (i > 0 && i + 1 < rows_s)
        difference(at(i - 1, j), at(i, j), at(i + 1, j));
      difference(at(i, j - 1), at(i, j), at(i, j + 1));
    }
  Eigen::SparseMatrix<double> d(row, rows_s * columns_theta);
  d.setFromTriplets(triplets.begin(), triplets.end());
  return d;
}

/** \brief The normal equations of the weighted least-squares spline fit, kept per grid cell (the
 *  points of a cell share their 16 basis functions), so that a reweighting round only adds or
 *  removes the points whose weight changed. */
class CellNormalEquations
{
public:
  CellNormalEquations(const BSplineSurface& surface, const Eigen::Matrix3Xd& coordinates)
    : surface_(surface), coordinates_(coordinates), rows_(surface.getIntervalsS() + 3),
      columns_(surface.getIntervalsTheta()),
      gram_(static_cast<std::size_t>(surface.getIntervalsS() * columns_), Eigen::Matrix<double, 16, 16>::Zero()),
      moment_(gram_.size(), Eigen::Matrix<double, 16, 1>::Zero()), cell_(static_cast<std::size_t>(coordinates.cols()))
  {
    // Only the cells are kept: the factors are recomputed where needed (cheaper than 64 bytes a
    // point of fresh memory, and the same values).
#pragma omp parallel for schedule(static)
    for (Eigen::Index k = 0; k < coordinates.cols(); ++k)
    {
      Eigen::Vector4d along, around;
      cell_[k] = basis(k, along, around);
    }
    const Eigen::SparseMatrix<double> d = secondDifferences(rows_, columns_);
    penalty_ = d.transpose() * d;
  }

  /** \brief Add every point k with weight w (k) > 0, cells in parallel; each cell sums its points
   *  in index order, as add () one by one does (the same sums, whatever the thread count). */
  void
  addAll(const Eigen::VectorXd& w)
  {
    detail::HugePageVector<int> by_cell;
    const std::vector<std::size_t> start = detail::sortByCell(cell_, gram_.size(), by_cell);
#pragma omp parallel for schedule(dynamic, 16)
    for (std::ptrdiff_t c = 0; c < static_cast<std::ptrdiff_t>(gram_.size()); ++c)
      for (std::size_t m = start[c]; m < start[c + 1]; ++m)
        if (w(by_cell[m]) > 0.)
          add(by_cell[m], w(by_cell[m]));
  }

  /** \brief Add point k with weight w (a negative w removes it). */
  void
  add(Eigen::Index k, double w)
  {
    Eigen::Vector4d along, around;
    basis(k, along, around);
    Eigen::Matrix<double, 16, 1> v;
    for (int a = 0; a < 4; ++a)
      v.segment<4>(4 * a) = along(a) * around;
    gram_[cell_[k]].noalias() += (w * v) * v.transpose();
    moment_[cell_[k]] += (w * coordinates_(2, k)) * v;
  }

  /** \brief The coefficients minimising the weighted squares plus the penalty. */
  bool
  solve(double smoothness, Eigen::VectorXd& coefficients) const
  {
    const int n = rows_ * columns_;
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(gram_.size() * 256);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    double trace = 0.;
    int index[16];
    for (std::size_t cell = 0; cell < gram_.size(); ++cell)
    {
      const int i = static_cast<int>(cell) / columns_, j = static_cast<int>(cell) % columns_;
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c)
          index[4 * a + c] = (i + a) * columns_ + (j + c) % columns_;
      const Eigen::Matrix<double, 16, 16>& g = gram_[cell];
      for (int a = 0; a < 16; ++a)
      {
        rhs(index[a]) += moment_[cell](a);
        trace += g(a, a);
        for (int b = 0; b < 16; ++b)
          triplets.emplace_back(index[a], index[b], g(a, b));
      }
    }
    if (!(trace > 0.))
      return false;
    Eigen::SparseMatrix<double> system(n, n);
    system.setFromTriplets(triplets.begin(), triplets.end());
    const double scale = trace / n;
    Eigen::SparseMatrix<double> identity(n, n);
    identity.setIdentity();
    system += (smoothness * scale) * penalty_ + (1e-9 * scale) * identity;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system);
    if (solver.info() != Eigen::Success)
      return false;
    const Eigen::VectorXd solution = solver.solve(rhs);
    if (solver.info() != Eigen::Success || !solution.allFinite())
      return false;
    coefficients = solution;
    return true;
  }

  /** \brief Residuals r - rho of all points for the coefficients, in \a e. */
  void
  residuals(const Eigen::VectorXd& coefficients, Eigen::VectorXd& e) const
  {
    e.resize(coordinates_.cols());
#pragma omp parallel for schedule(static)
    for (Eigen::Index k = 0; k < coordinates_.cols(); ++k)
    {
      Eigen::Vector4d along, around;
      basis(k, along, around);
      const int i = cell_[k] / columns_, j = cell_[k] % columns_;
      double rho = 0.;
      for (int a = 0; a < 4; ++a)
      {
        const double* row = coefficients.data() + (i + a) * columns_;
        double sum = 0.;
        for (int c = 0; c < 4; ++c)
          sum += around(c) * row[(j + c) % columns_];
        rho += along(a) * sum;
      }
      e(k) = coordinates_(2, k) - rho;
    }
  }

private:
  /** \brief Point k's basis factors along and around; its cell. */
  int
  basis(Eigen::Index k, Eigen::Vector4d& along, Eigen::Vector4d& around) const
  {
    return surface_.basisFactors(coordinates_(0, k), coordinates_(1, k), along, around);
  }

  const BSplineSurface& surface_;
  const Eigen::Matrix3Xd& coordinates_;
  int rows_, columns_;
  std::vector<Eigen::Matrix<double, 16, 16>, Eigen::aligned_allocator<Eigen::Matrix<double, 16, 16>>> gram_;
  std::vector<Eigen::Matrix<double, 16, 1>, Eigen::aligned_allocator<Eigen::Matrix<double, 16, 1>>> moment_;
  detail::HugePageVector<int> cell_;  ///< fresh per-point memory in huge pages
  Eigen::SparseMatrix<double> penalty_;
};

/** \brief The span along the axis the base surface covers: the points' s from the lowest to the
 *  highest, less a tail of at most 1 % of the points beyond a gap wider than \a gap (strays past
 *  the limb's ends: one 1.8e5 radii off a 1000-point limb, found by the fuzzer, asked for 62k knot
 *  intervals and a minute of sparse factorisation). */
std::pair<double, double>
axialSpan(const std::vector<double>& s, double gap)
{
  const auto [lowest, highest] = std::minmax_element(s.begin(), s.end());
  double lo = *lowest, hi = *highest;
  const std::size_t tail = s.size() / 100;
  if (tail == 0)
    return {lo, hi};
  const double lo_edge = valueOfRank(s, tail), hi_edge = valueOfRank(s, s.size() - 1 - tail);
  std::vector<double> below, above;
  for (const double v : s)
  {
    if (v <= lo_edge)
      below.push_back(v);
    if (v >= hi_edge)
      above.push_back(v);
  }
  std::sort(below.begin(), below.end());
  std::sort(above.begin(), above.end());
  for (std::size_t i = 0; i + 1 < below.size(); ++i)
    if (below[i + 1] - below[i] > gap)
      lo = below[i + 1];
  for (std::size_t i = above.size() - 1; i > 0; --i)
    if (above[i] - above[i - 1] > gap)
      hi = above[i - 1];
  return {lo, hi};
}
}  // namespace

namespace detail
{
bool
fitBaseSurface(const Eigen::Matrix3Xd& coordinates, const std::vector<char>& excluded,
               const BSplineSurfaceParameters& parameters, BSplineSurface& surface, Eigen::VectorXd& heights,
               Eigen::VectorXd& weights, int& rounds, std::string& error)
{
  rounds = 0;
  error = firstOutOfRange(parameters);
  if (!error.empty())
    return false;
  const Eigen::Index n = coordinates.cols();
  const int angular = parameters.angular_knots;
  const auto usable = std::count(excluded.begin(), excluded.end(), char(0));
  if (static_cast<double>(usable) < 4. * 16. * angular)
  {
    error = "too few usable points for the base surface: " + std::to_string(usable);
    return false;
  }
  std::vector<double> r(static_cast<std::size_t>(n)), s(static_cast<std::size_t>(n));
  Eigen::Map<Eigen::RowVectorXd>(r.data(), n) = coordinates.row(2);
  Eigen::Map<Eigen::RowVectorXd>(s.data(), n) = coordinates.row(0);
  const double radius = valueOfRank(r, r.size() / 2);  // the median (n > 0 here)
  if (!(radius > 0.))
  {
    error = "the points lie on the axis (median radius 0)";
    return false;
  }
  const double spacing = parameters.knot_spacing > 0. ? parameters.knot_spacing : 0.75 * radius;
  const auto [s_min, s_max] = axialSpan(s, spacing);
  // Points past the span (strays) are not fitted; their heights are taken at its ends.
  std::vector<char> left_out(excluded);
  weights.resize(n);
  for (Eigen::Index k = 0; k < n; ++k)
  {
    const std::size_t i = static_cast<std::size_t>(k);
    left_out[i] = left_out[i] || s[i] < s_min || s[i] > s_max;
    weights(k) = left_out[i] ? 0. : 1.;
  }
  const double intervals = std::ceil((s_max - s_min) / spacing);
  if (!(intervals < 1e5))
  {
    error = "the knot spacing is too small for the limb's length";
    return false;
  }
  surface.setGrid(s_min, s_max, std::max(1, static_cast<int>(intervals)), angular, radius);
  surface.setRadius(radius);

  // Trimmed reweighting (docs/design.md §6): refit, re-estimate sigma, re-trim, until the kept set is stable
  // (at most 0.05 % of the points change). The upper cut opens over the first half of the rounds
  // (0.5, 1, ... 2.5 sigma by default): the first fit takes every point, and where decoration
  // covers a third of the surface (a short fragment) it rides up so far, and sigma with it, that
  // the full cut at once kept the decoration and the fit stayed there.
  const int opening = std::max(1, parameters.max_rounds / 2);
  CellNormalEquations equations(surface, coordinates);
  equations.addAll(weights);
  Eigen::VectorXd coefficients, next(n);
  std::vector<double> scratch;
  for (rounds = 1; rounds <= parameters.max_rounds; ++rounds)
  {
    if (!equations.solve(parameters.smoothness, coefficients))
    {
      error = "the base surface's normal equations cannot be solved";
      return false;
    }
    equations.residuals(coefficients, heights);
    const double sigma = robustSigma(heights, weights, scratch);
    if (rounds == parameters.max_rounds)
      break;
    const double upper = parameters.upper_cut * std::min(1., static_cast<double>(rounds) / opening);
    std::size_t changed = 0;
    for (Eigen::Index k = 0; k < n; ++k)
    {
      next(k) = !left_out[static_cast<std::size_t>(k)] && heights(k) <= upper * sigma &&
                        heights(k) >= -parameters.lower_cut * sigma
                    ? 1.
                    : 0.;
      if (next(k) != weights(k))
      {
        equations.add(k, next(k) - weights(k));
        ++changed;
      }
    }
    if (rounds >= opening && changed * 2000 <= static_cast<std::size_t>(n))  // stable: at most 0.05 % changed
      break;
    if (next.sum() < 16. * angular)
    {
      error = "too few points left on the base surface after trimming";
      return false;
    }
    weights.swap(next);
  }
  surface.setCoefficients(coefficients);
  surface.setNoiseLevel(robustSigma(heights, weights, scratch));
  return true;
}
}  // namespace detail
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::BSplineSurfaceFitting)
