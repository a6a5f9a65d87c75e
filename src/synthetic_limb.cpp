/**
 * \file synthetic_limb.cpp
 * \brief SyntheticLimb (docs/design.md §5): sampling by area on a fine cell grid with rejection, the scan
 *        effects, the true centreline, nearest-surface queries, the labelling floor and the
 *        analytic label areas. The surface itself is in synthetic_limb_surface.cpp.
 */

#include <pcl_decoration/synthetic_limb.h>
#include "detail/synthetic_limb_surface.h"

#include <pcl/console/print.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace pcl_decoration
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2. * kPi;
/** Points per independently seeded block of generate(): blocks may run in parallel, the
 *  cloud does not depend on the thread count. */
constexpr std::size_t kBlockSize = 4096;
/** Safety factor on a cell's sampled maximum of the density (rejection sampling bound). */
constexpr double kBoundMargin = 1.15;
/** Spacing of the dense noiseless sample behind nearestSurfacePoint (radius units). */
constexpr double kDenseSpacing = 0.02;
/** RNG streams besides the point blocks (which use 1, 2, ...). */
constexpr std::uint32_t kStrayStream = 0xffffffffu;
constexpr std::uint32_t kShuffleStream = 0xfffffffeu;
constexpr std::uint32_t kDenseStream = 0xfffffffdu;

double
unitFactor(const std::string& units)
{
  if (units == "m")
    return 0.01;
  if (units == "mm")
    return 10.;
  return 1.;  // "cm"; anything else is refused by LimbSurface
}

/** A deterministic uniform in [0, 1) from an integer (splitmix64), for jittered quadrature. */
double
hashUniform(std::uint64_t x)
{
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * (1.0 / 9007199254740992.0);
}

/** \brief Rejection sampling in (s, theta) of one tube: a cell is drawn with probability
 *  proportional to its bound on the density, a point uniformly in it, and kept with probability
 *  density / bound. */
struct TubeSampler
{
  std::vector<double> cumulative;  ///< running sum of bound * cell area
  std::vector<double> bound;       ///< per cell
};

/** \brief One tube (the main limb or a branch): its surface, its sampling grid and, lazily
 *  (thread-safe), the area element on the grid and its samplers. */
struct LimbTube
{
  LimbTube(const SyntheticLimbParameters& p, const detail::LimbPlacement& placement, bool with_holes)
    : parameters(p), surface(p, placement), holes(with_holes)
  {
    const double cell = std::clamp(surface.smallestFeature(), 0.01, 0.025);
    s_cells = std::max<std::size_t>(8, static_cast<std::size_t>(std::ceil(surface.length() / cell)));
    theta_cells =
        std::max<std::size_t>(16, static_cast<std::size_t>(std::ceil(kTwoPi * surface.maxBaseRadius() / cell)));
    // Keep the grid below ~2M cells on very long limbs or very fine features.
    while (s_cells * theta_cells > 2000000u)
    {
      s_cells = (s_cells * 3) / 4;
      theta_cells = (theta_cells * 3) / 4;
    }
    ds = surface.length() / s_cells;
    dtheta = kTwoPi / theta_cells;
  }

  /** \brief The scan's density factor at (s, theta): one-sided drop, second pass, holes. */
  double
  scanFactor(double s, double theta) const
  {
    if (holes)
      for (const ScanHole& hole : parameters.holes)
      {
        const double a = s - hole.position * surface.length();
        const double b = detail::wrapAngle(theta - hole.angle) * surface.baseRadius(s, theta);
        if (a * a + b * b < hole.radius * hole.radius)
          return 0.;
      }
    return (1. - parameters.density_variation * 0.5 * (1. - std::cos(theta))) * (inOverlap(theta) ? 2. : 1.);
  }
  /** \brief The second pass covers the sector of angular width 2 pi * overlap_fraction centred on theta = pi/2. */
  bool
  inOverlap(double theta) const
  {
    return parameters.overlap_fraction > 0. &&
           std::abs(detail::wrapAngle(theta - 0.5 * kPi)) < kPi * parameters.overlap_fraction;
  }
  bool
  hasScanEffects() const
  {
    return parameters.density_variation > 0. || parameters.overlap_fraction > 0. ||
           (holes && !parameters.holes.empty());
  }

  /** \brief Area element at the grid nodes and cell centres. */
  void
  buildGrid() const
  {
    node_area.assign((s_cells + 1) * theta_cells, 0.);
    centre_area.assign(s_cells * theta_cells, 0.);
#pragma omp parallel for schedule(static)
    for (long i = 0; i <= static_cast<long>(s_cells); ++i)
      for (std::size_t j = 0; j < theta_cells; ++j)
      {
        node_area[i * theta_cells + j] = surface.areaElement(i * ds, j * dtheta);
        if (i < static_cast<long>(s_cells))
          centre_area[i * theta_cells + j] = surface.areaElement((i + 0.5) * ds, (j + 0.5) * dtheta);
      }
  }

