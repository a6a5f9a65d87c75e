/**
 * \file test_synthetic_limb.cpp
 * \brief Tests of the synthetic decorated-limb generator (docs/design.md §5) against analytic geometry,
 *        invariants and independent computations (finite differences, Pappus' area theorem), and
 *        of the graft of its decorations onto limb meshes (LimbGraft): a meshed cylinder, whose
 *        bare surface is known exactly, and a real bare limb of the shared data.
 */

#include <pcl_decoration/io.h>
#include <pcl_decoration/limb_graft.h>
#include <pcl_decoration/synthetic_limb.h>

#include "test_support.h"

#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>

using pcl_decoration::AxisPoint;
using pcl_decoration::BandDecoration;
using pcl_decoration::BeadRowDecoration;
using pcl_decoration::StrandDecoration;
using pcl_decoration::SyntheticLimb;
using pcl_decoration::SyntheticLimbParameters;

namespace
{
constexpr double kPi = 3.14159265358979323846;

/** A limb with one of each decoration, each covering several per cent of the surface. */
SyntheticLimbParameters
mixedLimb()
{
  SyntheticLimbParameters p;
  p.length = 5.;
  p.radius_profile = {1.0, 1.1, 0.9};
  p.bend = 0.4;
  p.ellipse_ratio = 0.85;
  BandDecoration band;
  band.position = 0.2;
  band.width = 1.0;
  band.height = 0.15;
  band.bevel = 0.15;
  band.ornament_amplitude = 0.3;
  band.ornament_count = 6;
  band.gap = 0.6;
  band.gap_center = 1.;
  p.bands.push_back(band);
  StrandDecoration strand;
  strand.width = 0.3;
  strand.height = 0.15;
  strand.paths.push_back({{0.4, 0.}, {0.5, 3.}, {0.6, 6.}, {0.65, 9.}});
  strand.paths.push_back({{0.5, 3.}, {0.62, 3.5}});
  p.strands.push_back(strand);
  BeadRowDecoration beads;
  beads.path = {{0.85, 0.}, {0.85, 2. * kPi}};
  beads.count = 16;
  beads.bead_radius = 0.3;
  beads.height = 0.15;
  p.bead_rows.push_back(beads);
  p.noise = 0.;
  p.point_count = 400000;
  return p;
}

std::map<std::uint32_t, std::size_t>
labelCounts(const pcl::PointCloud<pcl::PointXYZL>& cloud)
{
  std::map<std::uint32_t, std::size_t> counts;
  for (const auto& p : cloud)
    ++counts[p.label];
  return counts;
}

/** Outward unit normal by central differences of the public surfacePoint (independent of the
 *  generator's own derivatives), oriented away from the nearest true-axis sample. */
Eigen::Vector3d
finiteDifferenceNormal(const SyntheticLimb& limb, double s, double theta, const pcl::PointCloud<AxisPoint>& axis)
{
  const double h = 1e-5 * limb.meanRadius();
  const Eigen::Vector3d Ps = limb.surfacePoint(s + h, theta) - limb.surfacePoint(s - h, theta);
  const Eigen::Vector3d Pt = limb.surfacePoint(s, theta + 1e-5) - limb.surfacePoint(s, theta - 1e-5);
  Eigen::Vector3d n = Ps.cross(Pt).normalized();
  const Eigen::Vector3d P = limb.surfacePoint(s, theta);
  double best = 1e300;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const AxisPoint& a : axis)
  {
    const double d = (a.getVector3fMap().cast<double>() - P).squaredNorm();
    if (d < best)
    {
      best = d;
      centre = a.getVector3fMap().cast<double>();
    }
  }
  return n.dot(P - centre) < 0. ? Eigen::Vector3d(-n) : n;
}
}  // namespace

TEST(SyntheticLimb, LabelFractionsMatchAnalyticAreas)
{
  const SyntheticLimb limb(mixedLimb());
  ASSERT_EQ(limb.partCount(), 3u);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);
  ASSERT_EQ(cloud.size(), 400000u);
  const auto counts = labelCounts(cloud);
  double area_sum = 0.;
  for (std::uint32_t k = 0; k <= 3; ++k)
  {
    const double expected = limb.labelArea(k) / limb.totalArea();
    const double measured = static_cast<double>(counts.count(k) ? counts.at(k) : 0) / cloud.size();
    // Every part covers > 4 % of the surface: > 16000 points, a binomial spread below 0.8 %.
    EXPECT_GT(expected, 0.04) << "label " << k;
    EXPECT_NEAR(measured / expected, 1., 0.02) << "label " << k;
    area_sum += limb.labelArea(k);
  }
  EXPECT_NEAR(area_sum, limb.totalArea(), 1e-9 * limb.totalArea());
}

TEST(SyntheticLimb, SteepFlanksAreSampledByArea)
{
  // A straight circular tube with a strand and a row of beads, whose flanks are steep (slopes up
  // to 5): the share of points below and above half height must follow the area, integrated
  // here independently from the public surfacePoint on a fine grid.
  SyntheticLimbParameters p;
  p.length = 4.;
  p.noise = 0.;
  p.point_count = 400000;
  StrandDecoration strand;
  strand.width = 0.3;
  strand.height = 0.15;
  strand.paths.push_back({{0.2, 1.}, {0.8, 1.}});
  p.strands.push_back(strand);
  BeadRowDecoration beads;
  beads.path = {{0.1, 4.}, {0.9, 4.}};
  beads.count = 8;
  beads.bead_radius = 0.2;
  beads.height = 0.15;
  p.bead_rows.push_back(beads);
  const SyntheticLimb limb(p);
  const double R = limb.meanRadius(), L = limb.centrelineLength();
  const double half = 0.075 * R, floor_height = 1e-4 * R;

  // Independent area integration over the two decorated windows (the rest is a plain cylinder).
  double window_plain = 0., window_area = 0., low_area = 0., high_area = 0.;
  auto integrate = [&](double s0, double s1, double t0, double t1, int ns, int nt) {
    const double ds = (s1 - s0) / ns, dt = (t1 - t0) / nt;
    window_plain += (s1 - s0) * (t1 - t0) * R;
    for (int i = 0; i < ns; ++i)
      for (int j = 0; j < nt; ++j)
      {
        const double s = s0 + (i + 0.5) * ds, t = t0 + (j + 0.5) * dt;
        const Eigen::Vector3d Ps = limb.surfacePoint(s + 0.5 * ds, t) - limb.surfacePoint(s - 0.5 * ds, t);
        const Eigen::Vector3d Pt = limb.surfacePoint(s, t + 0.5 * dt) - limb.surfacePoint(s, t - 0.5 * dt);
        const double area = Ps.cross(Pt).norm();
        const double h = limb.decorationHeight(s, t);
        window_area += area;
        low_area += (h > floor_height && h < half) ? area : 0.;
        high_area += h >= half ? area : 0.;
      }
  };
  integrate(0.15 * L, 0.85 * L, 1. - 0.25, 1. + 0.25, 280, 1000);  // the strand (uniform along s)
  integrate(0.05 * L, 0.95 * L, 4. - 0.25, 4. + 0.25, 1800, 500);  // the beads
  const double total = 2. * kPi * R * L - window_plain + window_area;

  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);
  pcl::PointCloud<AxisPoint> axis;
  limb.centreline(axis);
  const Eigen::Vector3d a = axis.front().getVector3fMap().cast<double>();
  const Eigen::Vector3d u = (axis.back().getVector3fMap().cast<double>() - a).normalized();
  std::size_t low = 0, high = 0;
  for (const auto& q : cloud)
  {
    const Eigen::Vector3d d = q.getVector3fMap().cast<double>() - a;
    const double h = (d - d.dot(u) * u).norm() - R;  // height above the cylinder
    low += (h > floor_height && h < half) ? 1 : 0;
    high += h >= half ? 1 : 0;
  }
  // About 14000 and 16000 points: binomial spreads near 0.85 %.
  EXPECT_GT(low, 8000u);
  EXPECT_GT(high, 8000u);
  EXPECT_NEAR(static_cast<double>(low) / cloud.size() / (low_area / total), 1., 0.03);
  EXPECT_NEAR(static_cast<double>(high) / cloud.size() / (high_area / total), 1., 0.03);
}

