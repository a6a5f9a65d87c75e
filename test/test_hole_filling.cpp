/**
 * \file test_hole_filling.cpp
 * \brief Hole filling on the base surface (BaseSurfaceHoleFilling) and the solid of each
 *        decoration part (DecorationSolid, polygon_mesh_checks.h), asserted against the generator's
 *        true background surface and its decorations (issue 7):
 *        - generated points within 1 % of the radius (RMS) of the true background;
 *        - the completed background's density over each removed decoration within 25 % of the
 *          surrounding background's (per 45-degree sector);
 *        - no uncovered hole wider than two point spacings: every spot of the scanned area of the
 *          true surface lies within one local spacing g = 1 / sqrt(density) of a point;
 *        - every part's solid mesh closed (watertight, manifold, oriented) and its volume within
 *          15 % of the true decoration volume (integrated from the generator's surfaces);
 *        - bad input: a one-line error and empty output; the same points for any thread count;
 *        - the tool's --filled and --parts.
 */

#include "test_support.h"

#include <pcl_decoration/base_surface_hole_filling.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/decoration_solid.h>
#include <pcl_decoration/polygon_mesh_checks.h>
#include <pcl_decoration/synthetic_limb.h>

#include <pcl/PolygonMesh.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/Geometry>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <limits>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace
{
using pcl_decoration::BSplineSurface;
using pcl_decoration::SyntheticLimb;
using pcl_decoration::SyntheticLimbParameters;

constexpr double kTwoPi = 2. * M_PI;

/** \brief A generated limb, segmented by the default pipeline, its background filled. */
struct Scene
{
  std::unique_ptr<SyntheticLimb> limb;
  pcl::PointCloud<pcl::PointXYZL> labelled;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  std::vector<pcl::PointIndices> parts;
  BSplineSurface::ConstPtr base;
  pcl::IndicesPtr background{new pcl::Indices};
  pcl::PointCloud<pcl::PointNormal> generated;
  double fill_spacing = 0.;
  BSplineSurface truth;  ///< the true centreline's chart: (s, theta) of the generator
  double radius = 1.;    ///< mean radius R
  double length = 1.;
};

Scene
makeScene(const SyntheticLimbParameters& parameters)
{
  Scene scene;
  scene.limb = std::make_unique<SyntheticLimb>(parameters);
  scene.limb->generate(scene.labelled);
  pcl::copyPointCloud(scene.labelled, *scene.cloud);
  scene.radius = scene.limb->meanRadius();
  scene.length = scene.limb->centrelineLength();
  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(scene.cloud);
  pipeline.segment(scene.parts);
  scene.base = pipeline.getBaseSurface();
  scene.background = pipeline.getBackground();
  if (scene.base)
  {
    pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;
    filling.setInputCloud(scene.cloud);
    filling.setIndices(scene.background);
    filling.setBaseSurface(scene.base);
    filling.fill(scene.generated);
    scene.fill_spacing = filling.getMeanSpacing();
  }
  pcl::PointCloud<pcl_decoration::AxisPoint> axis;
  scene.limb->centreline(axis, scene.radius / 20.);
  scene.truth.setAxis(axis);
  return scene;
}

/** \brief (s, theta) of \a p in the generator's chart. */
Eigen::Vector2d
trueChart(const Scene& scene, const Eigen::Vector3d& p)
{
  return scene.truth.project(p).head<2>();
}

/** \brief Cells of the generator's chart (0.05 R along, 128 around) with their truth. */
struct TruthGrid
{
  double ds = 1., dtheta = 1.;
  long rows = 0, cols = 128;
  std::vector<std::uint32_t> label;
  std::vector<char> raised;  ///< any decoration height at the centre
  std::vector<char> usable;  ///< away from the crop ends and the scan's holes
  std::vector<double> area;

  long
  cell(const Eigen::Vector2d& c) const
  {
    const long i = static_cast<long>(std::floor(c(0) / ds));
    if (!(i >= 0 && i < rows))
      return -1;
    long j = static_cast<long>(std::floor(c(1) / dtheta));
    return i * cols + ((j % cols) + cols) % cols;
  }
};

TruthGrid
truthGrid(const Scene& scene)
{
  TruthGrid g;
  const SyntheticLimb& limb = *scene.limb;
  const double R = scene.radius;
  g.ds = 0.05 * R;
  g.rows = static_cast<long>(std::floor(scene.length / g.ds));
  g.dtheta = kTwoPi / static_cast<double>(g.cols);
  const long n = g.rows * g.cols;
  g.label.resize(n);
  g.raised.resize(n);
  g.usable.resize(n);
  g.area.resize(n);
  for (long i = 0; i < g.rows; ++i)
    for (long j = 0; j < g.cols; ++j)
    {
      const long c = i * g.cols + j;
      const double s = (i + 0.5) * g.ds, t = (j + 0.5) * g.dtheta;
      g.label[c] = limb.labelAt(s, t);
      g.raised[c] = limb.decorationHeight(s, t) > 1e-9 * R;
      const Eigen::Vector3d ps = limb.backgroundPoint(s + 0.5 * g.ds, t) - limb.backgroundPoint(s - 0.5 * g.ds, t);
      const Eigen::Vector3d pt =
          limb.backgroundPoint(s, t + 0.5 * g.dtheta) - limb.backgroundPoint(s, t - 0.5 * g.dtheta);
      g.area[c] = ps.cross(pt).norm();
      bool usable = s > 0.25 * R && s < scene.length - 0.25 * R;
      for (const auto& hole : limb.getParameters().holes)
      {
        double dt = t - hole.angle;
        dt -= kTwoPi * std::round(dt / kTwoPi);
        usable = usable && std::hypot(s - hole.position * scene.length, dt * R) > (hole.radius + 0.15) * R;
      }
      g.usable[c] = usable;
    }
  return g;
}

/** \brief Chebyshev cell distance (periodic around) from the cells of \a seed, up to \a limit. */
std::vector<int>
cellDistance(const TruthGrid& g, const std::vector<char>& seed, int limit)
{
  std::vector<int> d(seed.size(), limit + 1);
  std::deque<long> queue;
  for (long c = 0; c < static_cast<long>(seed.size()); ++c)
    if (seed[c])
    {
      d[c] = 0;
      queue.push_back(c);
    }
  while (!queue.empty())
  {
    const long c = queue.front();
    queue.pop_front();
    if (d[c] >= limit)
      continue;
    const long i = c / g.cols, j = c % g.cols;
    for (long a = i - 1; a <= i + 1; ++a)
      for (long b = j - 1; b <= j + 1; ++b)
      {
        if (a < 0 || a >= g.rows)
          continue;
        const long e = a * g.cols + ((b % g.cols) + g.cols) % g.cols;
        if (d[e] > d[c] + 1)
        {
          d[e] = d[c] + 1;
          queue.push_back(e);
        }
      }
  }
  return d;
}

/** \brief The background points' and the generated points' counts per truth cell. */
void
countPoints(const Scene& scene, const TruthGrid& g, std::vector<double>& background, std::vector<double>& generated)
{
  background.assign(g.label.size(), 0.);
  generated.assign(g.label.size(), 0.);
  for (const auto k : *scene.background)
  {
    const long c = g.cell(trueChart(scene, (*scene.cloud)[k].getVector3fMap().cast<double>()));
    if (c >= 0)
      ++background[c];
  }
  for (const auto& p : scene.generated)
  {
    const long c = g.cell(trueChart(scene, p.getVector3fMap().cast<double>()));
    if (c >= 0)
      ++generated[c];
  }
}

/** \brief The worst ratio |density over a removed decoration / density around it - 1| over the
 *  true decorations and 45-degree sectors with at least 0.08 R^2 of each; counts the comparisons. */
double
worstDensityRatio(const Scene& scene, const TruthGrid& g, int& compared)
{
  std::vector<double> bg, gen;
  countPoints(scene, g, bg, gen);
  const double min_area = 0.08 * scene.radius * scene.radius;
  double worst = 0.;
  compared = 0;
  for (std::uint32_t k = 1; k <= scene.limb->partCount(); ++k)
  {
    std::vector<char> part(g.label.size());
    for (std::size_t c = 0; c < part.size(); ++c)
      part[c] = g.label[c] == k;
    const std::vector<int> d = cellDistance(g, part, 8);
    for (int sector = 0; sector < 8; ++sector)
    {
      double in_count = 0., in_generated = 0., in_area = 0., out_count = 0., out_area = 0.;
      for (std::size_t c = 0; c < part.size(); ++c)
      {
        if (!g.usable[c] || static_cast<int>(static_cast<long>(c) % g.cols * 8 / g.cols) != sector)
          continue;
        if (part[c])
        {
          in_count += bg[c] + gen[c];
          in_generated += gen[c];
          in_area += g.area[c];
        }
        else if (d[c] >= 3 && d[c] <= 8 && !g.raised[c] && g.label[c] == 0)
        {
          out_count += bg[c];
          out_area += g.area[c];
        }
      }
      if (in_area < min_area || out_area < min_area)
        continue;
      const double ratio = (in_count / in_area) / (out_count / out_area);
      const double R2 = scene.radius * scene.radius;
      std::printf(
          "  part %u sector %d: density ratio %.3f (%.0f points, %.0f generated, over %.3f R^2; around %.0f per R^2)\n",
          k, sector, ratio, in_count, in_generated, in_area / R2, out_count / out_area * R2);
      worst = std::max(worst, std::abs(ratio - 1.));
      ++compared;
    }
  }
  return worst;
}

/** \brief How far the spots of the true background surface (a grid of 0.01 R, away from the crop
 *  ends by 0.25 R) lie from the nearest point, both on the true background surface, in local
 *  spacings g = 1 / sqrt(density of the undecorated background around: +-0.6 R along the limb,
 *  +-0.1 rad around it, where the generator's density varies: one-sided drop, second pass).
 *  \a in_holes: the worst spot after filling among those farther than 2 g from every background
 *  point before (the removed decoration and the scan's holes); \a natural: the worst before
 *  filling among the others (the scan's own sampling); \a overall: the worst after filling; and
 *  \a before: the worst before filling. */
struct Coverage
{
  double in_holes = 0., natural = 0., overall = 0., before = 0.;
};

Coverage
coverage(const Scene& scene, const TruthGrid& g)
{
  const SyntheticLimb& limb = *scene.limb;
  const auto mappedCloud = [&](bool with_generated) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr mapped(new pcl::PointCloud<pcl::PointXYZ>);
    const auto add = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector2d c = trueChart(scene, p);
      pcl::PointXYZ q;
      q.getVector3fMap() = limb.backgroundPoint(c(0), c(1)).cast<float>();
      mapped->push_back(q);
    };
    for (const auto k : *scene.background)
      add((*scene.cloud)[k].getVector3fMap().cast<double>());
    if (with_generated)
      for (const auto& p : scene.generated)
        add(p.getVector3fMap().cast<double>());
    return mapped;
  };
  pcl::KdTreeFLANN<pcl::PointXYZ> before_tree, after_tree;
  before_tree.setInputCloud(mappedCloud(false));
  after_tree.setInputCloud(mappedCloud(true));
  // Local spacing per truth cell from the undecorated background around it.
  std::vector<double> bg, gen;
  countPoints(scene, g, bg, gen);
  // (Not next to a decoration: its flank's points crowd the chart there.)
  const std::vector<int> near_decoration = cellDistance(g, g.raised, 2);
  std::vector<double> spacing(g.label.size(), 0.);
  for (long i = 0; i < g.rows; ++i)
    for (long j = 0; j < g.cols; ++j)
    {
      double count = 0., area = 0.;
      for (long a = std::max(0L, i - 12); a <= std::min(g.rows - 1, i + 12); ++a)
        for (long b = j - 2; b <= j + 2; ++b)
        {
          const long c = a * g.cols + ((b % g.cols) + g.cols) % g.cols;
          if (g.usable[c] && near_decoration[c] > 2)
          {
            count += bg[c];
            area += g.area[c];
          }
        }
      spacing[i * g.cols + j] = count > 0. ? std::sqrt(area / count) : std::numeric_limits<double>::infinity();
    }
  const double step = 0.01 * scene.radius;
  const long around = static_cast<long>(std::ceil(kTwoPi * scene.radius / step));
  Coverage result;
  pcl::Indices index(1);
  std::vector<float> sqr(1);
  for (double s = 0.25 * scene.radius; s < scene.length - 0.25 * scene.radius; s += step)
    for (long j = 0; j < around; ++j)
    {
      const double t = kTwoPi * (j + 0.5) / around;
      const long c = g.cell(Eigen::Vector2d(s, t));
      if (c < 0)
        continue;
      pcl::PointXYZ x;
      x.getVector3fMap() = limb.backgroundPoint(s, t).cast<float>();
      before_tree.nearestKSearch(x, 1, index, sqr);
      const double before = std::sqrt(sqr[0]) / spacing[c];
      after_tree.nearestKSearch(x, 1, index, sqr);
      const double after = std::sqrt(sqr[0]) / spacing[c];
      result.before = std::max(result.before, before);
      result.overall = std::max(result.overall, after);
      if (before > 2.)
        result.in_holes = std::max(result.in_holes, after);
      else
        result.natural = std::max(result.natural, before);
    }
  return result;
}