  TubeSampler
  buildSampler(bool scan) const
  {
    std::call_once(grid_once, [this] { buildGrid(); });
    TubeSampler sampler;
    sampler.bound.resize(s_cells * theta_cells);
    sampler.cumulative.resize(s_cells * theta_cells);
    auto factor = [&](double s, double t) { return scan ? scanFactor(s, t) : 1.; };
    // Half the cell's diagonal on the surface: decorations nearer than this may reach into it.
    const double margin = 0.5 * std::hypot(ds, dtheta * surface.maxBaseRadius());
    double sum = 0.;
    for (std::size_t i = 0; i < s_cells; ++i)
      for (std::size_t j = 0; j < theta_cells; ++j)
      {
        const std::size_t j1 = (j + 1) % theta_cells;
        const double sc = (i + 0.5) * ds, tc = (j + 0.5) * dtheta;
        double area = centre_area[i * theta_cells + j], f = factor(sc, tc);
        for (std::size_t a = 0; a < 2; ++a)
          for (std::size_t c = 0; c < 2; ++c)
          {
            area = std::max(area, node_area[(i + a) * theta_cells + (c ? j1 : j)]);
            f = std::max(f, factor((i + a) * ds, (j + c) * dtheta));
          }
        const double b = kBoundMargin * f * std::max(area, surface.areaElementBound(sc, tc, margin));
        sampler.bound[i * theta_cells + j] = b;
        sum += b * ds * dtheta;
        sampler.cumulative[i * theta_cells + j] = sum;
      }
    return sampler;
  }

  const TubeSampler&
  sampler(bool scan) const
  {
    if (scan && hasScanEffects())
    {
      std::call_once(scan_sampler_once, [this] { scan_sampler = buildSampler(true); });
      return scan_sampler;
    }
    std::call_once(pure_sampler_once, [this] { pure_sampler = buildSampler(false); });
    return pure_sampler;
  }

  /** \brief One trial of the rejection sampling: (s, theta) drawn from the bound, and whether it
   *  is kept (density proportional to area, times the scan factor); the surface's value there
   *  goes to \a at. */
  bool
  trial(const TubeSampler& sampler, bool scan, detail::LimbRandom& random, detail::LimbSurfaceValue& at,
        Eigen::Vector2d& st) const
  {
    const double total = sampler.cumulative.back();
    const double u = random.uniform() * total;
    const std::size_t cell = std::min<std::size_t>(
        std::upper_bound(sampler.cumulative.begin(), sampler.cumulative.end(), u) - sampler.cumulative.begin(),
        sampler.cumulative.size() - 1);
    const std::size_t i = cell / theta_cells, j = cell % theta_cells;
    st.x() = (i + random.uniform()) * ds;
    st.y() = (j + random.uniform()) * dtheta;
    const double density = surface.areaElement(st.x(), st.y(), &at) * (scan ? scanFactor(st.x(), st.y()) : 1.);
    return random.uniform() * sampler.bound[cell] < density;
  }

  SyntheticLimbParameters parameters;
  detail::LimbSurface surface;
  bool holes;  ///< whether the scan's holes are on this tube (the main limb's chart)
  std::size_t s_cells, theta_cells;
  double ds, dtheta;

  mutable std::once_flag grid_once, pure_sampler_once, scan_sampler_once;
  mutable std::vector<double> node_area, centre_area;
  mutable TubeSampler pure_sampler, scan_sampler;
};

/** \brief A point of the union's chart: which tube, and (s, theta) on it. */
struct TubeFoot
{
  std::size_t tube = 0;
  Eigen::Vector2d st = Eigen::Vector2d::Zero();
};

/** \brief The tubes of a limb (the main limb, then its branches), built in place. */
std::vector<std::unique_ptr<LimbTube>>
makeTubes(const SyntheticLimbParameters& p)
{
  std::vector<std::unique_ptr<LimbTube>> tubes;
  tubes.push_back(std::make_unique<LimbTube>(p, detail::LimbPlacement(), true));
  std::uint32_t labels = static_cast<std::uint32_t>(tubes[0]->surface.partCount());
  for (const BranchParameters& branch : p.branches)
  {
    const SyntheticLimbParameters q = detail::branchTubeParameters(p, branch);
    const detail::LimbSurface unplaced(q);
    const detail::LimbPlacement placement = detail::branchPlacement(tubes[0]->surface, branch, unplaced, labels);
    tubes.push_back(std::make_unique<LimbTube>(q, placement, false));
    labels += static_cast<std::uint32_t>(unplaced.partCount());
  }
  return tubes;
}
}  // namespace