TEST(SyntheticLimb, TotalAreaOfATubeFollowsPappus)
{
  // A bent tube of constant circular section: area 2 pi R L (Pappus), whatever the bend.
  SyntheticLimbParameters p;
  p.length = 6.;
  p.bend = 0.8;
  p.radius = 2.5;
  const SyntheticLimb limb(p);
  const double R = limb.meanRadius();
  EXPECT_NEAR(limb.totalArea() / (2. * kPi * R * limb.centrelineLength()), 1., 1e-3);
  EXPECT_EQ(limb.labelArea(0), limb.totalArea());
}

TEST(SyntheticLimb, SameSeedSameCloudOtherSeedOtherCloud)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("elliptic");
  p.point_count = 20000;
  pcl::PointCloud<pcl::PointXYZL> a, b, c;
  SyntheticLimb(p).generate(a);
  SyntheticLimb(p).generate(b);
  p.seed = 2;
  SyntheticLimb(p).generate(c);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  std::size_t same_as_other_seed = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(a[i].getVector3fMap(), b[i].getVector3fMap()) << i;
    EXPECT_EQ(a[i].label, b[i].label) << i;
    same_as_other_seed += (a[i].getVector3fMap() == c[i].getVector3fMap()) ? 1 : 0;
  }
  EXPECT_EQ(same_as_other_seed, 0u);
}

TEST(SyntheticLimb, UnitsScaleExactly)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  p.point_count = 20000;
  pcl::PointCloud<pcl::PointXYZL> cm, mm, m;
  SyntheticLimb(p).generate(cm);
  p.units = "mm";
  const SyntheticLimb limb_mm(p);
  limb_mm.generate(mm);
  p.units = "m";
  SyntheticLimb(p).generate(m);
  EXPECT_DOUBLE_EQ(limb_mm.meanRadius(), 10. * p.radius);
  ASSERT_EQ(cm.size(), mm.size());
  ASSERT_EQ(cm.size(), m.size());
  for (std::size_t i = 0; i < cm.size(); ++i)
  {
    const Eigen::Vector3f x = cm[i].getVector3fMap();
    const float tolerance = 1e-6f * (1.f + x.norm());
    EXPECT_LT((mm[i].getVector3fMap() / 10.f - x).norm(), tolerance) << i;
    EXPECT_LT((m[i].getVector3fMap() * 100.f - x).norm(), tolerance) << i;
    EXPECT_EQ(cm[i].label, mm[i].label);
    EXPECT_EQ(cm[i].label, m[i].label);
  }
}

TEST(SyntheticLimb, PresetsHaveTheirDecorations)
{
  const std::vector<std::string> names = SyntheticLimbParameters::presetNames();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()),
            (std::set<std::string>{"arm", "thin_bands", "beads", "elliptic", "plain", "fork"}));
  EXPECT_THROW(SyntheticLimbParameters::preset("no_such_preset"), std::invalid_argument);
  for (const std::string& name : names)
  {
    SyntheticLimbParameters p = SyntheticLimbParameters::preset(name);
    EXPECT_EQ(p.point_count, 90000u) << name;
    p.point_count = 20000;
    const SyntheticLimb limb(p);
    pcl::PointCloud<pcl::PointXYZL> cloud;
    limb.generate(cloud);
    const auto counts = labelCounts(cloud);
    // Every part shows up with a fair share of points, and no other label does.
    EXPECT_EQ(counts.size(), limb.partCount() + 1) << name;
    for (std::uint32_t k = 1; k <= limb.partCount(); ++k)
      EXPECT_GT(counts.count(k) ? counts.at(k) : 0, 100u) << name << " label " << k;
    for (const BandDecoration& band : p.bands)
    {
      EXPECT_GE(band.height, 0.05) << name;
      EXPECT_LE(band.height, 0.2) << name;
    }
    for (const StrandDecoration& strand : p.strands)
    {
      EXPECT_GE(strand.width, 0.15) << name;
      EXPECT_LE(strand.width, 0.3) << name;
    }
  }
  const SyntheticLimbParameters arm = SyntheticLimbParameters::preset("arm");
  ASSERT_EQ(arm.bands.size(), 1u);
  EXPECT_GT(arm.bands[0].ornament_amplitude, 0.);
  ASSERT_EQ(arm.strands.size(), 1u);
  EXPECT_GE(arm.strands[0].paths.size(), 2u);  // branched
  EXPECT_GT(arm.bend, 0.3);
  EXPECT_GT(arm.stray_fraction, 0.);
  EXPECT_NEAR(arm.noise, 0.01, 1e-12);
  const SyntheticLimbParameters thin = SyntheticLimbParameters::preset("thin_bands");
  EXPECT_GE(thin.bands.size(), 2u);
  EXPECT_LE(thin.bands.size(), 3u);
  for (const BandDecoration& band : thin.bands)
    EXPECT_LE(band.height, 0.08);
  EXPECT_EQ(SyntheticLimbParameters::preset("beads").bead_rows.size(), 1u);
  const SyntheticLimbParameters elliptic = SyntheticLimbParameters::preset("elliptic");
  EXPECT_NEAR(elliptic.ellipse_ratio, 0.75, 0.05);
  EXPECT_GT(elliptic.density_variation, 0.);
  EXPECT_GT(elliptic.overlap_fraction, 0.);
  EXPECT_FALSE(elliptic.holes.empty());
  EXPECT_EQ(SyntheticLimb(SyntheticLimbParameters::preset("plain")).partCount(), 0u);
  EXPECT_EQ(SyntheticLimbParameters::preset("fork").branches.size(), 1u);
}

