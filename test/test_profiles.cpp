// Tests of LimbChart, RectangularSurfaceClassification and DifferentiationGraphFeature (paper §3.1-3.2).
// The test limbs are built here from a fixed seed: cylinders (straight, or bent along a circular
// arc) around an analytic axis, optionally with one raised band with vertical walls.
#include <pcl_decoration/differentiation_graph_feature.h>
#include <pcl_decoration/limb_chart.h>
#include <pcl_decoration/rectangular_surface_classification.h>
#include <pcl_decoration/impl/nearest_distinct_distance.h>

#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include "test_support.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace
{
using pcl_decoration::AxisPoint;
using pcl_decoration::DifferentiationGraphFeature;
using pcl_decoration::RectangularSurfaceClassification;
using pcl_decoration::RectangularSurfacePoint;
using pcl_decoration::TangentVariation;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using AxisCloud = pcl::PointCloud<AxisPoint>;
using SurfaceCloud = pcl::PointCloud<RectangularSurfacePoint>;
using AlphaCloud = pcl::PointCloud<TangentVariation>;
using pcl_decoration_test::median;

/** A tube around the centreline of a circular arc of curvature \a kappa (0: straight) in the x-z
 *  plane, s in [0, length]: C(s), T(s), N(s) = the in-plane normal, B = N x T. \a roll turns N and
 *  B about T (moving the angle origin, i.e. the ring's seam). */
struct Tube
{
  double radius = 1.;
  double length = 8.;
  double kappa = 0.;
  double roll = 0.;

  Eigen::Vector3d
  centre(double s) const
  {
    if (kappa == 0.)
      return {0., 0., s};
    return {(1. - std::cos(kappa * s)) / kappa, 0., std::sin(kappa * s) / kappa};
  }
  Eigen::Vector3d
  tangent(double s) const
  {
    return {std::sin(kappa * s), 0., std::cos(kappa * s)};
  }
  Eigen::Vector3d
  normal(double s) const
  {
    const Eigen::Vector3d n0(std::cos(kappa * s), 0., -std::sin(kappa * s));
    const Eigen::Vector3d b0 = n0.cross(tangent(s));
    return std::cos(roll) * n0 + std::sin(roll) * b0;
  }
  Eigen::Vector3d
  binormal(double s) const
  {
    return normal(s).cross(tangent(s));
  }
  /** The point at arc length s, angle theta (in the (N, B) frame), distance rho from the axis. */
  Eigen::Vector3d
  point(double s, double theta, double rho) const
  {
    return centre(s) + rho * (std::cos(theta) * normal(s) + std::sin(theta) * binormal(s));
  }

  AxisCloud::Ptr
  axis(double step) const
  {
    AxisCloud::Ptr axis(new AxisCloud);
    const int samples = static_cast<int>(std::lround(length / step)) + 1;
    for (int i = 0; i < samples; ++i)
    {
      const double s = length * i / (samples - 1);
      AxisPoint a;
      a.getVector3fMap() = centre(s).cast<float>();
      Eigen::Map<Eigen::Vector3f>(a.tangent) = tangent(s).cast<float>();
      Eigen::Map<Eigen::Vector3f>(a.normal) = normal(s).cast<float>();
      Eigen::Map<Eigen::Vector3f>(a.binormal) = binormal(s).cast<float>();
      a.radius = static_cast<float>(radius);
      a.arc_length = static_cast<float>(s);
      axis->push_back(a);
    }
    return axis;
  }
};

/** Ground truth of one sampled point. */
struct Truth
{
  double s, theta, rho;
};

/** Points uniformly by area on the tube, with an optional raised band of height \a band_height
 *  on s in [band_start, band_end] (vertical walls included), Gaussian noise \a noise along each
 *  coordinate. */
Cloud::Ptr
sampleTube(const Tube& tube, std::size_t count, double noise, std::uint32_t seed, std::vector<Truth>* truth = nullptr,
           double band_start = 0., double band_end = 0., double band_height = 0.)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0., 1.);
  std::normal_distribution<double> gauss(0., 1.);
  const double R = tube.radius, H = band_height;
  const double band = band_end - band_start;
  // Areas (ignoring the bend's small correction): base, top, two walls.
  const double base_area = 2. * M_PI * R * (tube.length - band);
  const double top_area = 2. * M_PI * (R + H) * band;
  const double wall_area = H > 0. ? M_PI * ((R + H) * (R + H) - R * R) : 0.;
  const double total = base_area + top_area + 2. * wall_area;
  Cloud::Ptr cloud(new Cloud);
  for (std::size_t k = 0; k < count; ++k)
  {
    const double pick = unit(rng) * total;
    const double theta = 2. * M_PI * unit(rng);
    double s, rho;
    if (pick < base_area)
    {
      s = unit(rng) * (tube.length - band);
      if (s >= band_start)
        s += band;
      rho = R;
    }
    else if (pick < base_area + top_area)
    {
      s = band_start + unit(rng) * band;
      rho = R + H;
    }
    else
    {
      s = pick < base_area + top_area + wall_area ? band_start : band_end;
      rho = std::sqrt(R * R + unit(rng) * ((R + H) * (R + H) - R * R));
    }
    const Eigen::Vector3d p = tube.point(s, theta, rho) + noise * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    cloud->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
    if (truth)
      truth->push_back({s, theta, rho});
  }
  return cloud;
}

double
circularDifference(double a, double b, double period)
{
  const double d = std::fmod(std::abs(a - b), period);
  return std::min(d, period - d);
}

/** The classification of \a cloud around \a axis by \a rsc, with \a sectors radial lines (0: the default). */
SurfaceCloud
classify(RectangularSurfaceClassification<pcl::PointXYZ>& rsc, const Cloud::Ptr& cloud, const AxisCloud::Ptr& axis,
         int sectors = 0)
{
  rsc.setInputCloud(cloud);
  rsc.setAxis(axis);
  rsc.setSectorCount(sectors);
  SurfaceCloud surface;
  rsc.compute(surface);
  return surface;
}

/** Classification and differentiation graph of a cloud with default parameters. */
struct Pipeline
{
  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> dg;
  SurfaceCloud surface;
  AlphaCloud alpha;