/** \brief Everything derived from the parameters: the tubes, and lazily (thread-safe) the
 *  analytic areas and the dense sample of their union with its search tree. */
struct SyntheticLimb::Model
{
  explicit Model(const SyntheticLimbParameters& p) : parameters(p), tubes(makeTubes(p)) {}

  const detail::LimbSurface&
  surface(std::size_t tube = 0) const
  {
    return tubes[tube]->surface;
  }
  std::size_t
  partCount() const
  {
    std::size_t count = 0;
    for (const auto& tube : tubes)
      count += tube->surface.partCount();
    return count;
  }

  /** \brief Whether x (radius units) lies inside a tube other than \a tube. */
  bool
  insideOther(std::size_t tube, const Eigen::Vector3d& x, bool decorated = true) const
  {
    for (std::size_t k = 0; k < tubes.size(); ++k)
      if (k != tube && tubes[k]->surface.contains(x, decorated))
        return true;
    return false;
  }

  /** \brief Total bound mass of the tubes' samplers (the union's rejection sampling). */
  double
  samplerMass(bool scan) const
  {
    double mass = 0.;
    for (const auto& tube : tubes)
      mass += tube->sampler(scan).cumulative.back();
    return mass;
  }

  /** \brief One point drawn with density proportional to area (times the scan factor) on the
   *  union of the tubes: a tube by its bound mass, one trial on it, kept unless it lies inside
   *  another tube. The surface's value there goes to \a at. A single tube draws exactly as the
   *  unbranched limb always has. */
  TubeFoot
  draw(bool scan, detail::LimbRandom& random, detail::LimbSurfaceValue& at) const
  {
    TubeFoot foot;
    if (tubes.size() == 1)
    {
      const TubeSampler& sampler = tubes[0]->sampler(scan);
      while (!tubes[0]->trial(sampler, scan, random, at, foot.st))
      {}
      return foot;
    }
    const double mass = samplerMass(scan);
    for (;;)
    {
      double u = random.uniform() * mass;
      foot.tube = 0;
      while (foot.tube + 1 < tubes.size() && u >= tubes[foot.tube]->sampler(scan).cumulative.back())
        u -= tubes[foot.tube++]->sampler(scan).cumulative.back();
      const LimbTube& tube = *tubes[foot.tube];
      if (tube.trial(tube.sampler(scan), scan, random, at, foot.st) &&
          !insideOther(foot.tube, tube.surface.point(foot.st.x(), foot.st.y(), at)))
        return foot;
    }
  }

  /** \brief Label areas (index = label) and total, radius units, by jittered 3x3 quadrature per
   *  cell of every tube, leaving out what lies inside another tube. */
  void
  integrateAreas() const
  {
    const std::size_t parts = partCount() + 1;
    label_areas.assign(parts, 0.);
    for (std::size_t k = 0; k < tubes.size(); ++k)
    {
      const LimbTube& tube = *tubes[k];
      const bool cut = tubes.size() > 1;
      std::vector<double> rows(tube.s_cells * parts, 0.);
      const int sub = 3;
#pragma omp parallel for schedule(static)
      for (long i = 0; i < static_cast<long>(tube.s_cells); ++i)
        for (std::size_t j = 0; j < tube.theta_cells; ++j)
          for (int a = 0; a < sub; ++a)
            for (int b = 0; b < sub; ++b)
            {
              const std::uint64_t key = ((static_cast<std::uint64_t>(i) * tube.theta_cells + j) * sub + a) * sub + b;
              const double s = (i + (a + hashUniform(2 * key)) / sub) * tube.ds;
              const double t = (j + (b + hashUniform(2 * key + 1)) / sub) * tube.dtheta;
              detail::LimbSurfaceValue v;
              const double element = tube.surface.areaElement(s, t, &v);
              if (cut && insideOther(k, tube.surface.point(s, t, v)))
                continue;
              rows[i * parts + v.label] += element;
            }
      for (std::size_t i = 0; i < tube.s_cells; ++i)
        for (std::size_t l = 0; l < parts; ++l)
          label_areas[l] += rows[i * parts + l] * tube.ds * tube.dtheta / (sub * sub);
    }
    total_area = 0.;
    for (double a : label_areas)
      total_area += a;
  }