/** \brief Volume between the true decorated and background surfaces of decoration \a k alone
 *  (the others removed from the parameters): the triple products of both sheets over a fine chart
 *  grid of the decoration's stretch along the limb, where they share their boundary. */
double
trueDecorationVolume(const SyntheticLimbParameters& parameters, std::uint32_t k)
{
  SyntheticLimbParameters alone = parameters;
  alone.bands.clear();
  alone.strands.clear();
  alone.bead_rows.clear();
  std::size_t index = k - 1;
  if (index < parameters.bands.size())
    alone.bands.push_back(parameters.bands[index]);
  else if ((index -= parameters.bands.size()) < parameters.strands.size())
    alone.strands.push_back(parameters.strands[index]);
  else
    alone.bead_rows.push_back(parameters.bead_rows[index - parameters.strands.size()]);
  const SyntheticLimb limb(alone);
  const double R = limb.meanRadius(), length = limb.centrelineLength();
  // The decoration's stretch along s.
  double s_lo = length, s_hi = 0.;
  for (double s = 0.; s <= length; s += 0.01 * R)
    for (int j = 0; j < 360; ++j)
      if (limb.decorationHeight(s, kTwoPi * j / 360.) > 0.)
      {
        s_lo = std::min(s_lo, s);
        s_hi = std::max(s_hi, s);
      }
  s_lo = std::max(0., s_lo - 0.05 * R);
  s_hi = std::min(length, s_hi + 0.05 * R);
  const long rows = static_cast<long>(std::ceil((s_hi - s_lo) / (0.004 * R))), cols = 1440;
  const Eigen::Vector3d origin = limb.backgroundPoint(0.5 * (s_lo + s_hi), 0.);
  std::vector<Eigen::Vector3d> top((rows + 1) * cols), bottom((rows + 1) * cols);
  for (long i = 0; i <= rows; ++i)
    for (long j = 0; j < cols; ++j)
    {
      const double s = s_lo + (s_hi - s_lo) * i / rows, t = kTwoPi * j / cols;
      top[i * cols + j] = limb.surfacePoint(s, t) - origin;
      bottom[i * cols + j] = limb.backgroundPoint(s, t) - origin;
    }
  double volume = 0.;
  for (long i = 0; i < rows; ++i)
    for (long j = 0; j < cols; ++j)
    {
      const long a = i * cols + j, b = (i + 1) * cols + j, c = (i + 1) * cols + (j + 1) % cols,
                 d = i * cols + (j + 1) % cols;
      for (const auto* sheet : {&top, &bottom})
      {
        const auto& p = *sheet;
        const double v = p[a].dot(p[b].cross(p[c])) + p[a].dot(p[c].cross(p[d]));
        volume += sheet == &top ? v : -v;
      }
    }
  return std::abs(volume) / 6.;
}