  Pipeline(const Cloud::Ptr& cloud, const AxisCloud::Ptr& axis, int sectors = 0)
  {
    surface = classify(rsc, cloud, axis, sectors);
    dg.setInputCloud(cloud);
    dg.setProfiles(rsc.getProfiles());
    dg.compute(alpha);
  }
};
}  // namespace

TEST(PointSpacing, NearestDistinctDistancesOnTheGridAreTheBruteForceOnes)
{
  // A noisy tube with duplicated points, a far stray, and a flat sheet (a zero extent): every
  // query's nearest distinct squared distance, bit for bit as a brute-force scan computes it.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  std::normal_distribution<float> noise(0.f, 0.01f);
  const auto check = [](const Eigen::Matrix3Xf& points, std::size_t& compared) {
    std::vector<Eigen::Index> queries;
    for (Eigen::Index q = 0; q < points.cols(); q += 7)
      queries.push_back(q);
    const std::vector<float> found = pcl_decoration::detail::nearestDistinctSqrDistances(points, queries);
    ASSERT_EQ(found.size(), queries.size());
    for (std::size_t k = 0; k < queries.size(); ++k)
    {
      float best = -1.f;
      const Eigen::Index q = queries[k];
      for (Eigen::Index i = 0; i < points.cols(); ++i)
      {
        const float dx = points(0, q) - points(0, i), dy = points(1, q) - points(1, i),
                    dz = points(2, q) - points(2, i);
        const float d = dx * dx + dy * dy + dz * dz;
        if (d > 0.f && (best < 0.f || d < best))
          best = d;
      }
      EXPECT_EQ(found[k], best) << "query " << q;
      ++compared;
    }
  };
  std::size_t compared = 0;
  Eigen::Matrix3Xf tube(3, 6000);
  for (Eigen::Index i = 0; i < tube.cols(); ++i)
  {
    const float t = 6.2831853f * unit(rng), s = 10.f * unit(rng), r = 1.f + noise(rng);
    tube.col(i) << s, r * std::cos(t), r * std::sin(t);
  }
  for (Eigen::Index i = 0; i < 300; ++i)
    tube.col(i + 300) = tube.col(i);    // duplicates
  tube.col(5999) << 500.f, -40.f, 3.f;  // a far stray
  check(tube, compared);
  Eigen::Matrix3Xf sheet(3, 2000);
  for (Eigen::Index i = 0; i < sheet.cols(); ++i)
    sheet.col(i) << 3.f * unit(rng), unit(rng), 0.f;
  check(sheet, compared);
  EXPECT_GT(compared, 1100u);
  // Coincident points have no distinct neighbour.
  const Eigen::Matrix3Xf same = Eigen::Matrix3Xf::Ones(3, 50);
  for (const float d : pcl_decoration::detail::nearestDistinctSqrDistances(same, {0, 10, 49}))
    EXPECT_EQ(d, -1.f);
}

TEST(PointSpacing, TheSameWhateverTheOrderOfThePoints)
{
  // A jittered square grid of spacing 0.1 (40000 points): h near 0.1, and exactly the same for the
  // indices in another order, for a shuffled copy of the cloud, and from its own few points.
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> jitter(-0.005f, 0.005f);
  const Cloud::Ptr cloud(new Cloud);
  for (int a = 0; a < 200; ++a)
    for (int b = 0; b < 200; ++b)
      cloud->push_back(pcl::PointXYZ(0.1f * a + jitter(rng), 0.1f * b + jitter(rng), jitter(rng)));
  pcl::Indices indices(cloud->size());
  std::iota(indices.begin(), indices.end(), 0);
  const double h = pcl_decoration::estimatePointSpacing<pcl::PointXYZ>(cloud, indices);
  EXPECT_GT(h, 0.085);
  EXPECT_LT(h, 0.1);
  std::shuffle(indices.begin(), indices.end(), rng);
  EXPECT_EQ(pcl_decoration::estimatePointSpacing<pcl::PointXYZ>(cloud, indices), h);
  const Cloud::Ptr shuffled(new Cloud);
  for (const auto i : indices)
    shuffled->push_back((*cloud)[i]);
  std::iota(indices.begin(), indices.end(), 0);
  EXPECT_EQ(pcl_decoration::estimatePointSpacing<pcl::PointXYZ>(shuffled, indices), h);
  // Three points: all of them queries for a sample of three, the median of 0.5, 0.5 and 1; some
  // query (every point, if the hash keeps none) for a sample of one.
  const Cloud::Ptr three(new Cloud);
  for (const float x : {0.f, 0.5f, 1.5f})
    three->push_back(pcl::PointXYZ(x, 0.f, 0.f));
  EXPECT_FLOAT_EQ(pcl_decoration::estimatePointSpacing<pcl::PointXYZ>(three, {0, 1, 2}, 3), 0.5);
  const double one = pcl_decoration::estimatePointSpacing<pcl::PointXYZ>(three, {0, 1, 2}, 1);
  EXPECT_TRUE(one == 0.5 || one == 1.) << one;
}

TEST(RectangularSurface, AnalyticCoordinatesOnAStraightCylinder)
{
  Tube tube;
  tube.radius = 40.;  // millimetres
  tube.length = 8. * tube.radius;
  std::vector<Truth> truth;
  const Cloud::Ptr cloud = sampleTube(tube, 20000, 0., 3, &truth);
  const double step = tube.radius / 10.;
  const AxisCloud::Ptr axis = tube.axis(step);
  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  const SurfaceCloud surface = classify(rsc, cloud, axis, 24);
  ASSERT_EQ(surface.size(), cloud->size());
  EXPECT_TRUE(rsc.getUnassignedIndices().empty());
  ASSERT_EQ(rsc.getRingCount(), axis->size());
  ASSERT_EQ(rsc.getStripCount(), 24u);
  const double R = tube.radius, period = 2. * M_PI * R;
  for (std::size_t k = 0; k < cloud->size(); ++k)
  {
    const Truth& t = truth[k];
    const RectangularSurfacePoint& e = surface[k];
    EXPECT_EQ(e.ring, static_cast<int>(std::lround(t.s / step))) << k;
    // Sector from the angle, except right on a radial line where float rounding may decide.
    const double sector = t.theta / (2. * M_PI / 24.);
    if (std::abs(sector - std::round(sector)) > 1e-4)
      EXPECT_EQ(e.sector, static_cast<int>(sector)) << k;
    EXPECT_LT(circularDifference(e.u_l, t.theta * R, period), 0.01 * R) << k;
    EXPECT_NEAR(e.u_d, t.rho, 0.01 * R) << k;
    EXPECT_NEAR(e.v_l, t.s, 0.01 * R) << k;
    EXPECT_NEAR(e.v_d, t.rho, 0.01 * R) << k;
  }
  EXPECT_NEAR(rsc.getRingPeriod(3), period, 1e-3 * R);
}