TEST(SyntheticLimb, BadParametersThrow)
{
  SyntheticLimbParameters p;
  p.units = "inch";
  EXPECT_THROW(SyntheticLimb{p}, std::invalid_argument);
  p = SyntheticLimbParameters();
  p.length = -1.;
  EXPECT_THROW(SyntheticLimb{p}, std::invalid_argument);
  p = SyntheticLimbParameters();
  p.length = 4.;
  p.bend = 6.;  // the tube would fold over itself
  EXPECT_THROW(SyntheticLimb{p}, std::invalid_argument);
  p = SyntheticLimbParameters();
  p.strands.push_back(StrandDecoration());  // no path
  EXPECT_THROW(SyntheticLimb{p}, std::invalid_argument);
  // A hole over the whole limb: an error message and an empty cloud, no endless sampling.
  p = SyntheticLimbParameters();
  p.holes.push_back({0.5, 0., 100.});
  pcl::PointCloud<pcl::PointXYZL> cloud;
  cloud.resize(3);
  SyntheticLimb(p).generate(cloud);
  EXPECT_TRUE(cloud.empty());
}

TEST(SyntheticLimb, CentrelineIsAtTheLocalRadius)
{
  SyntheticLimbParameters p;
  p.length = 6.;
  p.bend = 0.5;
  p.radius_profile = {1.0, 1.1, 0.95};
  p.noise = 0.;
  p.point_count = 3000;
  const SyntheticLimb limb(p);
  pcl::PointCloud<AxisPoint> axis;
  limb.centreline(axis, 0.02 * limb.meanRadius());
  ASSERT_GT(axis.size(), 200u);
  EXPECT_NEAR(axis.back().arc_length, limb.centrelineLength(), 1e-4 * limb.centrelineLength());
  for (std::size_t i = 0; i < axis.size(); ++i)
  {
    const Eigen::Vector3f T(axis[i].tangent), N(axis[i].normal), B(axis[i].binormal);
    EXPECT_NEAR(T.norm(), 1.f, 1e-5f);
    EXPECT_NEAR(N.dot(T), 0.f, 1e-5f);
    EXPECT_LT((B - N.cross(T)).norm(), 1e-5f);
    if (i + 1 < axis.size())
    {  // the tangent is the direction of travel
      const Eigen::Vector3f d = axis[i + 1].getVector3fMap() - axis[i].getVector3fMap();
      EXPECT_GT(d.normalized().dot(T), 0.9999f);
      EXPECT_NEAR(d.norm(), axis[i + 1].arc_length - axis[i].arc_length, 1e-4f * limb.meanRadius());
    }
  }
  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);
  const double R = limb.meanRadius();
  for (const auto& q : cloud)
  {
    const Eigen::Vector3f x = q.getVector3fMap();
    std::size_t best = 0;
    for (std::size_t i = 1; i < axis.size(); ++i)
      if ((axis[i].getVector3fMap() - x).squaredNorm() < (axis[best].getVector3fMap() - x).squaredNorm())
        best = i;
    const Eigen::Vector3f d = x - axis[best].getVector3fMap();
    const Eigen::Vector3f T(axis[best].tangent);
    EXPECT_NEAR((d - d.dot(T) * T).norm(), axis[best].radius, 3e-3 * R);
  }
}

TEST(SyntheticLimb, NearestSurfacePointFindsTheFoot)
{
  const SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  const SyntheticLimb limb(p);
  const double R = limb.meanRadius(), L = limb.centrelineLength();
  pcl::PointCloud<AxisPoint> axis;
  limb.centreline(axis, 0.02 * R);
  // Points on the surface (background, bracelet, cord, anywhere): their own foot.
  for (int i = 0; i < 200; ++i)
  {
    const double s = L * (i + 0.5) / 200., theta = 2. * kPi * std::fmod(i * 0.618034, 1.);
    const Eigen::Vector3d P = limb.surfacePoint(s, theta);
    const pcl_decoration::SurfaceSample foot = limb.nearestSurfacePoint(P);
    EXPECT_LT(foot.distance, 1e-6 * R) << s << " " << theta;
    EXPECT_LT((foot.point - P).norm(), 1e-6 * R);
    EXPECT_EQ(foot.label, limb.labelAt(s, theta));
  }
  // Displaced along the (finite-difference) normal from smooth spots: background far from any
  // decoration, and the bracelet's top.
  const double band_s = p.bands[0].position * L;
  std::vector<Eigen::Vector2d> spots;
  for (int i = 0; i < 40; ++i)
  {
    const double theta = 2. * kPi * i / 40.;
    spots.emplace_back(band_s, theta);
    spots.emplace_back(0.9 * L, theta);
    spots.emplace_back(0.42 * L, theta);
  }
  for (const Eigen::Vector2d& st : spots)
  {
    const Eigen::Vector3d P = limb.surfacePoint(st.x(), st.y());
    const Eigen::Vector3d n = finiteDifferenceNormal(limb, st.x(), st.y(), axis);
    const pcl_decoration::SurfaceSample foot = limb.nearestSurfacePoint(P + 0.03 * R * n);
    EXPECT_LT((foot.point - P).norm(), 1e-4 * R) << st.transpose();
    EXPECT_NEAR(foot.distance, 0.03 * R, 1e-5 * R);
    EXPECT_NEAR(foot.s, st.x(), 1e-4 * R);
  }
}

TEST(SyntheticLimb, DistanceToBackground)
{
  const SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  const SyntheticLimb limb(p);
  const double R = limb.meanRadius(), L = limb.centrelineLength();
  const BandDecoration& band = p.bands[0];
  for (int i = 0; i < 60; ++i)
  {
    const double theta = 2. * kPi * i / 60.;
    // The background under the bracelet, and points of the background away from decorations.
    EXPECT_LT(limb.distanceToBackground(limb.backgroundPoint(band.position * L, theta)), 1e-6 * R);
    EXPECT_LT(limb.distanceToBackground(limb.surfacePoint(0.9 * L, theta)), 1e-6 * R);
    EXPECT_EQ(limb.decorationHeight(0.9 * L, theta), 0.);
    // The bracelet's top stands its (ornamented) height above the background.
    const double height = band.height * (1. + band.ornament_amplitude * std::cos(band.ornament_count * theta)) * R;
    EXPECT_NEAR(limb.decorationHeight(band.position * L, theta), height, 1e-9 * R);
    EXPECT_NEAR(limb.distanceToBackground(limb.surfacePoint(band.position * L, theta)), height, 0.01 * height);
  }
}