  /** \brief A dense noiseless area-uniform sample of the union and its kd-tree. */
  void
  buildDenseSample() const
  {
    const double area = samplerMass(false) / kBoundMargin;
    const std::size_t count =
        static_cast<std::size_t>(std::clamp(area / (kDenseSpacing * kDenseSpacing), 20000., 1000000.));
    detail::LimbRandom random(parameters.seed, kDenseStream);
    dense_feet.resize(count);
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->resize(count);
    detail::LimbSurfaceValue v;
    for (std::size_t n = 0; n < count; ++n)
    {
      const TubeFoot foot = draw(false, random, v);
      dense_feet[n] = foot;
      (*cloud)[n].getVector3fMap() = surface(foot.tube).point(foot.st.x(), foot.st.y(), v).cast<float>();
    }
    dense_tree.setInputCloud(cloud);
  }

  /** \brief The nearest dense sample to p: its index, or -1. */
  int
  nearestDense(const Eigen::Vector3d& p, float& squared_distance) const
  {
    pcl::PointXYZ query;
    query.getVector3fMap() = p.cast<float>();
    pcl::Indices index(1);
    std::vector<float> distance(1);
    if (dense_tree.nearestKSearch(query, 1, index, distance) != 1)
      return -1;
    squared_distance = distance[0];
    return index[0];
  }

  Eigen::Vector3d
  point(const TubeFoot& foot, bool decorated = true) const
  {
    return surface(foot.tube).point(foot.st.x(), foot.st.y(), decorated);
  }

  /** \brief Foot of p (radius units) on the decorated surface. */
  TubeFoot
  nearestFoot(const Eigen::Vector3d& p) const
  {
    std::call_once(dense_once, [this] { buildDenseSample(); });
    if (tubes.size() == 1)
      return TubeFoot{0, nearestTubeFoot(p)};
    return nearestUnionFoot(p);
  }

  /** \brief The foot on a single tube: from the cylindrical projection first; then from the
   *  nearest dense sample unless the first foot is already at least as close as that sample (a
   *  point of the surface itself). */
  Eigen::Vector2d
  nearestTubeFoot(const Eigen::Vector3d& p) const
  {
    const detail::LimbSurface& s = surface();
    Eigen::Vector2d best = s.decoratedFoot(p, s.cylindricalCoordinates(p));
    const double best_distance = (s.point(best.x(), best.y(), true) - p).squaredNorm();
    float distance = 0.f;
    const int index = nearestDense(p, distance);
    if (index >= 0 && distance < best_distance)
    {
      const Eigen::Vector2d other = s.decoratedFoot(p, dense_feet[index].st);
      if ((s.point(other.x(), other.y(), true) - p).squaredNorm() < best_distance)
        best = other;
    }
    return best;
  }

  /** \brief The foot on the union: the nearest of every tube's foot (from its cylindrical
   *  projection, and on the nearest dense sample's tube from that sample) that is not inside
   *  another tube; the nearest dense sample itself where none is nearer (in the crotch). */
  TubeFoot
  nearestUnionFoot(const Eigen::Vector3d& p) const
  {
    TubeFoot best;
    double best_distance = std::numeric_limits<double>::infinity();
    const auto consider = [&](std::size_t tube, const Eigen::Vector2d& start) {
      const TubeFoot foot{tube, surface(tube).decoratedFoot(p, start)};
      const Eigen::Vector3d x = point(foot);
      const double d = (x - p).squaredNorm();
      if (d < best_distance && !insideOther(tube, x))
      {
        best = foot;
        best_distance = d;
      }
    };
    for (std::size_t k = 0; k < tubes.size(); ++k)
      consider(k, surface(k).cylindricalCoordinates(p));
    float distance = 0.f;
    const int index = nearestDense(p, distance);
    if (index >= 0 && distance < best_distance)
    {
      consider(dense_feet[index].tube, dense_feet[index].st);
      if (distance < best_distance)
        best = dense_feet[index];
    }
    return best;
  }

  SyntheticLimbParameters parameters;
  std::vector<std::unique_ptr<LimbTube>> tubes;

  mutable std::once_flag area_once, dense_once;
  mutable std::vector<double> label_areas;
  mutable double total_area = 0.;
  mutable std::vector<TubeFoot> dense_feet;
  mutable pcl::KdTreeFLANN<pcl::PointXYZ> dense_tree;
};

// ---------------------------------------------------------------------------------------------
SyntheticLimb::SyntheticLimb(const SyntheticLimbParameters& parameters)
  : parameters_(parameters), model_(std::make_shared<const Model>(parameters))
{}

double
SyntheticLimb::unitScale() const
{
  return parameters_.radius * unitFactor(parameters_.units);
}

double
SyntheticLimb::centrelineLength() const
{
  return parameters_.length * unitScale();
}

std::size_t
SyntheticLimb::partCount() const
{
  return model_->partCount();
}