TEST(RectangularSurface, AnalyticCoordinatesOnABentCylinder)
{
  // Centreline: an arc of a circle of radius 6 R, turning by 1.33 rad over the limb.
  Tube tube;
  tube.radius = 0.04;  // metres
  tube.length = 8. * tube.radius;
  tube.kappa = 1. / (6. * tube.radius);
  std::vector<Truth> truth;
  const Cloud::Ptr cloud = sampleTube(tube, 20000, 0., 5, &truth);
  const double step = tube.radius / 10.;
  const AxisCloud::Ptr axis = tube.axis(step);
  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  const SurfaceCloud surface = classify(rsc, cloud, axis);
  ASSERT_EQ(surface.size(), cloud->size());
  const double R = tube.radius;
  double worst_v_l = 0., worst_v_d = 0., worst_u_l = 0., worst_u_d = 0.;
  for (std::size_t k = 0; k < cloud->size(); ++k)
  {
    const Truth& t = truth[k];
    const RectangularSurfacePoint& e = surface[k];
    // The ring is the nearest axis sample: its index is the one of the nearest sampled s (up to
    // the ties half-way between samples).
    const double ring = t.s / step;
    if (std::abs(ring - std::floor(ring) - 0.5) > 0.05)
      EXPECT_EQ(e.ring, static_cast<int>(std::lround(ring))) << k;
    worst_v_l = std::max(worst_v_l, std::abs(e.v_l - t.s));
    worst_v_d = std::max(worst_v_d, std::abs(e.v_d - t.rho));
    worst_u_l = std::max(worst_u_l, circularDifference(e.u_l, t.theta * R, 2. * M_PI * R));
    worst_u_d = std::max(worst_u_d, std::abs(e.u_d - t.rho));
  }
  EXPECT_LT(worst_v_l, 0.01 * R);
  EXPECT_LT(worst_v_d, 0.01 * R);
  EXPECT_LT(worst_u_l, 0.01 * R);
  EXPECT_LT(worst_u_d, 0.01 * R);
}

TEST(RectangularSurface, GroupsAreSortedCompleteAndPointsBeyondTheEndsJoinTheEndRings)
{
  Tube tube;
  const Cloud::Ptr cloud = sampleTube(tube, 10000, 0.005, 7);
  // An axis that covers only s in [1, 7]: the points beyond belong to the end rings.
  const AxisCloud::Ptr full = tube.axis(0.1);
  AxisCloud::Ptr axis(new AxisCloud);
  for (const auto& a : *full)
    if (a.arc_length > 0.999f && a.arc_length < 7.001f)
      axis->push_back(a);
  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  const SurfaceCloud surface = classify(rsc, cloud, axis);
  ASSERT_EQ(surface.size(), cloud->size());
  std::vector<int> seen(cloud->size(), 0);
  for (std::size_t i = 0; i < rsc.getRingCount(); ++i)
  {
    const auto& ring = rsc.getRingIndices(i);
    for (std::size_t r = 0; r < ring.size(); ++r)
    {
      EXPECT_EQ(surface[ring[r]].ring, static_cast<int>(i));
      if (r > 0)
        EXPECT_LE(surface[ring[r - 1]].u_l, surface[ring[r]].u_l);
      ++seen[ring[r]];
    }
  }
  for (std::size_t j = 0; j < rsc.getStripCount(); ++j)
  {
    const auto& strip = rsc.getStripIndices(j);
    for (std::size_t r = 0; r < strip.size(); ++r)
    {
      EXPECT_EQ(surface[strip[r]].sector, static_cast<int>(j));
      if (r > 0)
        EXPECT_LE(surface[strip[r - 1]].v_l, surface[strip[r]].v_l);
      seen[strip[r]] += 2;
    }
  }
  for (std::size_t k = 0; k < cloud->size(); ++k)
  {
    ASSERT_EQ(seen[k], 3) << "point " << k << " must be in exactly one ring and one strip";
    const float z = (*cloud)[k].z;
    if (z < 0.95f)
    {
      EXPECT_EQ(surface[k].ring, 0);
      EXPECT_NEAR(surface[k].v_l, z, 0.01);  // the arc length continues beyond the end
    }
    if (z > 7.05f)
    {
      EXPECT_EQ(surface[k].ring, static_cast<int>(axis->size()) - 1);
      EXPECT_NEAR(surface[k].v_l, z, 0.01);
    }
  }
  // Corners e_ij: the point of ring i nearest in angle to radial line j (brute force).
  const double sector_angle = 2. * M_PI / rsc.getStripCount();
  for (std::size_t i = 0; i < rsc.getRingCount(); i += 7)
    for (std::size_t j = 0; j < rsc.getStripCount(); ++j)
    {
      const pcl::index_t corner = rsc.getCornerIndex(i, j);
      ASSERT_GE(corner, 0);
      EXPECT_EQ(surface[corner].ring, static_cast<int>(i));
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto k : rsc.getRingIndices(i))
        nearest = std::min(nearest, circularDifference(surface[k].u_l / tube.radius, j * sector_angle, 2. * M_PI));
      EXPECT_NEAR(circularDifference(surface[corner].u_l / tube.radius, j * sector_angle, 2. * M_PI), nearest, 1e-6);
    }
}