TEST(SyntheticLimb, LabellingFloor)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  pcl::PointCloud<pcl::PointXYZL> cloud;
  {
    const SyntheticLimb limb(p);
    limb.generate(cloud);
    const double floor = limb.labellingFloor(cloud);
    EXPECT_GT(floor, 0.01);
    EXPECT_LT(floor, 0.15);
  }
  p.noise = 0.;
  p.stray_fraction = 0.;
  p.point_count = 30000;
  const SyntheticLimb limb(p);
  limb.generate(cloud);
  EXPECT_EQ(limb.labellingFloor(cloud), 0.);
}

// ---------------------------------------------------------------------------------------------
// LimbGraft: decorations grafted onto a mesh.

namespace
{
using pcl_decoration::LimbGraft;
using pcl_decoration::LimbGraftParameters;

/** An open cylinder of radius 1 along z over [0, 8] (both ends cut), \a around x \a along quads
 *  split into triangles: its facets lie within 1 - cos(pi / around) (7.5e-5) of the true cylinder. */
pcl::PolygonMesh
meshedCylinder(int around = 256, int along = 160)
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  for (int i = 0; i <= along; ++i)
    for (int j = 0; j < around; ++j)
    {
      const double a = 2. * kPi * j / around;
      vertices.push_back(pcl::PointXYZ(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)),
                                       static_cast<float>(8. * i / along)));
    }
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2(vertices, mesh.cloud);
  for (int i = 0; i < along; ++i)
    for (int j = 0; j < around; ++j)
    {
      const auto v = [around](int row, int column) {
        return static_cast<pcl::index_t>(row * around + (column % around));
      };
      pcl::Vertices lower, upper;
      lower.vertices = {v(i, j), v(i, j + 1), v(i + 1, j + 1)};
      upper.vertices = {v(i, j), v(i + 1, j + 1), v(i + 1, j)};
      mesh.polygons.push_back(lower);
      mesh.polygons.push_back(upper);
    }
  return mesh;
}

/** A unit sphere of 40 x 40 quads (no limb: no medial axis). */
pcl::PolygonMesh
meshedSphere()
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  const int n = 40;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < n; ++j)
      vertices.push_back(pcl::PointXYZ(static_cast<float>(std::sin(kPi * i / n) * std::cos(2. * kPi * j / n)),
                                       static_cast<float>(std::sin(kPi * i / n) * std::sin(2. * kPi * j / n)),
                                       static_cast<float>(std::cos(kPi * i / n))));
  pcl::PolygonMesh sphere;
  pcl::toPCLPointCloud2(vertices, sphere.cloud);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
    {
      pcl::Vertices a, b;
      a.vertices = {i * n + j, (i + 1) * n + j, i * n + (j + 1) % n};
      b.vertices = {i * n + (j + 1) % n, (i + 1) * n + j, (i + 1) * n + (j + 1) % n};
      sphere.polygons.push_back(a);
      sphere.polygons.push_back(b);
    }
  return sphere;
}

/** The shared Dancing Girl arm (docs/design.md §5 data), beside the source tree. */
std::string
realBareArm()
{
  return std::string(PCL_DECORATION_SOURCE_DIR) + "/../shared/data/real/plain/dancinggirl_arm.ply";
}

/** Exit status of pcl_decoration_synth with \a arguments; its stdout and stderr. */
int
runSynth(const std::string& arguments, const pcl_decoration_test::TempFolder& folder, std::string& out,
         std::string& err)
{
  const std::string command = "'" + pcl_decoration_test::toolPath("synth") + "' " + arguments + " >'" +
                              (folder / "stdout.txt") + "' 2>'" + (folder / "stderr.txt") + "'";
  const int status = std::system(command.c_str());
  const auto read = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  out = read(folder / "stdout.txt");
  err = read(folder / "stderr.txt");
  return status;
}

/** The chart of the tests that compare clouds with each other or check a bare surface: a fifth of
 *  the default sample, which any chart must pass (each chart is an axis on that many points and a
 *  probe of four times as many; the tests of the labels' heights and of the density keep the
 *  default). */
constexpr std::size_t kSmallChart = 10000;

/** A steep band (bevel slope 2: an area stretch of about 2.6 on its flanks), a cord and a ring of
 *  beads, no ornament, so each part's peak is its height; no noise. */
LimbGraftParameters
cylinderGraft()
{
  LimbGraftParameters p;
  BandDecoration band;
  band.position = 0.2;
  band.width = 0.8;
  band.height = 0.3;
  band.bevel = 0.15;
  p.bands.push_back(band);
  StrandDecoration cord;
  cord.paths = {{{0.45, 0.}, {0.6, kPi}}};
  cord.width = 0.3;
  cord.height = 0.12;
  p.strands.push_back(cord);
  BeadRowDecoration beads;
  beads.path = {{0.8, 0.}, {0.8, 2. * kPi}};
  beads.count = 10;
  beads.bead_radius = 0.25;
  beads.height = 0.15;
  p.bead_rows.push_back(beads);
  p.noise = 0.;
  p.point_count = 150000;
  return p;
}

/** Height of a point above the bare cylinder of radius 1 around the z axis. */
double
cylinderHeight(const pcl::PointXYZL& p)
{
  return std::hypot(p.x, p.y) - 1.;
}

bool
sameClouds(const pcl::PointCloud<pcl::PointXYZL>& a, const pcl::PointCloud<pcl::PointXYZL>& b)
{
  if (a.size() != b.size())
    return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(a[i].data, b[i].data, 3 * sizeof(float)) != 0 || a[i].label != b[i].label)
      return false;
  return true;
}

/** The mean number of other points within \a radius of the points of \a group. */
double
meanBallCount(const pcl::KdTreeFLANN<pcl::PointXYZL>& tree, const pcl::PointCloud<pcl::PointXYZL>& cloud,
              const std::vector<int>& group, double radius)
{
  pcl::Indices found;
  std::vector<float> distances;
  double sum = 0.;
  for (int i : group)
    sum += tree.radiusSearch(cloud[i], radius, found, distances) - 1;
  return group.empty() ? 0. : sum / static_cast<double>(group.size());
}
}  // namespace