/** \brief The true decoration label most of \a part's points carry. */
std::uint32_t
majorityLabel(const Scene& scene, const pcl::PointIndices& part)
{
  std::map<std::uint32_t, std::size_t> votes;
  for (const auto k : part.indices)
    ++votes[scene.labelled[k].label];
  return std::max_element(votes.begin(), votes.end(), [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
}

/** \brief Asserts every number of issue 7 on \a parameters. */
void
checkCase(const std::string& name, const SyntheticLimbParameters& parameters)
{
  SCOPED_TRACE(name);
  const Scene scene = makeScene(parameters);
  ASSERT_TRUE(scene.base);
  ASSERT_FALSE(scene.generated.empty());
  const double R = scene.radius;

  // The true chart is the generator's: a background point projects back to its (s, theta).
  for (const double s : {0.2, 0.5, 0.8})
    for (const double t : {0.3, 2.0, 5.0})
    {
      const Eigen::Vector2d c = trueChart(scene, scene.limb->backgroundPoint(s * scene.length, t));
      ASSERT_NEAR(c(0), s * scene.length, 1e-3 * R);
      ASSERT_NEAR(c(1), t, 1e-3);
    }

  // 1. Generated points on the true background: RMS within 1 % of the radius.
  double sum = 0.;
  for (const auto& p : scene.generated)
  {
    const double d = scene.limb->distanceToBackground(p.getVector3fMap().cast<double>());
    sum += d * d;
    ASSERT_NEAR(p.getNormalVector3fMap().norm(), 1.f, 1e-4f);
  }
  const double rms = std::sqrt(sum / static_cast<double>(scene.generated.size()));
  std::printf("%s: %zu background points, %zu generated, RMS to the true background %.4f R\n", name.c_str(),
              scene.background->size(), scene.generated.size(), rms / R);
  EXPECT_LT(rms, 0.01 * R);

  // 2. Density over each removed decoration within 25 % of the background around it.
  const TruthGrid grid = truthGrid(scene);
  int compared = 0;
  const double worst_density = worstDensityRatio(scene, grid, compared);
  std::printf("%s: worst density deviation %.3f over %d decoration sectors\n", name.c_str(), worst_density, compared);
  EXPECT_GT(compared, 0);
  EXPECT_LE(worst_density, 0.25);

  // 3. No uncovered hole wider than two spacings where the holes were (the removed decoration and
  //    the scan's holes); elsewhere only the small gaps of the scan's own sampling.
  const Coverage cover = coverage(scene, grid);
  std::printf("%s: farthest spot from a point, in local spacings: before filling %.2f; after: in the holes %.2f, "
              "overall %.2f (the scan's own sampling: %.2f)\n",
              name.c_str(), cover.before, cover.in_holes, cover.overall, cover.natural);
  EXPECT_GT(cover.before, 2.);
  EXPECT_LE(cover.in_holes, 1.);
  EXPECT_LE(cover.overall, 1.5);  // the small gaps of the scan's random sampling (min_hole_size)

  // 4. Each part's solid: closed, and its volume within 15 % of the true decoration's.
  ASSERT_FALSE(scene.parts.empty());
  for (std::size_t p = 0; p < scene.parts.size(); ++p)
  {
    const std::uint32_t k = majorityLabel(scene, scene.parts[p]);
    pcl_decoration::DecorationSolid<pcl::PointXYZ> solid;
    solid.setInputCloud(scene.cloud);
    solid.setIndices(pcl::IndicesPtr(new pcl::Indices(scene.parts[p].indices)));
    solid.setSurroundingIndices(scene.background);
    solid.setBaseSurface(scene.base);
    pcl::PointCloud<pcl::PointNormal> points;
    pcl::PolygonMesh mesh;
    solid.compute(points, mesh);
    const pcl_decoration::MeshTopology topology = pcl_decoration::checkClosedSurface(mesh);
    EXPECT_TRUE(topology.closed()) << topology.summary();
    EXPECT_GT(points.size(), scene.parts[p].indices.size());
    const double volume = pcl_decoration::meshVolume(mesh);
    if (k == 0)
    {
      ADD_FAILURE() << "part " << p + 1 << " is mostly background";
      continue;
    }
    const double truth = trueDecorationVolume(parameters, k);
    std::printf("%s: part %zu (true decoration %u, %zu points): %s; volume %.4f R^3, true %.4f R^3, error %+.1f %%\n",
                name.c_str(), p + 1, k, scene.parts[p].indices.size(), topology.summary().c_str(), volume / (R * R * R),
                truth / (R * R * R), 100. * (volume / truth - 1.));
    EXPECT_NEAR(volume / truth, 1., 0.15);
  }
}
}  // namespace

TEST(HoleFilling, ArmMeetsTheTargets)
{
  checkCase("arm", SyntheticLimbParameters::preset("arm"));
}

TEST(HoleFilling, EllipticUnevenScanWithHolesMeetsTheTargets)
{
  checkCase("elliptic", SyntheticLimbParameters::preset("elliptic"));
}

TEST(HoleFilling, ArmInMillimetresOtherSeedMeetsTheTargets)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  p.units = "mm";
  p.seed = 17;
  checkCase("arm mm seed 17", p);
}

