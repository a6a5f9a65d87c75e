/**
 * \file test_synthetic_limb.cpp
 * \brief Tests of the synthetic decorated-limb generator (SPEC §5) against analytic geometry,
 *        invariants and independent computations (finite differences, Pappus' area theorem).
 */

#include <pcl_decoration/synthetic_limb.h>

#include <gtest/gtest.h>

#include <cmath>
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
SyntheticLimbParameters mixedLimb()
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

std::map<std::uint32_t, std::size_t> labelCounts(const pcl::PointCloud<pcl::PointXYZL>& cloud)
{
  std::map<std::uint32_t, std::size_t> counts;
  for (const auto& p : cloud)
    ++counts[p.label];
  return counts;
}

/** Outward unit normal by central differences of the public surfacePoint (independent of the
 *  generator's own derivatives), oriented away from the nearest true-axis sample. */
Eigen::Vector3d finiteDifferenceNormal(const SyntheticLimb& limb, double s, double theta,
                                       const pcl::PointCloud<AxisPoint>& axis)
{
  const double h = 1e-5 * limb.meanRadius();
  const Eigen::Vector3d Ps = limb.surfacePoint(s + h, theta) - limb.surfacePoint(s - h, theta);
  const Eigen::Vector3d Pt = limb.surfacePoint(s, theta + 1e-5) - limb.surfacePoint(s, theta - 1e-5);
  Eigen::Vector3d n = Ps.cross(Pt).normalized();
  const Eigen::Vector3d P = limb.surfacePoint(s, theta);
  double best = 1e300;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const AxisPoint& a : axis) {
    const double d = (a.getVector3fMap().cast<double>() - P).squaredNorm();
    if (d < best) {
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
  for (std::uint32_t k = 0; k <= 3; ++k) {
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
      for (int j = 0; j < nt; ++j) {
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
  integrate(0.15 * L, 0.85 * L, 1. - 0.25, 1. + 0.25, 280, 1000);   // the strand (uniform along s)
  integrate(0.05 * L, 0.95 * L, 4. - 0.25, 4. + 0.25, 1800, 500);   // the beads
  const double total = 2. * kPi * R * L - window_plain + window_area;

  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);
  pcl::PointCloud<AxisPoint> axis;
  limb.centreline(axis);
  const Eigen::Vector3d a = axis.front().getVector3fMap().cast<double>();
  const Eigen::Vector3d u = (axis.back().getVector3fMap().cast<double>() - a).normalized();
  std::size_t low = 0, high = 0;
  for (const auto& q : cloud) {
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
  for (std::size_t i = 0; i < a.size(); ++i) {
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
  for (std::size_t i = 0; i < cm.size(); ++i) {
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
            (std::set<std::string>{"arm", "thin_bands", "beads", "elliptic", "plain"}));
  EXPECT_THROW(SyntheticLimbParameters::preset("no_such_preset"), std::invalid_argument);
  for (const std::string& name : names) {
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
    for (const BandDecoration& band : p.bands) {
      EXPECT_GE(band.height, 0.05) << name;
      EXPECT_LE(band.height, 0.2) << name;
    }
    for (const StrandDecoration& strand : p.strands) {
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
  for (std::size_t i = 0; i < axis.size(); ++i) {
    const Eigen::Vector3f T(axis[i].tangent), N(axis[i].normal), B(axis[i].binormal);
    EXPECT_NEAR(T.norm(), 1.f, 1e-5f);
    EXPECT_NEAR(N.dot(T), 0.f, 1e-5f);
    EXPECT_LT((B - N.cross(T)).norm(), 1e-5f);
    if (i + 1 < axis.size()) {  // the tangent is the direction of travel
      const Eigen::Vector3f d = axis[i + 1].getVector3fMap() - axis[i].getVector3fMap();
      EXPECT_GT(d.normalized().dot(T), 0.9999f);
      EXPECT_NEAR(d.norm(), axis[i + 1].arc_length - axis[i].arc_length, 1e-4f * limb.meanRadius());
    }
  }
  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);
  const double R = limb.meanRadius();
  for (const auto& q : cloud) {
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
  for (int i = 0; i < 200; ++i) {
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
  for (int i = 0; i < 40; ++i) {
    const double theta = 2. * kPi * i / 40.;
    spots.emplace_back(band_s, theta);
    spots.emplace_back(0.9 * L, theta);
    spots.emplace_back(0.42 * L, theta);
  }
  for (const Eigen::Vector2d& st : spots) {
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
  for (int i = 0; i < 60; ++i) {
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