TEST(LimbGraft, CylinderLabelsFollowTheDisplacement)
{
  const LimbGraft graft(meshedCylinder(), cylinderGraft());
  ASSERT_EQ(graft.partCount(), 3u);
  EXPECT_NEAR(graft.meanRadius(), 1., 0.02);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  graft.generate(cloud);
  ASSERT_EQ(cloud.size(), 150000u);

  // Each part's points stand above half its peak (peak = its height in units of the local
  // radius, about 1 here); the highest point of each part is its peak.
  const double peak[4] = {0., 0.3, 0.12, 0.15};
  double highest[4] = {0., 0., 0., 0.};
  std::size_t count[4] = {0, 0, 0, 0}, bare = 0, low = 0;
  for (const pcl::PointXYZL& p : cloud)
  {
    ASSERT_LE(p.label, 3u);
    const double h = cylinderHeight(p);
    ++count[p.label];
    highest[p.label] = std::max(highest[p.label], h);
    if (p.label > 0)
    {
      EXPECT_GT(h, 0.45 * peak[p.label]) << "label " << p.label << " at z " << p.z;
    }
    else
    {
      EXPECT_LT(h, 0.55 * peak[1]) << "background at z " << p.z;
      bare += h < 1e-3 ? 1 : 0;
    }
    // Nothing is displaced within about 1 R of the cylinder's cut ends.
    if (h > 1e-3)
    {
      EXPECT_GT(p.z, 0.9);
      EXPECT_LT(p.z, 7.1);
    }
    low += h < -1e-3 ? 1 : 0;
  }
  EXPECT_EQ(low, 0u) << "points inside the bare surface";
  EXPECT_GT(static_cast<double>(bare), 0.9 * static_cast<double>(count[0])) << "background off the bare surface";
  for (int k = 1; k <= 3; ++k)
  {
    EXPECT_GT(count[k], 1000u) << "part " << k;
    EXPECT_NEAR(highest[k], peak[k], 0.03 * peak[k]) << "part " << k;
  }
}

TEST(LimbGraft, CylinderDensityIsUniformOnTheDisplacedSurface)
{
  const LimbGraft graft(meshedCylinder(), cylinderGraft());
  pcl::PointCloud<pcl::PointXYZL> cloud;
  graft.generate(cloud);
  auto shared = std::make_shared<pcl::PointCloud<pcl::PointXYZL>>(cloud);
  pcl::KdTreeFLANN<pcl::PointXYZL> tree;
  tree.setInputCloud(shared);

  // Points per ball of radius r: the density times the surface's area in the ball, pi r^2 on any
  // plane however tilted. Groups, by the true geometry: the bare surface far from the parts, the
  // band's flat top and the middle of its steep flanks (slope 2), both well inside.
  const double r = 0.06;
  double band_top = 0.;
  for (const pcl::PointXYZL& p : cloud)
    if (p.label == 1)
      band_top = std::max(band_top, cylinderHeight(p));
  std::vector<int> background, top, flank;
  pcl::Indices found;
  std::vector<float> distances;
  for (int i = 0; i < static_cast<int>(cloud.size()); ++i)
  {
    const double h = cylinderHeight(cloud[i]);
    const bool inside = cloud[i].z > 1.5 && cloud[i].z < 6.5;
    if (h < 1e-4 && inside && i % 4 == 0)
    {
      tree.radiusSearch(cloud[i], 2. * r, found, distances);
      if (std::all_of(found.begin(), found.end(), [&](int j) { return cylinderHeight(cloud[j]) < 1e-4; }))
        background.push_back(i);
    }
    else if (cloud[i].label == 1 && h > 0.999 * band_top)
    {
      tree.radiusSearch(cloud[i], r, found, distances);
      if (std::all_of(found.begin(), found.end(), [&](int j) { return cylinderHeight(cloud[j]) > 0.999 * band_top; }))
        top.push_back(i);
    }
    else if (h > 0.3 * band_top && h < 0.7 * band_top && cloud[i].z < 4.)
      flank.push_back(i);
  }
  ASSERT_GT(background.size(), 2000u);
  ASSERT_GT(top.size(), 1000u);
  ASSERT_GT(flank.size(), 1000u);
  const double density = meanBallCount(tree, cloud, background, r);
  EXPECT_GT(density, 15.);
  // The displacement stretches the top by 1 + h (1.3) and the flanks by about 2.6: drawn by the
  // mesh's area alone, their densities would fall by those factors.
  EXPECT_NEAR(meanBallCount(tree, cloud, top, r) / density, 1., 0.06);
  EXPECT_NEAR(meanBallCount(tree, cloud, flank, r) / density, 1., 0.08);
}

TEST(LimbGraft, DeterministicForASeed)
{
  const pcl::PolygonMesh mesh = meshedCylinder(128, 80);
  LimbGraftParameters p = cylinderGraft();
  // Under the sanitizers a quarter of the points: the same parallel sampling, each run instrumented.
  p.point_count = pcl_decoration_test::sanitized() ? 5000 : 20000;
  p.chart_samples = kSmallChart;
  p.noise = 0.005;
  pcl::PointCloud<pcl::PointXYZL> first, second, one_thread, other_seed;
  LimbGraft(mesh, p).generate(first);
  LimbGraft(mesh, p).generate(second);
  EXPECT_TRUE(sameClouds(first, second));
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(threads > 1 ? 1 : 2);
  LimbGraft(mesh, p).generate(one_thread);
  omp_set_num_threads(threads);
  EXPECT_TRUE(sameClouds(first, one_thread));
#endif
  p.seed = 2;
  LimbGraft(mesh, p).generate(other_seed);
  ASSERT_EQ(other_seed.size(), first.size());
  EXPECT_FALSE(sameClouds(first, other_seed));
}

TEST(LimbGraft, FacesWithTheirOwnCornersGraftAsAWeldedMesh)
{
  // The same cylinder with every triangle's corners repeated (as STL and many exports give it):
  // the same triangles, the same normals at each position, so the same cloud.
  const pcl::PolygonMesh welded = meshedCylinder(128, 80);
  pcl::PointCloud<pcl::PointXYZ> vertices, corners;
  pcl::fromPCLPointCloud2(welded.cloud, vertices);
  pcl::PolygonMesh split;
  for (const pcl::Vertices& face : welded.polygons)
  {
    pcl::Vertices own;
    for (const pcl::index_t i : face.vertices)
    {
      own.vertices.push_back(static_cast<pcl::index_t>(corners.size()));
      corners.push_back(vertices[i]);
    }
    split.polygons.push_back(own);
  }
  pcl::toPCLPointCloud2(corners, split.cloud);
  LimbGraftParameters p = cylinderGraft();
  p.point_count = 20000;
  p.chart_samples = kSmallChart;
  pcl::PointCloud<pcl::PointXYZL> a, b;
  LimbGraft(welded, p).generate(a);
  LimbGraft(split, p).generate(b);
  EXPECT_TRUE(sameClouds(a, b));
}