TEST(HoleFilling, ThinBandsMeetTheTargets)
{
  checkCase("thin_bands", SyntheticLimbParameters::preset("thin_bands"));
}

TEST(HoleFilling, SameOutputForAnyThreadCount)
{
#ifdef _OPENMP
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("elliptic");
  p.point_count = 30000;
  const Scene scene = makeScene(p);
  ASSERT_TRUE(scene.base);
  std::vector<pcl::PointCloud<pcl::PointNormal>> runs;
  for (const int threads : {1, 2, 4})
  {
    omp_set_num_threads(threads);
    pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;
    filling.setInputCloud(scene.cloud);
    filling.setIndices(scene.background);
    filling.setBaseSurface(scene.base);
    runs.emplace_back();
    filling.fill(runs.back());
  }
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_FALSE(runs[0].empty());
  for (std::size_t r = 1; r < runs.size(); ++r)
  {
    ASSERT_EQ(runs[r].size(), runs[0].size());
    for (std::size_t k = 0; k < runs[0].size(); ++k)
      ASSERT_EQ(runs[r][k].getVector3fMap(), runs[0][k].getVector3fMap()) << k;
  }
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(HoleFilling, TheLimbChartGivesThePointsOfTheProjection)
{
  // The pipeline's hole filling reads the limb chart's single-precision coordinates; a hole
  // filling given none projects every point around the surface's axis in double precision. The
  // same cells, so the same points, each within a few float rounding steps of the other's.
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("elliptic");
  p.point_count = 30000;
  const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::PointCloud<pcl::PointXYZL> labelled;
  SyntheticLimb(p).generate(labelled);
  pcl::copyPointCloud(labelled, *cloud);
  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(cloud);
  std::vector<pcl::PointIndices> parts;
  pipeline.segment(parts);
  ASSERT_EQ(pipeline.getLimbs().size(), 1u);
  ASSERT_TRUE(pipeline.getLimbs().front().chart);
  pcl::PointCloud<pcl::PointNormal> charted, projected;
  pipeline.fillHoles(charted);
  ASSERT_TRUE(pipeline.getErrorMessage().empty()) << pipeline.getErrorMessage();
  pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;
  filling.setInputCloud(cloud);
  filling.setIndices(pipeline.getBackground());
  filling.setBaseSurface(pipeline.getBaseSurface());
  filling.fill(projected);
  ASSERT_FALSE(projected.empty());
  ASSERT_EQ(charted.size(), projected.size());
  const double tolerance = 1e-5 * pipeline.getBaseSurface()->getRadius();
  for (std::size_t k = 0; k < charted.size(); ++k)
    ASSERT_LT((charted[k].getVector3fMap() - projected[k].getVector3fMap()).norm(), tolerance) << k;
}

TEST(HoleFilling, FillsAScanHoleOfAPlainTube)
{
  // No decoration, one hole: every point is background; only the hole gets points, at the density.
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("plain");
  p.point_count = 40000;
  p.holes = {{0.5, 1.0, 0.4}};
  const SyntheticLimb limb(p);
  pcl::PointCloud<pcl::PointXYZL> labelled;
  limb.generate(labelled);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(labelled, *cloud);
  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(cloud);
  std::vector<pcl::PointIndices> parts;
  pipeline.segment(parts);
  ASSERT_TRUE(pipeline.getBaseSurface());
  pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;
  filling.setInputCloud(cloud);  // no indices: all points are background
  filling.setBaseSurface(pipeline.getBaseSurface());
  pcl::PointCloud<pcl::PointNormal> generated;
  filling.fill(generated);
  const double R = limb.meanRadius(), L = limb.centrelineLength();
  const double hole_area = M_PI * 0.4 * 0.4 * R * R;
  const double density = static_cast<double>(cloud->size()) / (limb.totalArea() - hole_area);
  std::size_t inside = 0;
  pcl::PointCloud<pcl_decoration::AxisPoint> axis;
  limb.centreline(axis, R / 20.);
  BSplineSurface chart;
  chart.setAxis(axis);
  for (const auto& q : generated)
  {
    const Eigen::Vector3d c = chart.project(q.getVector3fMap().cast<double>());
    double dt = c(1) - 1.0;
    dt -= kTwoPi * std::round(dt / kTwoPi);
    inside += std::hypot(c(0) - 0.5 * L, dt * R) < 0.4 * R;
  }
  const double expected = density * hole_area;
  std::printf("plain tube, hole of radius 0.4 R: %zu generated, %zu inside the hole (expected %.0f)\n",
              generated.size(), inside, expected);
  EXPECT_NEAR(static_cast<double>(inside) / expected, 1., 0.25);
  // Elsewhere only the larger gaps of the scan's random sampling (min_hole_size) get points: about
  // 5 % of the cloud, measured.
  EXPECT_LT(static_cast<double>(generated.size() - inside), 0.07 * static_cast<double>(cloud->size()));
}

TEST(HoleFilling, BadInputGivesAnErrorAndNoPoints)
{
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("plain");
  p.point_count = 20000;
  const Scene scene = makeScene(p);
  ASSERT_TRUE(scene.base);
  pcl::PointCloud<pcl::PointNormal> out;
  const pcl::PointNormal stale{};
  const auto run = [&](pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ>& filling) {
    out.assign(3, stale);
    filling.fill(out);
    EXPECT_TRUE(out.empty());
    EXPECT_FALSE(filling.getErrorMessage().empty());
    EXPECT_EQ(filling.getErrorMessage().find('\n'), std::string::npos);
  };
  {
    pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;  // nothing set
    run(filling);
  }
  {
    pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;  // no surface
    filling.setInputCloud(scene.cloud);
    run(filling);
    filling.setBaseSurface(BSplineSurface::ConstPtr(new BSplineSurface));  // an empty surface
    run(filling);
  }
  {
    pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;  // an empty cloud
    filling.setInputCloud(pcl::PointCloud<pcl::PointXYZ>::Ptr(new pcl::PointCloud<pcl::PointXYZ>));
    filling.setBaseSurface(scene.base);
    run(filling);
  }
  {
    pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;  // no background point
    filling.setInputCloud(scene.cloud);
    filling.setIndices(pcl::IndicesPtr(new pcl::Indices));
    filling.setBaseSurface(scene.base);
    run(filling);
    filling.setIndices(scene.background);
    pcl_decoration::HoleFillingParameters bad;
    bad.hole_radius = 0.;
    filling.setParameters(bad);
    run(filling);
    bad.hole_radius = 1.;
    bad.cell_size = -1.;
    filling.setParameters(bad);
    run(filling);
  }
  {
    // Non-finite points are skipped, not fatal.
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>(*scene.cloud));
    for (std::size_t k = 0; k < cloud->size(); k += 97)
      (*cloud)[k].x = std::numeric_limits<float>::quiet_NaN();
    pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;
    filling.setInputCloud(cloud);
    filling.setBaseSurface(scene.base);
    filling.fill(out);
    EXPECT_TRUE(filling.getErrorMessage().empty());
    for (const auto& q : out)
      EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.normal_x));
  }
  // The solid: no surface, no part points, a bad parameter.
  pcl::PolygonMesh mesh;
  const auto solid_run = [&](pcl_decoration::DecorationSolid<pcl::PointXYZ>& solid) {
    out.assign(3, stale);
    mesh.polygons.resize(2);
    solid.compute(out, mesh);
    EXPECT_TRUE(out.empty());
    EXPECT_TRUE(mesh.polygons.empty());
    EXPECT_FALSE(solid.getErrorMessage().empty());
  };
  {
    pcl_decoration::DecorationSolid<pcl::PointXYZ> solid;
    solid_run(solid);
    solid.setInputCloud(scene.cloud);
    solid.setIndices(pcl::IndicesPtr(new pcl::Indices{0, 1, 2, 3}));
    solid_run(solid);  // no surface
    solid.setBaseSurface(scene.base);
    solid.setIndices(pcl::IndicesPtr(new pcl::Indices));
    solid_run(solid);  // no part point
    solid.setIndices(pcl::IndicesPtr(new pcl::Indices{0, 1}));
    solid_run(solid);  // too few
    solid.setIndices(pcl::IndicesPtr(new pcl::Indices{0, 1, 2, 3, 4, 5}));
    pcl_decoration::DecorationSolidParameters bad;
    bad.rim_cells = -1;
    solid.setParameters(bad);
    solid_run(solid);
  }
}