std::size_t
SyntheticLimb::branchCount() const
{
  return model_->tubes.size() - 1;
}

void
SyntheticLimb::generate(pcl::PointCloud<pcl::PointXYZL>& cloud) const
{
  const Model& m = *model_;
  const SyntheticLimbParameters& p = parameters_;
  const double scale = unitScale();
  const std::size_t surface_count = p.point_count;
  const std::size_t stray_count = static_cast<std::size_t>(std::llround(p.stray_fraction * p.point_count));
  cloud.clear();
  if (!(m.samplerMass(true) > 1e-3 * m.samplerMass(false)))
  {
    PCL_ERROR("[pcl_decoration::SyntheticLimb::generate] The holes cover the whole surface: no points.\n");
    return;
  }
  cloud.resize(surface_count + stray_count);

  auto store = [&cloud, scale](std::size_t n, const Eigen::Vector3d& x, std::uint32_t label) {
    pcl::PointXYZL& q = cloud[n];
    q.getVector3fMap() = (x * scale).cast<float>();
    q.label = label;
  };
  const long blocks = static_cast<long>((surface_count + kBlockSize - 1) / kBlockSize);
#pragma omp parallel for schedule(dynamic)
  for (long b = 0; b < blocks; ++b)
  {
    detail::LimbRandom random(p.seed, static_cast<std::uint32_t>(b + 1));
    const std::size_t end = std::min(surface_count, (b + 1) * kBlockSize);
    for (std::size_t n = b * kBlockSize; n < end; ++n)
    {
      detail::LimbSurfaceValue v;
      const TubeFoot foot = m.draw(true, random, v);
      const detail::LimbSurface& surface = m.surface(foot.tube);
      Eigen::Vector3d x = surface.point(foot.st.x(), foot.st.y(), v);
      // In the overlap the density was doubled: half of the points there belong to the second
      // pass, offset along the normal; they keep the label of their surface spot.
      if (m.tubes[foot.tube]->inOverlap(foot.st.y()) && random.uniform() < 0.5)
        x += p.overlap_offset * surface.normal(foot.st.x(), foot.st.y());
      if (p.noise > 0.)
        x += p.noise * Eigen::Vector3d(random.normal(), random.normal(), random.normal());
      store(n, x, v.label);
    }
  }
  // Stray points: off the surface along its normal by 0.1 to 0.6 R, label 0.
  detail::LimbRandom stray_random(p.seed, kStrayStream);
  for (std::size_t n = 0; n < stray_count; ++n)
  {
    detail::LimbSurfaceValue v;
    const TubeFoot foot = m.draw(false, stray_random, v);
    const detail::LimbSurface& surface = m.surface(foot.tube);
    const double off = 0.1 + 0.5 * stray_random.uniform();
    store(surface_count + n,
          surface.point(foot.st.x(), foot.st.y(), v) + off * surface.normal(foot.st.x(), foot.st.y()), 0);
  }
  // Strays mixed in among the surface points (Fisher-Yates, own uniform deviates).
  if (stray_count > 0)
  {
    detail::LimbRandom shuffle(p.seed, kShuffleStream);
    for (std::size_t i = cloud.size() - 1; i > 0; --i)
    {
      const std::size_t j = std::min(i, static_cast<std::size_t>(shuffle.uniform() * (i + 1)));
      std::swap(cloud[i], cloud[j]);
    }
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
}

namespace
{
/** \brief A tube's true centreline sampled every \a step (radius units, <= 0 or not finite: 0.1),
 *  at most 10^6 + 2 samples, scaled to output units. */
void
tubeCentreline(const detail::LimbSurface& surface, double scale, double step, pcl::PointCloud<AxisPoint>& axis)
{
  const double length = surface.length();
  // At most kMaxCentrelineSamples samples: a smaller step is widened (a step of 1e-300 would ask
  // for more samples than memory holds, and overflow the count).
  constexpr double kMaxCentrelineSamples = 1e6;
  const double h = std::max((std::isfinite(step) && step > 0.) ? step / scale : 0.1, length / kMaxCentrelineSamples);
  const std::size_t count = static_cast<std::size_t>(std::floor(length / h + 1e-9)) + 1;
  const bool add_end = (count - 1) * h < length - 1e-9 * length;
  axis.clear();
  axis.reserve(count + 1);
  for (std::size_t i = 0; i < count + (add_end ? 1 : 0); ++i)
  {
    const double s = i < count ? i * h : length;
    const detail::LimbFrame f = surface.frame(s);
    AxisPoint a;
    a.getVector3fMap() = (f.C * scale).cast<float>();
    a.data[3] = 1.f;
    for (int c = 0; c < 3; ++c)
    {
      a.tangent[c] = static_cast<float>(f.T[c]);
      a.normal[c] = static_cast<float>(f.N[c]);
      a.binormal[c] = static_cast<float>(f.B[c]);
    }
    a.radius = static_cast<float>(surface.meanSectionRadius(s) * scale);
    a.arc_length = static_cast<float>(s * scale);
    axis.push_back(a);
  }
}
}  // namespace

void
SyntheticLimb::centreline(pcl::PointCloud<AxisPoint>& axis, double step) const
{
  tubeCentreline(model_->surface(), unitScale(), step, axis);
}

void
SyntheticLimb::branchCentreline(std::size_t branch, pcl::PointCloud<AxisPoint>& axis, double step) const
{
  axis.clear();
  if (branch >= 1 && branch < model_->tubes.size())
    tubeCentreline(model_->surface(branch), unitScale(), step, axis);
}

namespace
{
/** \brief The tube of a point query; the main limb's for one that does not exist. */
std::size_t
validTube(std::size_t tube, std::size_t count)
{
  return tube < count ? tube : 0;
}
}  // namespace

Eigen::Vector3d
SyntheticLimb::surfacePoint(double s, double theta, std::size_t tube) const
{
  const double scale = unitScale();
  return model_->surface(validTube(tube, model_->tubes.size())).point(s / scale, theta, true) * scale;
}

Eigen::Vector3d
SyntheticLimb::backgroundPoint(double s, double theta, std::size_t tube) const
{
  const double scale = unitScale();
  return model_->surface(validTube(tube, model_->tubes.size())).point(s / scale, theta, false) * scale;
}

double
SyntheticLimb::decorationHeight(double s, double theta, std::size_t tube) const
{
  return model_->surface(validTube(tube, model_->tubes.size())).value(s / unitScale(), theta).height * unitScale();
}

std::uint32_t
SyntheticLimb::labelAt(double s, double theta, std::size_t tube) const
{
  return model_->surface(validTube(tube, model_->tubes.size())).value(s / unitScale(), theta).label;
}

bool
SyntheticLimb::insideOtherTube(const Eigen::Vector3d& p, std::size_t tube, bool decorated) const
{
  return model_->insideOther(tube, p / unitScale(), decorated);
}

SurfaceSample
SyntheticLimb::nearestSurfacePoint(const Eigen::Vector3d& p) const
{
  SurfaceSample sample;
  if (!p.allFinite())
  {
    sample.point.setConstant(std::numeric_limits<double>::quiet_NaN());
    sample.distance = std::numeric_limits<double>::quiet_NaN();
    return sample;
  }
  const double scale = unitScale();
  const Eigen::Vector3d q = p / scale;
  const TubeFoot foot = model_->nearestFoot(q);
  const Eigen::Vector3d x = model_->point(foot);
  sample.point = x * scale;
  sample.s = foot.st.x() * scale;
  sample.theta = foot.st.y();
  sample.label = model_->surface(foot.tube).value(foot.st.x(), foot.st.y()).label;
  sample.distance = (x - q).norm() * scale;
  sample.tube = foot.tube;
  return sample;
}

double
SyntheticLimb::distanceToBackground(const Eigen::Vector3d& p) const
{
  if (!p.allFinite())
    return std::numeric_limits<double>::quiet_NaN();
  const double scale = unitScale();
  const Eigen::Vector3d q = p / scale;
  const Model& m = *model_;
  if (m.tubes.size() == 1)
  {
    const detail::LimbSurface& surface = m.surface();
    const Eigen::Vector2d st = surface.refineFoot(q, surface.cylindricalCoordinates(q), false);
    return (surface.point(st.x(), st.y(), false) - q).norm() * scale;
  }
  // On a fork: the nearest background foot not inside another background tube; in the crotch,
  // where every foot is, the nearest dense sample (the crotch carries no decoration).
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < m.tubes.size(); ++k)
  {
    const detail::LimbSurface& surface = m.surface(k);
    const Eigen::Vector2d st = surface.refineFoot(q, surface.cylindricalCoordinates(q), false);
    const Eigen::Vector3d x = surface.point(st.x(), st.y(), false);
    if (!m.insideOther(k, x, false))
      best = std::min(best, (x - q).norm());
  }
  std::call_once(m.dense_once, [&m] { m.buildDenseSample(); });
  float distance = 0.f;
  const int index = m.nearestDense(q, distance);
  if (index >= 0)
  {
    const TubeFoot& foot = m.dense_feet[index];
    if (m.surface(foot.tube).value(foot.st.x(), foot.st.y()).height == 0.)
      best = std::min(best, static_cast<double>(std::sqrt(distance)));
  }
  return best * scale;
}