TEST(RectangularSurface, BadInputIsReportedNotDropped)
{
  Tube tube;
  const AxisCloud::Ptr axis = tube.axis(0.1);
  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  SurfaceCloud surface;
  // No cloud, an empty cloud.
  rsc.setAxis(axis);
  rsc.compute(surface);
  EXPECT_TRUE(surface.empty());
  rsc.setInputCloud(Cloud::Ptr(new Cloud));
  rsc.compute(surface);
  EXPECT_TRUE(surface.empty());
  // An empty axis, a one-sample axis, an axis with a NaN sample, a missing axis.
  Cloud::Ptr cloud = sampleTube(tube, 2000, 0.005, 11);
  rsc.setInputCloud(cloud);
  for (int variant = 0; variant < 4; ++variant)
  {
    AxisCloud::Ptr bad(new AxisCloud);
    if (variant == 1)
      bad->push_back((*axis)[0]);
    if (variant == 2)
    {
      *bad = *axis;
      (*bad)[5].x = std::numeric_limits<float>::quiet_NaN();
    }
    rsc.setAxis(variant == 3 ? AxisCloud::Ptr() : bad);
    surface.push_back(RectangularSurfacePoint());
    rsc.compute(surface);
    EXPECT_TRUE(surface.empty()) << variant;
    EXPECT_EQ(rsc.getRingCount(), 0u);
  }
  rsc.setAxis(axis);
  rsc.setSectorCount(-3);
  rsc.compute(surface);
  EXPECT_TRUE(surface.empty());
  rsc.setSectorCount(0);

  // NaN and Inf points are reported, keep their place in the output, and get NaN angles.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  (*cloud)[10].x = nan;
  (*cloud)[20].z = std::numeric_limits<float>::infinity();
  cloud->is_dense = false;
  rsc.compute(surface);
  ASSERT_EQ(surface.size(), cloud->size());
  EXPECT_EQ(rsc.getUnassignedIndices(), (pcl::Indices{10, 20}));
  EXPECT_EQ(surface[10].ring, -1);
  EXPECT_EQ(surface[20].sector, -1);
  EXPECT_FALSE(surface.is_dense);
  std::size_t grouped = 0;
  for (std::size_t i = 0; i < rsc.getRingCount(); ++i)
    grouped += rsc.getRingIndices(i).size();
  EXPECT_EQ(grouped + 2, cloud->size());

  DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> dg;
  dg.setInputCloud(cloud);
  dg.setProfiles(rsc.getProfiles());
  AlphaCloud alpha;
  dg.compute(alpha);
  ASSERT_EQ(alpha.size(), cloud->size());
  EXPECT_TRUE(std::isnan(alpha[10].alpha_u) && std::isnan(alpha[10].alpha_v));
  EXPECT_TRUE(std::isnan(alpha[20].alpha_u));
  EXPECT_FALSE(alpha.is_dense);
}

TEST(DifferentiationGraph, BadInput)
{
  Tube tube;
  const Cloud::Ptr cloud = sampleTube(tube, 2000, 0.005, 13);
  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  const SurfaceCloud surface = classify(rsc, cloud, tube.axis(0.1));

  DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> dg;
  AlphaCloud alpha;
  dg.compute(alpha);  // no input
  EXPECT_TRUE(alpha.empty());
  dg.setInputCloud(cloud);
  dg.compute(alpha);  // no profiles
  EXPECT_TRUE(alpha.empty());
  // Profiles of a larger cloud than the input.
  Cloud::Ptr smaller(new Cloud);
  smaller->insert(smaller->end(), cloud->begin(), cloud->begin() + 100);
  dg.setInputCloud(smaller);
  dg.setProfiles(rsc.getProfiles());
  dg.compute(alpha);
  EXPECT_TRUE(alpha.empty());
  dg.setInputCloud(cloud);
  dg.setRadiusSearch(-1.);
  dg.compute(alpha);
  EXPECT_TRUE(alpha.empty());
  dg.setRadiusSearch(0.);
  dg.setKSearch(10);
  dg.compute(alpha);
  EXPECT_TRUE(alpha.empty());
  dg.setKSearch(0);
  dg.compute(alpha);
  EXPECT_EQ(alpha.size(), cloud->size());

  // The 1D core: empty profile, bad radius, a profile too short for two sides.
  pcl_decoration::Profile profile;
  EXPECT_TRUE(pcl_decoration::tangentVariation(profile, 1.).empty());
  profile.l = {0.f, 1.f, 2.f};
  profile.d = {0.f, 0.f, 0.f};
  EXPECT_TRUE(pcl_decoration::tangentVariation(profile, 0.).empty());
  const auto alpha3 = pcl_decoration::tangentVariation(profile, 5.);
  ASSERT_EQ(alpha3.size(), 3u);
  for (const float a : alpha3)
    EXPECT_TRUE(std::isnan(a));
}

TEST(DifferentiationGraph, CoreMeasuresTheTurningAngleOfASyntheticCorner)
{
  // A polyline profile: flat, then rising at 30 degrees, sampled densely; at the corner alpha is
  // the turning angle, on the straight parts 0. Signed: positive (bending towards +d).
  pcl_decoration::Profile profile;
  const double slope = std::tan(M_PI / 6.);
  for (int k = -200; k <= 200; ++k)
  {
    const double l = 0.01 * k;
    profile.l.push_back(float(l));
    profile.d.push_back(float(l > 0. ? slope * l : 0.));
  }
  const auto alpha = pcl_decoration::tangentVariation(profile, 0.3, true);
  ASSERT_EQ(alpha.size(), profile.size());
  EXPECT_NEAR(alpha[200], M_PI / 6., 1e-3);
  EXPECT_NEAR(alpha[100], 0., 1e-4);
  EXPECT_NEAR(alpha[300], 0., 1e-4);
  EXPECT_TRUE(std::isnan(alpha[0]));  // no left side at the open end
  // The samples next to the corner see one side exactly on each line too: a plateau of three.
  const std::size_t peak = std::max_element(alpha.begin() + 20, alpha.end() - 20) - alpha.begin();
  EXPECT_LE(std::abs(static_cast<int>(peak) - 200), 1);
  EXPECT_LT(alpha[197], alpha[199]);
  // Mirrored in d: the same magnitude, negative sign.
  for (auto& d : profile.d)
    d = -d;
  const auto mirrored = pcl_decoration::tangentVariation(profile, 0.3, true);
  EXPECT_NEAR(mirrored[200], -M_PI / 6., 1e-3);
  const auto unsigned_alpha = pcl_decoration::tangentVariation(profile, 0.3);
  EXPECT_NEAR(unsigned_alpha[200], M_PI / 6., 1e-3);
}