namespace
{
/** \brief A mesh of \a points and triangles. */
pcl::PolygonMesh
makeMesh(const std::vector<Eigen::Vector3f>& points, const std::vector<std::vector<int>>& triangles)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const auto& p : points)
    cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2(cloud, mesh.cloud);
  for (const auto& t : triangles)
  {
    pcl::Vertices v;
    v.vertices.assign(t.begin(), t.end());
    mesh.polygons.push_back(v);
  }
  return mesh;
}

/** \brief The unit cube from (x0, 0, 0), outward triangles. */
std::vector<std::vector<int>>
cubeTriangles(int offset)
{
  std::vector<std::vector<int>> t = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                     {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  for (auto& f : t)
    for (auto& v : f)
      v += offset;
  return t;
}

std::vector<Eigen::Vector3f>
cubePoints(float x0)
{
  return {{x0, 0, 0}, {x0 + 1, 0, 0}, {x0 + 1, 1, 0}, {x0, 1, 0},
          {x0, 0, 1}, {x0 + 1, 0, 1}, {x0 + 1, 1, 1}, {x0, 1, 1}};
}
}  // namespace

TEST(MeshChecks, ClosedCubeAndItsDefects)
{
  const pcl::PolygonMesh cube = makeMesh(cubePoints(1000.f), cubeTriangles(0));
  const pcl_decoration::MeshTopology t = pcl_decoration::checkClosedSurface(cube);
  EXPECT_TRUE(t.closed()) << t.summary();
  EXPECT_EQ(t.edges, 18u);
  EXPECT_NEAR(pcl_decoration::meshVolume(cube), 1., 1e-4);
  EXPECT_NEAR(pcl_decoration::meshArea(cube), 6., 1e-4);

  auto triangles = cubeTriangles(0);
  triangles.pop_back();  // a hole
  auto t2 = pcl_decoration::checkClosedSurface(makeMesh(cubePoints(0.f), triangles));
  EXPECT_FALSE(t2.closed());
  EXPECT_EQ(t2.boundary_edges, 3u);

  triangles = cubeTriangles(0);
  std::swap(triangles[3][1], triangles[3][2]);  // one face flipped
  t2 = pcl_decoration::checkClosedSurface(makeMesh(cubePoints(0.f), triangles));
  EXPECT_FALSE(t2.closed());
  EXPECT_EQ(t2.inconsistent_edges, 3u);

  // Two cubes sharing one corner vertex: every edge of two faces, but a non-manifold vertex.
  triangles = cubeTriangles(0);
  std::vector<Eigen::Vector3f> points, second;
  std::vector<std::vector<int>> other;
  // The second cube spans (1, 1, 1) to (2, 2, 2): its vertex 0 is the first cube's vertex 6.
  second = {{1, 1, 1}, {2, 1, 1}, {2, 2, 1}, {1, 2, 1}, {1, 1, 2}, {2, 1, 2}, {2, 2, 2}, {1, 2, 2}};
  points = cubePoints(0.f);
  points.insert(points.end(), second.begin() + 1, second.end());
  other = cubeTriangles(7);  // indices 7.. map to second[0..7] with second[0] -> vertex 6
  for (auto& f : other)
    for (auto& v : f)
      v = v == 7 ? 6 : v;
  triangles.insert(triangles.end(), other.begin(), other.end());
  t2 = pcl_decoration::checkClosedSurface(makeMesh(points, triangles));
  EXPECT_EQ(t2.boundary_edges, 0u);
  EXPECT_EQ(t2.non_manifold_edges, 0u);
  EXPECT_EQ(t2.non_manifold_vertices, 1u);
  EXPECT_FALSE(t2.closed());
  EXPECT_NEAR(pcl_decoration::meshVolume(makeMesh(points, triangles)), 2., 1e-4);
}