double
SyntheticLimb::labellingFloor(const pcl::PointCloud<pcl::PointXYZL>& cloud) const
{
  long long N = 0, undetected = 0, overdetected = 0;
  const double scale = unitScale();
  const long size = static_cast<long>(cloud.size());
  std::call_once(model_->dense_once, [this] { model_->buildDenseSample(); });
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : N, undetected, overdetected)
  for (long n = 0; n < size; ++n)
  {
    const Eigen::Vector3d q = cloud[n].getVector3fMap().cast<double>() / scale;
    if (!q.allFinite())
      continue;
    const TubeFoot foot = model_->nearestFoot(q);
    const bool predicted = model_->surface(foot.tube).value(foot.st.x(), foot.st.y()).label != 0;
    const bool truth = cloud[n].label != 0;
    N += truth ? 1 : 0;
    undetected += (truth && !predicted) ? 1 : 0;
    overdetected += (!truth && predicted) ? 1 : 0;
  }
  if (N == 0)
    return undetected + overdetected == 0 ? 0. : std::numeric_limits<double>::infinity();
  return static_cast<double>(undetected + overdetected) / static_cast<double>(N);
}

double
SyntheticLimb::labelArea(std::uint32_t k) const
{
  std::call_once(model_->area_once, [this] { model_->integrateAreas(); });
  if (k >= model_->label_areas.size())
    return 0.;
  return model_->label_areas[k] * unitScale() * unitScale();
}