namespace
{
/** \brief Eq. 1 computed directly, for comparison: each side's total-least-squares line through
 *  the samples within the disc of radius r around p_k (every sample tested; a ring unrolled to
 *  the samples within half a period). */
std::vector<double>
directTangentVariation(const pcl_decoration::Profile& profile, double r)
{
  const std::size_t n = profile.size();
  std::vector<double> alpha(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < n; ++k)
  {
    Eigen::Matrix2Xd side[2] = {Eigen::Matrix2Xd(2, 0), Eigen::Matrix2Xd(2, 0)};
    for (std::size_t v = 0; v < n; ++v)
      for (const int turn : profile.periodic() ? std::vector<int>{-1, 0, 1} : std::vector<int>{0})
      {
        if (v == k && turn == 0)
          continue;
        const double x = double(profile.l[v]) + turn * profile.period - double(profile.l[k]);
        const double y = double(profile.d[v]) - double(profile.d[k]);
        const bool before = turn < 0 || (turn == 0 && v < k);
        if (x * x + y * y <= r * r)  // r < half a period: one copy each
        {
          Eigen::Matrix2Xd& m = side[before ? 0 : 1];
          m.conservativeResize(2, m.cols() + 1);
          m.col(m.cols() - 1) << x, y;
        }
      }
    Eigen::Vector2d t[2];
    bool ok = true;
    for (int s = 0; s < 2 && ok; ++s)
    {
      if (side[s].cols() < 2)
      {
        ok = false;
        break;
      }
      const Eigen::Vector2d mean = side[s].rowwise().mean();
      const Eigen::Matrix2Xd centred = side[s].colwise() - mean;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(centred * centred.transpose());
      t[s] = eigen.eigenvectors().col(1);
      if ((s == 0 ? -1. : 1.) * t[s].dot(mean) < 0.)
        t[s] = -t[s];
    }
    if (!ok)
      continue;
    const double cross = t[0].x() * t[1].y() - t[0].y() * t[1].x();
    const double angle = std::atan2(std::abs(cross), t[0].dot(t[1]));
    alpha[k] = cross < 0. ? -angle : angle;
  }
  return alpha;
}
}  // namespace

TEST(DifferentiationGraph, CoreIsTheDirectLeastSquaresOnNoisyStepsAndRings)
{
  // Noisy profiles with steps taller than the radius (whole windows outside the disc), thin
  // spikes and a ring (periodic, its windows crossing the seam): the window sums of the core must
  // give the angles of the direct computation.
  std::mt19937 rng(23);
  std::normal_distribution<double> noise(0., 0.02);
  std::uniform_real_distribution<double> gap(0.002, 0.03);
  for (const bool ring : {false, true})
  {
    pcl_decoration::Profile profile;
    double l = 0.;
    for (int k = 0; k < 600; ++k, l += gap(rng))
    {
      double d = 4. + noise(rng);
      if (std::fmod(l, 3.) > 1.2 && std::fmod(l, 3.) < 1.6)
        d += 0.5;  // a band higher than the radius
      if (k % 97 == 0)
        d += 0.2;  // a spike
      profile.l.push_back(float(l));
      profile.d.push_back(float(d));
    }
    if (ring)
      profile.period = l;
    const double r = 0.3;
    const auto alpha = pcl_decoration::tangentVariation(profile, r, true);
    const auto expected = directTangentVariation(profile, r);
    ASSERT_EQ(alpha.size(), expected.size());
    int defined = 0;
    for (std::size_t k = 0; k < alpha.size(); ++k)
    {
      ASSERT_EQ(std::isnan(alpha[k]), std::isnan(expected[k])) << "sample " << k << (ring ? " (ring)" : "");
      if (std::isnan(expected[k]))
        continue;
      ++defined;
      EXPECT_NEAR(alpha[k], expected[k], 1e-4) << "sample " << k << (ring ? " (ring)" : "");
    }
    EXPECT_GT(defined, 550);
  }
}

TEST(DifferentiationGraph, ExactCylinderStaysAtTheFlatLevel)
{
  Tube tube;
  tube.radius = 4.;  // centimetres
  tube.length = 32.;
  const Cloud::Ptr cloud = sampleTube(tube, 40000, 0., 17);
  Pipeline run(cloud, tube.axis(0.4));
  ASSERT_EQ(run.alpha.size(), cloud->size());
  const double radius = run.dg.getUsedRadius();
  // Default radius: 12 median spacings (kGraphRadiusSpacings); independently, the median
  // nearest-neighbour distance of a uniform sample of density rho is sqrt(ln 2 / (pi rho)).
  const double density = cloud->size() / (2. * M_PI * tube.radius * tube.length);
  EXPECT_NEAR(radius, pcl_decoration::kGraphRadiusSpacings * std::sqrt(std::log(2.) / (M_PI * density)), 0.05 * radius);
  std::vector<double> u, v;
  std::size_t interior = 0;
  for (std::size_t k = 0; k < cloud->size(); ++k)
  {
    if (std::isfinite(run.alpha[k].alpha_u))  // rings are periodic: no ends
      u.push_back(run.alpha[k].alpha_u);
    const double z = (*cloud)[k].z;
    if (z > radius && z < tube.length - radius)
    {
      ++interior;
      if (std::isfinite(run.alpha[k].alpha_v))
        v.push_back(run.alpha[k].alpha_v);
    }
  }
  // alpha is undefined (NaN) only where a side holds fewer than two neighbours: rare.
  EXPECT_GT(u.size(), cloud->size() * 99 / 100);
  EXPECT_GT(v.size(), interior * 98 / 100);
  // Noise-free: the flat level 0, up to float rounding of the coordinates (which a side of two
  // very close points can magnify, hence the percentile).
  for (auto* alphas : {&u, &v})
  {
    auto p999 = alphas->begin() + alphas->size() * 999 / 1000;
    std::nth_element(alphas->begin(), p999, alphas->end());
    EXPECT_LT(*p999, 1e-3);
  }
}