TEST(HoleFilling, ToolWritesFilledAndParts)
{
  const pcl_decoration_test::TempFolder folder;
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  p.point_count = 40000;
  const SyntheticLimb limb(p);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);
  const std::string in = folder / "arm.pcd", out = folder / "labels.pcd", filled = folder / "filled.pcd",
                    parts = folder / "parts";
  ASSERT_EQ(pcl::io::savePCDFileBinary(in, cloud), 0);
  const std::string tool = pcl_decoration_test::toolPath("segment");
  ASSERT_EQ(std::system((tool + " " + in + " " + out + " --filled " + filled + " --parts " + parts + " > " +
                         (folder / "log.txt"))
                            .c_str()),
            0);
  pcl::PointCloud<pcl::PointXYZL> labels, completed;
  ASSERT_EQ(pcl::io::loadPCDFile(out, labels), 0);
  ASSERT_EQ(pcl::io::loadPCDFile(filled, completed), 0);
  std::size_t background = 0, generated = 0, max_label = 0;
  for (const auto& q : labels)
  {
    background += q.label == 0;
    max_label = std::max<std::size_t>(max_label, q.label);
  }
  for (const auto& q : completed)
  {
    ASSERT_LE(q.label, 1u);
    generated += q.label == 1;
  }
  EXPECT_EQ(completed.size() - generated, background);
  EXPECT_GT(generated, 0u);
  ASSERT_GE(max_label, 1u);
  for (std::size_t k = 1; k <= max_label; ++k)
  {
    char name[32];
    std::snprintf(name, sizeof(name), "/part_%03zu", k);
    pcl::PolygonMesh mesh;
    ASSERT_EQ(pcl::io::loadPLYFile(parts + name + ".ply", mesh), 0) << name;
    EXPECT_TRUE(pcl_decoration::checkClosedSurface(mesh).closed()) << name;
    EXPECT_GT(pcl_decoration::meshVolume(mesh), 0.) << name;
    pcl::PointCloud<pcl::PointNormal> solid;
    ASSERT_EQ(pcl::io::loadPCDFile(parts + name + ".pcd", solid), 0) << name;
    EXPECT_GT(solid.size(), 0u);
  }
  // --filled with the template method (no base surface): an error, no output.
  const std::string out2 = folder / "labels2.pcd", filled2 = folder / "filled2.pcd";
  EXPECT_NE(std::system((tool + " " + in + " " + out2 + " --method template --filled " + filled2 + " 2> " +
                         (folder / "err.txt"))
                            .c_str()),
            0);
  EXPECT_FALSE(std::filesystem::exists(out2));
  EXPECT_FALSE(std::filesystem::exists(filled2));
  std::ifstream err(folder / "err.txt");
  const std::string said((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_EQ(said, "error: --filled, --parts and --heights need the base surface of --method refined\n");
}