TEST(LimbGraft, PlainIsTheBareSurfaceAllBackground)
{
  LimbGraftParameters p = LimbGraftParameters::plain();
  p.point_count = 20000;
  p.noise = 0.;
  p.chart_samples = kSmallChart;
  const LimbGraft graft(meshedCylinder(128, 80), p);
  EXPECT_EQ(graft.partCount(), 0u);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  graft.generate(cloud);
  ASSERT_EQ(cloud.size(), 20000u);
  for (const pcl::PointXYZL& q : cloud)
  {
    EXPECT_EQ(q.label, 0u);
    EXPECT_NEAR(cylinderHeight(q), 0., 1e-3);  // the 128 facets' sagitta is 3e-4
  }
  EXPECT_EQ(graft.labellingFloor(cloud), 0.);
}

TEST(LimbGraft, NotALimbThrows)
{
  pcl::PolygonMesh empty;
  EXPECT_THROW(LimbGraft(empty, LimbGraftParameters::standard()), std::invalid_argument);
  // A closed sphere has no medial axis.
  LimbGraftParameters bad = LimbGraftParameters::standard();
  bad.chart_samples = kSmallChart;
  EXPECT_THROW(LimbGraft(meshedSphere(), bad), std::invalid_argument);
  bad = LimbGraftParameters::standard();
  bad.noise = -1.;
  EXPECT_THROW(LimbGraft(meshedCylinder(64, 40), bad), std::invalid_argument);
  bad = LimbGraftParameters::standard();
  bad.chart_samples = 999;
  EXPECT_THROW(LimbGraft(meshedCylinder(64, 40), bad), std::invalid_argument);
  bad = LimbGraftParameters::standard();
  bad.chart_samples = kSmallChart;
  bad.end_margin = 4.;  // an 8 R limb less 4 R at each end leaves nothing to decorate
  EXPECT_THROW(LimbGraft(meshedCylinder(64, 40), bad), std::invalid_argument);
}

TEST(LimbGraft, RealBareLimb)
{
  const std::string path = realBareArm();
  pcl::PolygonMesh mesh;
  std::string error;
  ASSERT_TRUE(pcl_decoration::loadInputMesh(path, mesh, error)) << "the shared bare limbs are missing: " << error;

  LimbGraftParameters p = LimbGraftParameters::standard();
  p.point_count = 30000;
  p.noise = 0.;
  const LimbGraft graft(mesh, p);
  const double R = graft.meanRadius();
  pcl::PointCloud<pcl::PointXYZL> cloud;
  graft.generate(cloud);
  ASSERT_EQ(cloud.size(), 30000u);

  // Against a dense sample of the bare mesh by the library's plain mesh sampler: the decoration
  // stands off the bare surface (its lowest labelled point, half the cord's 0.1 R(s), at least
  // 0.03 R), most of the background lies on it.
  pcl::PointCloud<pcl::PointXYZ>::Ptr bare(new pcl::PointCloud<pcl::PointXYZ>);
  ASSERT_TRUE(pcl_decoration::sampleMeshSurface(mesh, 1000000, 7, *bare));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(bare);
  std::set<std::uint32_t> labels;
  std::size_t background = 0, on_surface = 0;
  pcl::Indices index;
  std::vector<float> distance;
  for (const pcl::PointXYZL& q : cloud)
  {
    labels.insert(q.label);
    pcl::PointXYZ x;
    x.getVector3fMap() = q.getVector3fMap();
    ASSERT_EQ(tree.nearestKSearch(x, 1, index, distance), 1);
    const double d = std::sqrt(distance[0]);
    if (q.label > 0)
      EXPECT_GT(d, 0.03 * R);
    else
    {
      ++background;
      on_surface += d < 0.01 * R ? 1 : 0;
    }
  }
  EXPECT_EQ(labels, (std::set<std::uint32_t>{0, 1, 2, 3, 4}));
  EXPECT_GT(static_cast<double>(on_surface), 0.85 * static_cast<double>(background));

  // With the default noise the floor is that of a real labelling problem.
  p.noise = 0.005;
  const LimbGraft noisy(mesh, p);
  noisy.generate(cloud);
  const double floor = noisy.labellingFloor(cloud);
  EXPECT_GT(floor, 0.);
  EXPECT_LT(floor, 0.15);

  LimbGraftParameters plain = LimbGraftParameters::plain();
  plain.point_count = 10000;
  LimbGraft(mesh, plain).generate(cloud);
  ASSERT_EQ(cloud.size(), 10000u);
  EXPECT_TRUE(std::all_of(cloud.begin(), cloud.end(), [](const pcl::PointXYZL& q) { return q.label == 0; }));
}

TEST(LimbGraft, SynthToolGraftsAndRefusesWhatIsNoLimb)
{
  ASSERT_TRUE(std::filesystem::exists(pcl_decoration_test::toolPath("synth"))) << "pcl_decoration_synth is not built";
  ASSERT_TRUE(std::filesystem::exists(realBareArm())) << "the shared bare limbs are missing";
  const pcl_decoration_test::TempFolder folder;
  const std::string graft = folder / "graft.pcd", plain = folder / "plain.pcd";
  std::string out, err;
  ASSERT_EQ(runSynth("'" + graft + "' --graft '" + realBareArm() + "' --points 5000 --seed 3", folder, out, err), 0)
      << err;
  EXPECT_NE(out.find("labelling floor"), std::string::npos) << out;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(graft, cloud), 0);
  ASSERT_EQ(cloud.size(), 5000u);
  std::set<std::uint32_t> labels;
  for (const pcl::PointXYZL& p : cloud)
    labels.insert(p.label);
  EXPECT_EQ(labels, (std::set<std::uint32_t>{0, 1, 2, 3, 4}));
  ASSERT_EQ(runSynth("'" + plain + "' --graft '" + realBareArm() + "' --plain --points 3000", folder, out, err), 0)
      << err;
  ASSERT_EQ(pcl::io::loadPCDFile(plain, cloud), 0);
  ASSERT_EQ(cloud.size(), 3000u);
  EXPECT_TRUE(std::all_of(cloud.begin(), cloud.end(), [](const pcl::PointXYZL& p) { return p.label == 0; }));

  // No mesh, a sphere, a PLY without faces, --plain alone: one line, a non-zero exit, no file.
  const std::string sphere = folder / "sphere.ply", points = folder / "points.ply";
  ASSERT_EQ(pcl::io::savePLYFileBinary(sphere, meshedSphere()), 0);
  pcl::PointCloud<pcl::PointXYZ> vertices;
  pcl::fromPCLPointCloud2(meshedSphere().cloud, vertices);
  ASSERT_EQ(pcl::io::savePLYFileBinary(points, vertices), 0);
  const std::string bad = folder / "bad.pcd";
  for (const std::string& arguments :
       {"--graft '" + (folder / "none.ply") + "'", "--graft '" + sphere + "'", "--graft '" + points + "'",
        std::string("--plain"), "--graft '" + realBareArm() + "' --units mm"})
  {
    EXPECT_NE(runSynth("'" + bad + "' " + arguments, folder, out, err), 0) << arguments;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << arguments << ": " << err;
    EXPECT_FALSE(std::filesystem::exists(bad)) << arguments;
  }
}