TEST(DifferentiationGraph, NoisyCylinderStaysWithinTheNoiseFloor)
{
  Tube tube;
  tube.radius = 4.;
  tube.length = 32.;
  const std::size_t count = 90000;
  const double step = 0.4;
  const Cloud::Ptr cloud = sampleTube(tube, count, 0.005 * tube.radius, 19);
  Pipeline run(cloud, tube.axis(step));
  const double r = run.dg.getUsedRadius();
  const double density = count / (2. * M_PI * tube.radius * tube.length);

  // Noise floor of Eq. 1: each side's line is fitted to n points spread over (0, r] with d-noise
  // sigma; its slope error has a standard deviation of sigma sqrt(12 / n) / r, alpha that of the
  // difference of two such slopes. n follows from the density and the ring/strip widths.
  const double sigma = 0.005 * tube.radius;
  const double strip_width = 2. * M_PI * tube.radius / run.rsc.getStripCount();
  for (const bool ring : {true, false})
  {
    const double n = density * r * (ring ? step : strip_width);
    const double floor = std::sqrt(2.) * sigma * std::sqrt(12. / n) / r;
    std::vector<double> alphas;
    for (std::size_t k = 0; k < cloud->size(); ++k)
    {
      const double a = ring ? run.alpha[k].alpha_u : run.alpha[k].alpha_v;
      if (std::isfinite(a))
        alphas.push_back(a);
    }
    ASSERT_GT(alphas.size(), cloud->size() * 9 / 10);
    // |alpha| of a centred normal variable: median 0.674 floor, 90th percentile 1.645 floor (the
    // side counts vary from point to point, hence the margin).
    const double med = median(alphas);
    std::nth_element(alphas.begin(), alphas.begin() + alphas.size() * 9 / 10, alphas.end());
    const double p90 = alphas[alphas.size() * 9 / 10];
    RecordProperty(ring ? "ring_median_over_floor" : "strip_median_over_floor", std::to_string(med / floor));
    EXPECT_LT(med, 1.5 * 0.674 * floor) << (ring ? "rings" : "strips");
    EXPECT_LT(p90, 1.5 * 1.645 * floor) << (ring ? "rings" : "strips");
  }
}

TEST(DifferentiationGraph, RingsShowNoArtefactAtTheSeam)
{
  // Rolling the axis frame about T moves the seam (theta = 0) of every ring; the ring profiles are
  // the same periodic curves shifted in l, so every point's alpha_u must be unchanged.
  Tube tube;
  tube.radius = 4.;
  tube.length = 32.;
  const Cloud::Ptr cloud = sampleTube(tube, 40000, 0.02, 23);
  Tube rolled = tube;
  rolled.roll = 2.;
  Pipeline a(cloud, tube.axis(0.4), 32), b(cloud, rolled.axis(0.4), 32);
  ASSERT_EQ(a.alpha.size(), cloud->size());
  ASSERT_EQ(b.alpha.size(), cloud->size());
  // Radius from the same cloud: identical.
  ASSERT_DOUBLE_EQ(a.dg.getUsedRadius(), b.dg.getUsedRadius());
  // The float l of a neighbour right on the radius may round either way in the two frames, so a
  // few points differ; the seam must not add to them.
  const double r = a.dg.getUsedRadius();
  std::size_t near_seam = 0, differ = 0, differ_near_seam = 0;
  for (std::size_t k = 0; k < cloud->size(); ++k)
  {
    const bool seam = a.surface[k].u_l < r || a.surface[k].u_l > a.rsc.getRingPeriod(a.surface[k].ring) - r;
    near_seam += seam;
    const float x = a.alpha[k].alpha_u, y = b.alpha[k].alpha_u;
    const bool same = (std::isnan(x) && std::isnan(y)) || std::abs(x - y) < 1e-4f;
    differ += !same;
    differ_near_seam += !same && seam;
  }
  RecordProperty("differ", std::to_string(differ));
  RecordProperty("differ_near_seam", std::to_string(differ_near_seam));
  EXPECT_GT(near_seam, 1000u);
  EXPECT_LT(differ, cloud->size() / 200);
  EXPECT_LE(differ_near_seam, 3 + 3 * differ * near_seam / cloud->size());
}

TEST(DifferentiationGraph, BandEdgesAreFeaturesOfTheStripGraphs)
{
  // A raised band with vertical walls on s in [3 R, 4.5 R], 0.1 R high; light noise.
  Tube tube;
  tube.radius = 40.;
  tube.length = 8. * tube.radius;
  const double start = 3. * tube.radius, end = 4.5 * tube.radius;
  const Cloud::Ptr cloud = sampleTube(tube, 90000, 0.001 * tube.radius, 29, nullptr, start, end, 0.1 * tube.radius);
  Pipeline run(cloud, tube.axis(tube.radius / 10.));
  // At the paper's scale of 8 h the features sit within half a spacing of the edge; the default
  // 12 h (kGraphRadiusSpacings), chosen for thin bands, spreads them to 0.6 h (median) and 1.5 h
  // (90 %) and is not what this measures.
  const double h = run.rsc.getProfiles()->point_spacing;
  ASSERT_GT(h, 0.);
  run.dg.setRadiusSearch(8. * h);
  run.dg.compute(run.alpha);
  ASSERT_EQ(run.alpha.size(), cloud->size());
  const double r = run.dg.getUsedRadius();
  // In every strip, the boundary feature near each true edge: the alpha^2-weighted centre of the
  // graph within r of it (a step gives two peaks, at its foot and at its top, either side of it).
  std::vector<double> offsets[2], peaks, flat;
  for (const auto& graph : run.dg.getStripGraphs())
  {
    ASSERT_EQ(graph.alpha.size(), graph.l.size());
    for (int e = 0; e < 2; ++e)
    {
      const double edge = e == 0 ? start : end;
      double weight = 0., moment = 0., peak = 0.;
      for (std::size_t k = 0; k < graph.size(); ++k)
        if (std::abs(graph.l[k] - edge) < r && std::isfinite(graph.alpha[k]))
        {
          const double w = double(graph.alpha[k]) * graph.alpha[k];
          weight += w;
          moment += w * graph.l[k];
          peak = std::max(peak, double(graph.alpha[k]));
        }
      ASSERT_GT(weight, 0.);
      offsets[e].push_back(std::abs(moment / weight - edge));
      peaks.push_back(peak);
    }
    for (std::size_t k = 0; k < graph.size(); ++k)
      if (std::isfinite(graph.alpha[k]) && std::abs(graph.l[k] - start) > 2. * r && std::abs(graph.l[k] - end) > 2. * r)
        flat.push_back(graph.alpha[k]);
  }
  for (auto& o : offsets)
  {
    std::sort(o.begin(), o.end());
    RecordProperty(&o == &offsets[0] ? "start_offset_median_p90_over_h" : "end_offset_median_p90_over_h",
                   std::to_string(o[o.size() / 2] / h) + " " + std::to_string(o[o.size() * 9 / 10] / h));
    EXPECT_LT(o[o.size() / 2], 0.5 * h);  // median strip
    EXPECT_LT(o[o.size() * 9 / 10], h);   // 90 % of the strips within one point spacing
  }
  // The features stand well above the flat parts of the graphs.
  std::sort(peaks.begin(), peaks.end());
  std::sort(flat.begin(), flat.end());
  EXPECT_GT(peaks[peaks.size() / 10], 3. * flat[flat.size() * 99 / 100]);
}