double
SyntheticLimb::totalArea() const
{
  std::call_once(model_->area_once, [this] { model_->integrateAreas(); });
  return model_->total_area * unitScale() * unitScale();
}

// ---------------------------------------------------------------------------------------------
namespace
{
/** \brief A plain band at \a position (a fraction of the length) of full width \a width, height \a
 *  height and bevels \a bevel (radius units). */
BandDecoration
plainBand(double position, double width, double height, double bevel)
{
  BandDecoration band;
  band.position = position;
  band.width = width;
  band.height = height;
  band.bevel = bevel;
  return band;
}

/** \brief A cord of full width \a width and height \a height (radius units) along \a path. */
StrandDecoration
cord(double width, double height, std::vector<Eigen::Vector2d> path)
{
  StrandDecoration strand;
  strand.width = width;
  strand.height = height;
  strand.paths.push_back(std::move(path));
  return strand;
}

/** \brief The "fork" preset on the common scan \a p: a Y for the junction's ground truth. An 8 R
 *  limb, slightly bent, with a branch of radius 0.7 R and 5 R (from the main axis) leaving at
 *  45 degrees on the outside of the bend, 3.2 R from the start (the junction spans about 3.2 to
 *  5.2 R along the main axis, the branch's surface emerges 0.7 to 2.1 R from the main axis). A
 *  band near the main limb's far end, a helical cord round the stem ending 0.4 R below the
 *  junction; on the branch a bead row 0.7 R beyond the crotch and a band near its end. */
SyntheticLimbParameters
forkPreset(SyntheticLimbParameters p)
{
  p.length = 8.;
  p.radius_profile = {1.05, 1.0, 0.95};
  p.bend = 0.15;
  p.bands.push_back(plainBand(0.85, 0.7, 0.13, 0.12));
  std::vector<Eigen::Vector2d> helix;
  for (int i = 0; i <= 12; ++i)
    helix.emplace_back(0.2 + 0.15 * i / 12., 0.5 * kPi + kTwoPi * i / 12.);
  p.strands.push_back(cord(0.22, 0.12, helix));

  BranchParameters branch;
  branch.position = 0.4;
  branch.angle = 0.25 * kPi;
  branch.azimuth = kPi;
  branch.length = 5.;
  branch.radius_profile = {0.7};
  BeadRowDecoration beads;
  beads.path = {{0.56, 0.}, {0.56, kTwoPi}};
  beads.count = 10;
  beads.bead_radius = 0.15;
  beads.height = 0.11;
  branch.bead_rows.push_back(beads);
  branch.bands.push_back(plainBand(0.8, 0.6, 0.1, 0.1));
  p.branches.push_back(branch);
  return p;
}

/** \brief The "arm" preset on the common scan \a p: a bent upper arm tapering from the shoulder
 *  (s = 0) to the elbow, with an ornamented bracelet in the middle and a cord around the shoulder
 *  end with two hanging branches. */
SyntheticLimbParameters
armPreset(SyntheticLimbParameters p)
{
  p.length = 8.;
  p.radius_profile = {1.15, 1.08, 1.02, 0.97, 0.92, 0.88};
  p.bend = 0.5;
  p.ellipse_ratio = 0.92;
  BandDecoration bracelet = plainBand(0.58, 0.8, 0.15, 0.12);
  bracelet.ornament_amplitude = 0.3;
  bracelet.ornament_count = 10;
  p.bands.push_back(bracelet);
  std::vector<Eigen::Vector2d> loop;
  for (int i = 0; i <= 16; ++i)
  {
    const double t = kTwoPi * i / 16.;
    loop.emplace_back(0.17 + 0.025 * std::sin(t), t);
  }
  StrandDecoration hanging = cord(0.22, 0.12, loop);
  const double a = 0.9 * kPi, b = 1.3 * kPi;
  hanging.paths.push_back({{0.17 + 0.025 * std::sin(a), a}, {0.25, a + 0.12}, {0.32, a + 0.05}});
  hanging.paths.push_back({{0.17 + 0.025 * std::sin(b), b}, {0.24, b - 0.1}, {0.29, b - 0.25}});
  p.strands.push_back(hanging);
  p.stray_fraction = 0.002;
  return p;
}

/** \brief The "thin_bands" preset on the common scan \a p: three thin, low bands. */
SyntheticLimbParameters
thinBandsPreset(SyntheticLimbParameters p)
{
  p.length = 8.;
  p.radius_profile = {1.05, 1.0, 0.94};
  p.bend = 0.2;
  for (double position : {0.3, 0.5, 0.7})
  {
    const bool middle = position == 0.5;
    p.bands.push_back(plainBand(position, middle ? 0.22 : 0.3, middle ? 0.05 : 0.07, middle ? 0.05 : 0.06));
  }
  return p;
}

/** \brief The "beads" preset on the common scan \a p: a ring of 14 beads. */
SyntheticLimbParameters
beadsPreset(SyntheticLimbParameters p)
{
  p.length = 7.;
  p.radius_profile = {1.05, 1.0, 0.95};
  p.bend = 0.25;
  BeadRowDecoration row;
  row.path = {{0.5, 0.}, {0.5, kTwoPi}};
  row.count = 14;
  row.bead_radius = 0.18;
  row.height = 0.13;
  p.bead_rows.push_back(row);
  return p;
}

/** \brief The "elliptic" preset on the common scan \a p: an elliptic forearm scanned unevenly
 *  (fewer points on the side theta = pi, a second pass over a quarter of the surface, two holes),
 *  a band with an opening and a diagonal cord. */
SyntheticLimbParameters
ellipticPreset(SyntheticLimbParameters p)
{
  p.length = 8.;
  p.radius_profile = {1.0, 1.06, 0.96};
  p.bend = 0.3;
  p.ellipse_ratio = 0.75;
  BandDecoration band = plainBand(0.35, 0.6, 0.12, 0.1);
  band.gap = 0.8;
  band.gap_center = 0.5 * kPi;
  p.bands.push_back(band);
  p.strands.push_back(cord(0.2, 0.1, {{0.55, 1.0}, {0.7, 1.3}, {0.85, 1.7}}));
  p.density_variation = 0.6;
  p.overlap_fraction = 0.25;
  p.overlap_offset = 0.005;
  p.holes = {{0.72, 4.0, 0.3}, {0.18, 2.6, 0.25}};
  p.stray_fraction = 0.001;
  return p;
}

/** \brief The "plain" preset on the common scan \a p: a bent tube, no decoration. */
SyntheticLimbParameters
plainPreset(SyntheticLimbParameters p)
{
  p.length = 8.;
  p.radius_profile = {1.05, 1.0, 0.95};
  p.bend = 0.3;
  return p;
}

/** \brief The presets by name, in the order presetNames() lists them. */
struct Preset
{
  const char* name;
  SyntheticLimbParameters (*make)(SyntheticLimbParameters);
};
constexpr Preset kPresets[] = {{"arm", armPreset},           {"thin_bands", thinBandsPreset}, {"beads", beadsPreset},
                               {"elliptic", ellipticPreset}, {"plain", plainPreset},          {"fork", forkPreset}};
}  // namespace

std::vector<std::string>
SyntheticLimbParameters::presetNames()
{
  std::vector<std::string> names;
  for (const Preset& preset : kPresets)
    names.emplace_back(preset.name);
  return names;
}

SyntheticLimbParameters
SyntheticLimbParameters::preset(const std::string& name)
{
  SyntheticLimbParameters p;
  p.point_count = 90000;
  p.noise = 0.01;
  for (const Preset& preset : kPresets)
    if (name == preset.name)
      return preset.make(p);
  throw std::invalid_argument("SyntheticLimbParameters::preset: unknown preset '" + name + "'");
}
}  // namespace pcl_decoration