// ---------------------------------------------------------------------------------------------
// The fork preset: the union of the main tube and a branch tube.

namespace
{
/** The fork preset without noise, \a count points. */
SyntheticLimbParameters
noiselessFork(std::size_t count)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("fork");
  p.noise = 0.;
  p.point_count = count;
  return p;
}

/** Area of the part of \a tube's chart box s in [s0, s1] (radius units), all theta, that lies on
 *  the union (not inside the other tube): midpoint rule on |Ps x Pt| by central differences of the
 *  public surfacePoint, in radius units. */
double
unionBoxArea(const SyntheticLimb& limb, std::size_t tube, double s0, double s1)
{
  const double R = limb.meanRadius();
  const int ns = static_cast<int>(std::ceil((s1 - s0) / 0.01)), nt = 600;
  const double ds = (s1 - s0) / ns, dt = 2. * kPi / nt, h = 1e-5;
  double area = 0.;
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < nt; ++j)
    {
      const double s = (s0 + (i + 0.5) * ds) * R, t = (j + 0.5) * dt;
      const Eigen::Vector3d P = limb.surfacePoint(s, t, tube);
      if (limb.insideOtherTube(P, tube))
        continue;
      const Eigen::Vector3d Ps =
          (limb.surfacePoint(s + h * R, t, tube) - limb.surfacePoint(s - h * R, t, tube)) / (2. * h * R);
      const Eigen::Vector3d Pt = (limb.surfacePoint(s, t + h, tube) - limb.surfacePoint(s, t - h, tube)) / (2. * h);
      area += Ps.cross(Pt).norm() / (R * R) * ds * dt * R;
    }
  return area;
}
}  // namespace

TEST(SyntheticLimbFork, PresetIsAYWithFourPartsNearAndAwayFromTheJunction)
{
  const SyntheticLimbParameters p = SyntheticLimbParameters::preset("fork");
  ASSERT_EQ(p.branches.size(), 1u);
  const pcl_decoration::BranchParameters& branch = p.branches[0];
  EXPECT_NEAR(branch.angle, kPi / 4., 1e-12);
  EXPECT_NEAR(branch.radius_profile[0], 0.7, 0.05);
  EXPECT_GE(branch.length, 4.);
  EXPECT_LE(branch.length, 5.);
  EXPECT_NEAR(p.length, 8., 0.5);
  const SyntheticLimb limb(p);
  EXPECT_EQ(limb.branchCount(), 1u);
  EXPECT_EQ(limb.partCount(), 4u);
  // The branch's centreline starts on the main one and leaves it at 45 degrees.
  pcl::PointCloud<AxisPoint> main_axis, branch_axis;
  limb.centreline(main_axis);
  limb.branchCentreline(1, branch_axis);
  ASSERT_GT(branch_axis.size(), 10u);
  EXPECT_NEAR(branch_axis.back().arc_length, branch.length * limb.meanRadius(), 1e-4 * limb.meanRadius());
  const double s0 = branch.position * limb.centrelineLength();
  const AxisPoint* fork = &main_axis[0];
  for (const AxisPoint& a : main_axis)
    if (std::abs(a.arc_length - s0) < std::abs(fork->arc_length - s0))
      fork = &a;
  EXPECT_LT((branch_axis[0].getVector3fMap() - fork->getVector3fMap()).norm(), 0.06 * limb.meanRadius());
  const Eigen::Vector3f T(fork->tangent), Tb(branch_axis[0].tangent);
  EXPECT_NEAR(std::acos(T.dot(Tb)), kPi / 4., 0.01);
  EXPECT_NEAR(branch_axis[0].radius, 0.7 * limb.meanRadius(), 1e-4 * limb.meanRadius());
  EXPECT_TRUE(limb.labelAt(0., 0., 7) == limb.labelAt(0., 0.));  // no tube 7: the main limb's chart
  pcl::PointCloud<AxisPoint> none;
  limb.branchCentreline(2, none);
  EXPECT_TRUE(none.empty());
}

TEST(SyntheticLimbFork, LabelsFollowTheUnionGeometry)
{
  const SyntheticLimb limb(noiselessFork(30000));
  const double R = limb.meanRadius();
  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);
  ASSERT_EQ(cloud.size(), 30000u);
  std::map<std::uint32_t, std::set<std::size_t>> tubes_of_label;
  std::size_t bare = 0, bare_off = 0, background = 0, off_surface = 0;
  for (const auto& q : cloud)
  {
    const Eigen::Vector3d x = q.getVector3fMap().cast<double>();
    const pcl_decoration::SurfaceSample foot = limb.nearestSurfacePoint(x);
    off_surface += foot.distance > 2e-3 * R;
    tubes_of_label[q.label].insert(foot.tube);
    const double height = limb.decorationHeight(foot.s, foot.theta, foot.tube);
    const double above = limb.distanceToBackground(x);
    if (q.label != 0)
    {
      // Above half its own peak (every part peaks at 0.1 R or more), standing off the union's
      // background by at most its height.
      EXPECT_GE(height, 0.049 * R) << q.label;
      EXPECT_GT(above, 0.02 * R) << q.label;
      EXPECT_LE(above, height + 2e-3 * R) << q.label;
    }
    else
    {
      // Bare background lies on the union's background; the rest is a decoration's foot, below
      // half its peak (0.13 R at most).
      ++background;
      EXPECT_LE(height, 0.5 * 0.13 * R + 1e-6 * R);
      EXPECT_LE(above, 0.5 * 0.13 * R + 2e-3 * R);
      if (height == 0.)
      {
        ++bare;
        bare_off += above > 1e-4 * R;
      }
    }
  }
  // Noiseless points lie on the union (up to float rounding).
  EXPECT_LE(off_surface, cloud.size() / 1000);
  EXPECT_GT(static_cast<double>(bare), 0.9 * background);
  EXPECT_LE(bare_off, bare / 1000);
  // Labels 1-2 on the main limb, 3-4 on the branch, and nothing else.
  ASSERT_EQ(tubes_of_label.size(), 5u);
  EXPECT_EQ(tubes_of_label[1], (std::set<std::size_t>{0}));
  EXPECT_EQ(tubes_of_label[2], (std::set<std::size_t>{0}));
  EXPECT_EQ(tubes_of_label[3], (std::set<std::size_t>{1}));
  EXPECT_EQ(tubes_of_label[4], (std::set<std::size_t>{1}));
  EXPECT_EQ(tubes_of_label[0], (std::set<std::size_t>{0, 1}));
}