TEST(DifferentiationGraph, IndicesSelectOutputAndResultDoesNotDependOnThem)
{
  Tube tube;
  const Cloud::Ptr cloud = sampleTube(tube, 10000, 0.005, 31);
  Pipeline full(cloud, tube.axis(0.1));
  pcl::IndicesPtr subset(new pcl::Indices);
  for (int k = 0; k < static_cast<int>(cloud->size()); k += 3)
    subset->push_back(k);
  DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> dg;
  dg.setInputCloud(cloud);
  dg.setIndices(subset);
  dg.setProfiles(full.rsc.getProfiles());
  AlphaCloud alpha;
  dg.compute(alpha);
  ASSERT_EQ(alpha.size(), subset->size());
  for (std::size_t k = 0; k < subset->size(); ++k)
  {
    const auto& expected = full.alpha[(*subset)[k]];
    EXPECT_TRUE(alpha[k].alpha_u == expected.alpha_u || (std::isnan(alpha[k].alpha_u) && std::isnan(expected.alpha_u)));
    EXPECT_TRUE(alpha[k].alpha_v == expected.alpha_v || (std::isnan(alpha[k].alpha_v) && std::isnan(expected.alpha_v)));
  }
  // The classification on a subset: entry k for point subset[k], same values as on the full cloud
  // (the spacing is given, so that the sector count is the same).
  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  rsc.setInputCloud(cloud);
  rsc.setIndices(subset);
  rsc.setAxis(tube.axis(0.1));
  rsc.setPointSpacing(full.rsc.getProfiles()->point_spacing);
  SurfaceCloud surface;
  rsc.compute(surface);
  ASSERT_EQ(surface.size(), subset->size());
  for (std::size_t k = 0; k < subset->size(); ++k)
  {
    EXPECT_EQ(surface[k].ring, full.surface[(*subset)[k]].ring);
    EXPECT_EQ(surface[k].sector, full.surface[(*subset)[k]].sector);
    EXPECT_EQ(surface[k].v_l, full.surface[(*subset)[k]].v_l);
  }
}

#ifdef _OPENMP
TEST(DifferentiationGraph, SameResultForAnyThreadCount)
{
  Tube tube;
  const Cloud::Ptr cloud = sampleTube(tube, 20000, 0.01, 37);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  Pipeline one(cloud, tube.axis(0.1));
  omp_set_num_threads(std::max(2, threads));
  Pipeline many(cloud, tube.axis(0.1));
  omp_set_num_threads(threads);
  ASSERT_EQ(one.alpha.size(), many.alpha.size());
  for (std::size_t k = 0; k < one.alpha.size(); ++k)
  {
    EXPECT_EQ(std::memcmp(&one.alpha[k].alpha_u, &many.alpha[k].alpha_u, sizeof(float)), 0) << k;
    EXPECT_EQ(std::memcmp(&one.alpha[k].alpha_v, &many.alpha[k].alpha_v, sizeof(float)), 0) << k;
  }
}
#endif

TEST(RectangularSurface, ProfilesRebuiltFromTheSurfaceCloudMatch)
{
  // A user holding only the per-point classification (e.g. read from a PCD) and the ring periods
  // gets the same profiles as the classification object's.
  Tube tube;
  const Cloud::Ptr cloud = sampleTube(tube, 5000, 0.01, 41);
  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  const SurfaceCloud surface = classify(rsc, cloud, tube.axis(0.1));
  std::vector<double> periods;
  for (std::size_t i = 0; i < rsc.getRingCount(); ++i)
    periods.push_back(rsc.getRingPeriod(i));
  pcl_decoration::RectangularSurfaceProfiles rebuilt;
  ASSERT_TRUE(pcl_decoration::makeRectangularSurfaceProfiles(surface, {}, periods,
                                                             static_cast<int>(rsc.getStripCount()), rebuilt));
  const auto& original = *rsc.getProfiles();
  ASSERT_EQ(rebuilt.rings.size(), original.rings.size());
  ASSERT_EQ(rebuilt.strips.size(), original.strips.size());
  for (std::size_t i = 0; i < rebuilt.rings.size(); ++i)
  {
    EXPECT_EQ(rebuilt.rings[i].indices, original.rings[i].indices);
    EXPECT_EQ(rebuilt.rings[i].l, original.rings[i].l);
    EXPECT_EQ(rebuilt.rings[i].period, original.rings[i].period);
  }
  for (std::size_t j = 0; j < rebuilt.strips.size(); ++j)
  {
    EXPECT_EQ(rebuilt.strips[j].indices, original.strips[j].indices);
    EXPECT_EQ(rebuilt.strips[j].d, original.strips[j].d);
  }
  // Too few ring periods for the rings named: refused, output untouched.
  pcl_decoration::RectangularSurfaceProfiles refused;
  periods.resize(3);
  EXPECT_FALSE(pcl_decoration::makeRectangularSurfaceProfiles(surface, {}, periods, 0, refused));
  EXPECT_TRUE(refused.rings.empty());
}