TEST(SyntheticLimbFork, NoPointOfEitherTubeInsideTheOther)
{
  // Under the sanitizers a quarter of the points: each is a nearest-surface search, instrumented.
  const SyntheticLimb limb(noiselessFork(pcl_decoration_test::sanitized() ? 15000 : 60000));
  const double R = limb.meanRadius();
  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);
  std::size_t inside = 0, branch_points = 0, hidden = 0;
  for (const auto& q : cloud)
  {
    const Eigen::Vector3d x = q.getVector3fMap().cast<double>();
    const pcl_decoration::SurfaceSample foot = limb.nearestSurfacePoint(x);
    inside += limb.insideOtherTube(x, foot.tube);
    branch_points += foot.tube == 1;
    // The branch's first 0.7 R from the main axis lie wholly inside the main tube.
    hidden += foot.tube == 1 && foot.s < 0.69 * R;
  }
  EXPECT_EQ(inside, 0u);
  EXPECT_EQ(hidden, 0u);
  EXPECT_GT(branch_points, cloud.size() / 5);
  // The analytic areas follow the union too.
  EXPECT_NEAR(limb.totalArea() / (R * R), unionBoxArea(limb, 0, 0., 8.) + unionBoxArea(limb, 1, 0., 5.),
              0.002 * limb.totalArea() / (R * R));
}

TEST(SyntheticLimbFork, DensityIsUniformOnTheMainLimbTheBranchAndTheCrotch)
{
  const SyntheticLimb limb(noiselessFork(150000));
  const double R = limb.meanRadius();
  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);
  // Decoration-free chart boxes (radius units): main limb away from the fork, branch away from
  // it, and the junction: the main limb around it and the branch up to beyond the crotch.
  struct Box
  {
    std::size_t tube;
    double s0, s1;
  };
  const std::vector<Box> boxes{{0, 0.2, 1.5}, {0, 5.6, 6.3}, {1, 3.1, 3.6}, {0, 3.0, 5.4}, {1, 0., 2.6}};
  std::vector<std::size_t> counts(boxes.size(), 0);
  for (const auto& q : cloud)
  {
    const pcl_decoration::SurfaceSample foot = limb.nearestSurfacePoint(q.getVector3fMap().cast<double>());
    for (std::size_t b = 0; b < boxes.size(); ++b)
      if (foot.tube == boxes[b].tube && foot.s >= boxes[b].s0 * R && foot.s < boxes[b].s1 * R)
        ++counts[b];
  }
  const double mean = cloud.size() / (limb.totalArea() / (R * R));
  for (std::size_t b = 0; b < boxes.size(); ++b)
  {
    const double area = unionBoxArea(limb, boxes[b].tube, boxes[b].s0, boxes[b].s1);
    ASSERT_GT(area, 2.) << b;
    EXPECT_NEAR(counts[b] / area / mean, 1., 0.15) << "box " << b << ": " << counts[b] << " points on " << area;
    std::printf("  fork box %zu (tube %zu, s %.1f-%.1f R): density %.3f of the mean\n", b, boxes[b].tube, boxes[b].s0,
                boxes[b].s1, counts[b] / area / mean);
  }
}

TEST(SyntheticLimbFork, DeterministicForASeed)
{
  SyntheticLimbParameters p = noiselessFork(20000);
  p.noise = 0.01;
  pcl::PointCloud<pcl::PointXYZL> a, b, c;
  SyntheticLimb(p).generate(a);
  SyntheticLimb(p).generate(b);
  p.seed = 2;
  SyntheticLimb(p).generate(c);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  std::size_t differ = 0, same = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    differ += a[i].getVector3fMap() != b[i].getVector3fMap() || a[i].label != b[i].label;
    same += a[i].getVector3fMap() == c[i].getVector3fMap();
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(same, 0u);
}

TEST(SyntheticLimbFork, LabellingFloorIsSmallAndFinite)
{
  const SyntheticLimb limb(SyntheticLimbParameters::preset("fork"));
  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);
  const double floor = limb.labellingFloor(cloud);
  std::printf("  fork labelling floor %.4f\n", floor);
  EXPECT_TRUE(std::isfinite(floor));
  EXPECT_GT(floor, 0.005);
  EXPECT_LT(floor, 0.1);
  const SyntheticLimb clean(noiselessFork(20000));
  clean.generate(cloud);
  EXPECT_EQ(clean.labellingFloor(cloud), 0.);
}

TEST(SyntheticLimbFork, BadBranchesThrow)
{
  const auto with = [](auto change) {
    SyntheticLimbParameters p = SyntheticLimbParameters::preset("fork");
    change(p.branches[0]);
    return p;
  };
  using pcl_decoration::BranchParameters;
  EXPECT_THROW(SyntheticLimb(with([](BranchParameters& b) { b.angle = 0.05; })), std::invalid_argument);
  EXPECT_THROW(SyntheticLimb(with([](BranchParameters& b) { b.angle = 2.; })), std::invalid_argument);
  EXPECT_THROW(SyntheticLimb(with([](BranchParameters& b) { b.radius_profile = {1.0}; })), std::invalid_argument);
  EXPECT_THROW(SyntheticLimb(with([](BranchParameters& b) { b.length = 1.5; })), std::invalid_argument);
  EXPECT_THROW(SyntheticLimb(with([](BranchParameters& b) { b.position = 0.05; })), std::invalid_argument);
  EXPECT_THROW(SyntheticLimb(with([](BranchParameters& b) { b.position = std::nan(""); })), std::invalid_argument);
  EXPECT_THROW(SyntheticLimb(with([](BranchParameters& b) { b.radius_profile.clear(); })), std::invalid_argument);
  // 30 and 60 degrees are forks too.
  EXPECT_NO_THROW(SyntheticLimb(with([](BranchParameters& b) {
    b.angle = kPi / 6.;
    b.length = 5.;
  })));
  EXPECT_NO_THROW(SyntheticLimb(with([](BranchParameters& b) { b.angle = kPi / 3.; })));
}