TEST(LimbChart, AnalyticCoordinatesAndNearestSamplesOnABentCylinder)
{
  // The chart of a bent tube against its own analytic (s, theta, r) and the brute-force nearest
  // axis sample; the points not among the indices, and the non-finite ones, are not charted.
  Tube tube;
  tube.radius = 0.04;
  tube.length = 8. * tube.radius;
  tube.kappa = 1. / (6. * tube.radius);
  tube.roll = 0.3;
  std::vector<Truth> truth;
  const Cloud::Ptr cloud = sampleTube(tube, 20000, 0., 43, &truth);
  (*cloud)[7].x = std::numeric_limits<float>::quiet_NaN();
  const AxisCloud::Ptr axis = tube.axis(tube.radius / 10.);
  pcl::Indices indices;
  for (std::size_t k = 0; k < cloud->size(); ++k)
    if (k % 10 != 3)  // every tenth point left out
      indices.push_back(static_cast<pcl::index_t>(k));
  pcl_decoration::LimbChart chart;
  ASSERT_TRUE(chart.compute(*cloud, indices, axis)) << chart.getErrorMessage();
  EXPECT_EQ(chart.getAxis(), axis);
  ASSERT_EQ(chart.getCloudSize(), cloud->size());
  ASSERT_TRUE(chart.hasCoordinates());
  const double R = tube.radius;
  double worst_s = 0., worst_theta = 0., worst_r = 0.;
  for (std::size_t k = 0; k < cloud->size(); ++k)
  {
    const auto index = static_cast<pcl::index_t>(k);
    if (k % 10 == 3 || k == 7)
    {
      EXPECT_FALSE(chart.contains(index)) << k;
      EXPECT_EQ(chart.getNearestSample(index), -1) << k;
      EXPECT_FALSE(chart.getCoordinates(index).allFinite()) << k;
      continue;
    }
    ASSERT_TRUE(chart.contains(index)) << k;
    const Eigen::Vector3d p = (*cloud)[k].getVector3fMap().cast<double>();
    int nearest = 0;
    for (std::size_t i = 1; i < axis->size(); ++i)
      if (((*axis)[i].getVector3fMap().cast<double>() - p).squaredNorm() <
          ((*axis)[nearest].getVector3fMap().cast<double>() - p).squaredNorm())
        nearest = static_cast<int>(i);
    EXPECT_EQ(chart.getNearestSample(index), nearest) << k;
    const Eigen::Vector3f c = chart.getCoordinates(index);
    worst_s = std::max(worst_s, std::abs(c(0) - truth[k].s));
    worst_theta = std::max(worst_theta, circularDifference(c(1), truth[k].theta, 2. * M_PI));
    worst_r = std::max(worst_r, std::abs(c(2) - truth[k].rho));
  }
  EXPECT_LT(worst_s, 0.01 * R);
  EXPECT_LT(worst_theta, 0.01);
  EXPECT_LT(worst_r, 0.01 * R);
  // h: the median nearest distance of the charted points, as estimatePointSpacing measures it.
  EXPECT_EQ(chart.getPointSpacing(), pcl_decoration::estimatePointSpacing<pcl::PointXYZ>(cloud, indices));
}

TEST(LimbChart, BadAxesAreRefusedInOneLineAndTheClassificationReadsTheChart)
{
  Tube tube;
  const Cloud::Ptr cloud = sampleTube(tube, 5000, 0.01, 47);
  pcl_decoration::LimbChart chart;
  const AxisCloud::Ptr one(new AxisCloud);
  one->push_back(tube.axis(0.1)->front());
  EXPECT_FALSE(chart.compute(*cloud, one));
  EXPECT_EQ(chart.getErrorMessage(), "The axis needs at least two samples (has 1).");
  EXPECT_EQ(chart.getCloudSize(), 0u);
  const AxisCloud::Ptr broken = tube.axis(0.1);
  (*broken)[5].y = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(chart.compute(*cloud, broken));
  EXPECT_EQ(chart.getErrorMessage(), "Axis sample 5 is not finite.");
  // Without tangents: the nearest samples alone.
  const AxisCloud::Ptr bare = tube.axis(0.1);
  for (AxisPoint& a : *bare)
    std::fill(a.tangent, a.tangent + 3, std::numeric_limits<float>::quiet_NaN());
  ASSERT_TRUE(chart.compute(*cloud, bare));
  EXPECT_FALSE(chart.hasCoordinates());
  EXPECT_GE(chart.getNearestSample(0), 0);
  EXPECT_FALSE(chart.getCoordinates(0).allFinite());

  // The classification given a chart is the classification that charts its own points; a chart
  // of another cloud, or of another axis, is refused in one line.
  const AxisCloud::Ptr axis = tube.axis(0.1);
  const pcl_decoration::LimbChart::Ptr shared(new pcl_decoration::LimbChart);
  ASSERT_TRUE(shared->compute(*cloud, axis));
  RectangularSurfaceClassification<pcl::PointXYZ> own, given;
  const SurfaceCloud expected = classify(own, cloud, axis);
  given.setInputCloud(cloud);
  given.setLimbChart(shared);
  SurfaceCloud surface;
  given.compute(surface);
  ASSERT_EQ(surface.size(), expected.size());
  const auto bits = [](float x) {
    std::uint32_t b;
    std::memcpy(&b, &x, sizeof(b));
    return b;
  };
  for (std::size_t k = 0; k < surface.size(); ++k)
  {
    const RectangularSurfacePoint &a = surface[k], &b = expected[k];
    EXPECT_EQ(a.ring, b.ring) << k;
    EXPECT_EQ(a.sector, b.sector) << k;
    for (const auto field : {&RectangularSurfacePoint::u_l, &RectangularSurfacePoint::u_d,
                             &RectangularSurfacePoint::v_l, &RectangularSurfacePoint::v_d})
      EXPECT_EQ(bits(a.*field), bits(b.*field)) << k;
  }
  given.setAxis(tube.axis(0.1));
  given.compute(surface);
  EXPECT_TRUE(surface.empty());
  EXPECT_EQ(given.getErrorMessage(), "the limb chart is of another axis than the one set");
  given.setAxis(nullptr);
  const Cloud::Ptr fewer(new Cloud);
  fewer->insert(fewer->end(), cloud->begin(), cloud->begin() + 100);
  given.setInputCloud(fewer);
  given.compute(surface);
  EXPECT_TRUE(surface.empty());
  EXPECT_EQ(given.getErrorMessage(), "the limb chart is of a cloud of 5000 points, not 100");
}
