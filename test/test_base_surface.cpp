// Tests of the robust base surface (BSplineSurface, BSplineSurfaceFitting) and the height labelling
// (HeightRefinement) against the generator's ground truth: the true background surface, the
// ground-truth labels and the labelling floor (docs/design.md §2, §6), on the presets and fresh variations,
// with the axis from MedialAxisEstimation (the real pipeline) and from the true centreline.
#include <pcl_decoration/bspline_surface_fitting.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/height_refinement.h>
#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/synthetic_limb.h>

#include <gtest/gtest.h>

#include "test_support.h"

#include <pcl/common/io.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace
{
using pcl_decoration::AxisPoint;
using pcl_decoration::BSplineSurface;
using pcl_decoration::BSplineSurfaceFitting;
using pcl_decoration::HeightRefinement;
using pcl_decoration::SyntheticLimb;
using pcl_decoration::SyntheticLimbParameters;
using pcl_decoration_test::sweepCases;
using Cloud = pcl::PointCloud<pcl::PointXYZL>;
using AxisCloud = pcl::PointCloud<AxisPoint>;

double
median(std::vector<double> values)
{
  if (values.empty())
    return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

/** \brief One run of the stages on a generated limb, with its ground truth. */
struct LimbRun
{
  std::shared_ptr<SyntheticLimb> limb;
  Cloud::Ptr cloud{new Cloud};
  AxisCloud::Ptr axis{new AxisCloud};
  BSplineSurface::Ptr base{new BSplineSurface};
  pcl_decoration::LimbChart::Ptr chart{new pcl_decoration::LimbChart};
  std::vector<Eigen::Vector3f> coordinates;  ///< the chart's, per point
  pcl::Indices inliers;
  pcl::Indices decoration;
  pcl::Indices strays;
  std::vector<float> heights, smoothed;
  std::vector<std::uint32_t> labels;
  pcl_decoration::SegmentationScore score;

  double
  radius() const
  {
    return limb->meanRadius();
  }
  /** \brief Median distance of the fitted base at the points' (s, theta) from the true background, in R. */
  double
  baseError(const std::vector<char>* only = nullptr) const
  {
    std::vector<double> error;
    for (std::size_t i = 0; i < coordinates.size(); i += 5)
      if (coordinates[i].allFinite() && (!only || (*only)[i]))
        error.push_back(limb->distanceToBackground(base->point(coordinates[i](0), coordinates[i](1))) / radius());
    return median(error);
  }
  double
  floor() const
  {
    return limb->labellingFloor(*cloud);
  }
};

LimbRun
generate(const SyntheticLimbParameters& parameters, bool true_axis = false)
{
  LimbRun run;
  SyntheticLimbParameters p = parameters;
  p.point_count = pcl_decoration_test::sanitizedPointCount(p.point_count);
  run.limb = std::make_shared<SyntheticLimb>(p);
  run.limb->generate(*run.cloud);
  if (true_axis)
    run.limb->centreline(*run.axis);
  else
  {
    pcl_decoration::MedialAxisEstimation<pcl::PointXYZL> mae;
    mae.setInputCloud(run.cloud);
    mae.compute(*run.axis);
  }
  return run;
}

void
segment(LimbRun& run, const pcl::IndicesConstPtr& mask = nullptr, const pcl::IndicesConstPtr& seeds = nullptr,
        bool reuse_coordinates = true, const pcl_decoration::HeightRefinementParameters& parameters = {})
{
  BSplineSurfaceFitting<pcl::PointXYZL> fitting;
  fitting.setInputCloud(run.cloud);
  fitting.setAxis(run.axis);
  fitting.setDecorationMask(mask);
  fitting.compute(*run.base);
  run.chart->compute(*run.cloud, run.axis);
  run.coordinates.resize(run.cloud->size());
  for (std::size_t k = 0; k < run.cloud->size(); ++k)
    run.coordinates[k] = run.chart->getCoordinates(static_cast<pcl::index_t>(k));
  run.inliers = fitting.getInliers();
  HeightRefinement<pcl::PointXYZL> refinement;
  refinement.setInputCloud(run.cloud);
  refinement.setBaseSurface(run.base);
  if (reuse_coordinates)
    refinement.setLimbChart(run.chart);
  refinement.setSeeds(seeds);
  refinement.setParameters(parameters);
  refinement.segment(run.decoration);
  run.heights = refinement.getHeights();
  run.smoothed = refinement.getSmoothedHeights();
  run.labels = refinement.getLabels();
  run.strays = refinement.getStrays();
  std::vector<std::uint32_t> truth(run.cloud->size());
  for (std::size_t i = 0; i < truth.size(); ++i)
    truth[i] = (*run.cloud)[i].label != 0;
  run.score = pcl_decoration::evaluateLabels(truth, run.labels);
}

/** \brief Fresh variations: other units, seeds, radii, ellipses, densities, overlaps. */
std::vector<std::pair<std::string, SyntheticLimbParameters>>
variations()
{
  std::vector<std::pair<std::string, SyntheticLimbParameters>> list;
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  p.units = "mm";
  p.seed = 21;
  list.emplace_back("arm mm seed 21", p);
  p = SyntheticLimbParameters::preset("thin_bands");
  p.units = "m";
  p.radius = 2.5;
  p.seed = 22;
  list.emplace_back("thin_bands m radius 2.5", p);
  p = SyntheticLimbParameters::preset("beads");
  p.ellipse_ratio = 0.85;
  p.seed = 23;
  list.emplace_back("beads elliptic 0.85", p);
  p = SyntheticLimbParameters::preset("elliptic");
  p.point_count = 60000;
  p.seed = 24;
  list.emplace_back("elliptic 60k", p);
  p = SyntheticLimbParameters::preset("arm");
  p.overlap_fraction = 0.3;
  p.density_variation = 0.5;
  p.seed = 25;
  list.emplace_back("arm overlap density", p);
  return list;
}

/** \brief A limb with a band over the whole circumference almost a radius wide, and small beads next to it. */
SyntheticLimbParameters
wideBandAndBeads()
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("beads");
  pcl_decoration::BandDecoration band;
  band.position = 0.25;
  band.width = 0.95;
  band.height = 0.2;
  band.bevel = 0.12;
  p.bands.push_back(band);
  p.bead_rows[0].count = 12;
  p.bead_rows[0].height = 0.06;
  p.bead_rows[0].bead_radius = 0.12;
  p.bead_rows[0].path = {{0.4, 0.}, {0.4, 2. * M_PI}};
  p.seed = 31;
  return p;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// BSplineSurface

TEST(BSplineSurface, FollowsTheTrueBackgroundOnEveryPreset)
{
  for (const std::string& name : sweepCases(SyntheticLimbParameters::presetNames(), 2))
  {
    SCOPED_TRACE(name);
    LimbRun run = generate(SyntheticLimbParameters::preset(name));
    ASSERT_GE(run.axis->size(), 2u);
    segment(run);
    ASSERT_FALSE(run.base->empty());
    EXPECT_LT(run.baseError(), 0.005);
    // The robust noise level is the generator's 1 % noise.
    EXPECT_NEAR(run.base->getNoiseLevel() / run.radius(), 0.01, 0.002);
  }
}

TEST(BSplineSurface, TrueCentrelineGivesTheSameBase)
{
  LimbRun run = generate(SyntheticLimbParameters::preset("elliptic"), true);
  segment(run);
  EXPECT_LT(run.baseError(), 0.005);
}

TEST(BSplineSurface, WideBandAroundTheLimbDoesNotPullItUp)
{
  LimbRun run = generate(wideBandAndBeads());
  segment(run);
  // Under the decoration (ground-truth decoration points) the base stays on the true background.
  std::vector<char> under(run.cloud->size());
  for (std::size_t i = 0; i < under.size(); ++i)
    under[i] = (*run.cloud)[i].label == 1;
  EXPECT_LT(run.baseError(&under), 0.005);
  EXPECT_LT(run.baseError(), 0.005);
}

// A fragment 2.5 R long a third covered by three bands, fitted without a mask: the first fit takes
// every point and rides up on the bands. With the full upper cut at once sigma stayed at 2.7 times
// the noise and the base 0.022 R above the body (median), so nothing was labelled; the cut opening
// over the first rounds finds the body (measured: sigma 1.10 times the noise, median 0.0030 R).
TEST(BSplineSurface, FragmentMostlyDecoratedFindsTheBody)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("thin_bands");
  p.length = 2.5;
  p.seed = 61;
  LimbRun run = generate(p, true);
  segment(run);
  const double noise = p.noise * run.radius();
  EXPECT_LT(run.base->getNoiseLevel(), 1.25 * noise);
  EXPECT_GT(run.base->getNoiseLevel(), 0.8 * noise);
  EXPECT_LT(run.baseError(), 0.006);
  EXPECT_LE(run.score.ER, run.floor() + 0.03) << "floor " << run.floor();
}

TEST(BSplineSurface, DecorationMaskIsHonoured)
{
  LimbRun run = generate(SyntheticLimbParameters::preset("arm"), true);
  auto mask = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < run.cloud->size(); ++i)
    if ((*run.cloud)[i].label != 0)
      mask->push_back(static_cast<pcl::index_t>(i));
  segment(run, mask);
  for (const auto index : run.inliers)
    ASSERT_EQ((*run.cloud)[index].label, 0u) << "masked point " << index << " used in the fit";
  EXPECT_LT(run.baseError(), 0.005);
}

// Found by the fuzzer: one stray 1.8e5 radii past a 1000-point limb's end spread the knot grid over
// it (62k intervals, a minute of sparse factorisation). A tail of at most 1 % of the points past a
// gap wider than the knot spacing is not fitted: the grid spans the limb, the base is the base
// without the strays, and the strays still get a height. The height refinement, whose chart grew
// as long as the farthest stray (30 times slower), keeps them at the ends of its chart.
TEST(BSplineSurface, StraysPastTheEndsAreNotFitted)
{
  LimbRun clean = generate(SyntheticLimbParameters::preset("arm"), true);
  segment(clean);
  LimbRun run = generate(SyntheticLimbParameters::preset("arm"), true);
  const AxisCloud& axis = *run.axis;
  const float r = static_cast<float>(run.radius());
  const Eigen::Vector3f start = axis.front().getVector3fMap(), end = axis.back().getVector3fMap();
  const Eigen::Vector3f forward = (end - axis[axis.size() - 2].getVector3fMap()).normalized();
  const Eigen::Vector3f backward = (start - axis[1].getVector3fMap()).normalized();
  const Eigen::Vector3f side = Eigen::Map<const Eigen::Vector3f>(axis.back().normal);
  const std::size_t first_stray = run.cloud->size();
  for (const Eigen::Vector3f& p :
       {Eigen::Vector3f(end + 10.f * r * forward + r * side), Eigen::Vector3f(end + 1e3f * r * forward + r * side),
        Eigen::Vector3f(end + 1.8e5f * r * forward + r * side),
        Eigen::Vector3f(start + 1e4f * r * backward + r * side)})
  {
    pcl::PointXYZL stray;
    stray.getVector3fMap() = p;
    stray.label = 0;
    run.cloud->push_back(stray);
  }
  segment(run);
  ASSERT_FALSE(run.base->empty());
  EXPECT_EQ(run.base->getIntervalsS(), clean.base->getIntervalsS());
  EXPECT_NEAR(run.base->getMinS(), clean.base->getMinS(), 1e-6 * r);
  EXPECT_NEAR(run.base->getMaxS(), clean.base->getMaxS(), 1e-6 * r);
  ASSERT_EQ(run.base->getCoefficients().size(), clean.base->getCoefficients().size());
  EXPECT_LT((run.base->getCoefficients() - clean.base->getCoefficients()).cwiseAbs().maxCoeff(), 1e-3 * r);
  EXPECT_LT(run.baseError(), 0.005);
  for (const auto index : run.inliers)
    ASSERT_LT(static_cast<std::size_t>(index), first_stray) << "a stray was fitted";
  ASSERT_EQ(run.heights.size(), run.cloud->size());
  for (std::size_t i = first_stray; i < run.cloud->size(); ++i)
  {
    EXPECT_TRUE(std::isfinite(run.heights[i])) << "stray " << i - first_stray;
    EXPECT_EQ(run.labels[i], 0u) << "stray " << i - first_stray;
  }
  // The refinement's chart keeps them at the ends: the same labels for the limb's own points.
  EXPECT_EQ(std::vector<std::uint32_t>(run.labels.begin(), run.labels.begin() + first_stray), clean.labels);
}

TEST(BSplineSurface, EvaluationIsConsistent)
{
  LimbRun run = generate(SyntheticLimbParameters::preset("elliptic"), true);
  segment(run);
  const BSplineSurface& base = *run.base;
  const double r = run.radius();
  for (double s = 0.5 * r; s < 7.5 * r; s += 0.7 * r)
    for (double theta = 0.1; theta < 2. * M_PI; theta += 0.9)
    {
      const Eigen::Vector3d p = base.point(s, theta);
      // The coordinates of a base point are (s, theta, rho) and its height is 0.
      const Eigen::Vector3d c = base.project(p);
      EXPECT_NEAR(c(0), s, 1e-6 * r);
      EXPECT_NEAR(std::remainder(c(1) - theta, 2. * M_PI), 0., 1e-6);
      EXPECT_NEAR(c(2), base.radius(s, theta), 1e-6 * r);
      EXPECT_NEAR(base.height(p), 0., 1e-6 * r);
      // Periodic in theta.
      EXPECT_NEAR(base.radius(s, theta + 2. * M_PI), base.radius(s, theta), 1e-9 * r);
      // The normal is a unit vector orthogonal to the surface's tangents, pointing outwards.
      const Eigen::Vector3d n = base.normal(s, theta);
      EXPECT_NEAR(n.norm(), 1., 1e-9);
      const Eigen::Vector3d ds = base.point(s + 1e-3 * r, theta) - base.point(s - 1e-3 * r, theta);
      const Eigen::Vector3d dt = base.point(s, theta + 1e-3) - base.point(s, theta - 1e-3);
      EXPECT_LT(std::abs(n.dot(ds.normalized())), 1e-3);
      EXPECT_LT(std::abs(n.dot(dt.normalized())), 1e-3);
      EXPECT_GT(base.height(p + 0.1 * r * n), 0.09 * r);
    }
}

TEST(BSplineSurface, ScaleFree)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("thin_bands");
  LimbRun cm = generate(p, true);
  p.units = "mm";
  LimbRun mm = generate(p, true);
  segment(cm);
  segment(mm);
  EXPECT_NEAR(mm.base->getNoiseLevel() / cm.base->getNoiseLevel(), 10., 0.05);
  EXPECT_NEAR(mm.base->getRadius() / cm.base->getRadius(), 10., 0.01);
  EXPECT_LT(mm.baseError(), 0.005);
  EXPECT_EQ(mm.decoration.size(), cm.decoration.size());
}

TEST(BSplineSurface, BadInputGivesAnEmptySurface)
{
  BSplineSurface base;
  BSplineSurfaceFitting<pcl::PointXYZ> fitting;
  fitting.compute(base);  // no cloud
  EXPECT_TRUE(base.empty());
  EXPECT_FALSE(fitting.getErrorMessage().empty());

  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  fitting.setInputCloud(cloud);
  fitting.compute(base);  // empty cloud
  EXPECT_TRUE(base.empty());

  SyntheticLimb limb(SyntheticLimbParameters::preset("plain"));
  Cloud labelled;
  limb.generate(labelled);
  pcl::copyPointCloud(labelled, *cloud);
  fitting.setInputCloud(cloud);
  fitting.compute(base);  // no axis
  EXPECT_TRUE(base.empty());
  AxisCloud::Ptr axis(new AxisCloud);
  limb.centreline(*axis);
  AxisCloud::Ptr single(new AxisCloud);
  single->push_back((*axis)[0]);
  fitting.setAxis(single);
  fitting.compute(base);  // one axis sample
  EXPECT_TRUE(base.empty());
  EXPECT_TRUE(fitting.getHeights().empty());

  fitting.setAxis(axis);
  pcl_decoration::BSplineSurfaceParameters knots;
  knots.angular_knots = 2;
  fitting.setParameters(knots);
  fitting.compute(base);  // nonsensical parameter
  EXPECT_TRUE(base.empty());
  EXPECT_NE(fitting.getErrorMessage().find("angular"), std::string::npos);
  knots.angular_knots = 12;
  fitting.setParameters(knots);

  // Non-finite points get NaN heights; the others are fitted as without them.
  const std::size_t n = cloud->size();
  for (std::size_t i = 0; i < n; i += 100)
    (*cloud)[i].x = std::numeric_limits<float>::quiet_NaN();
  fitting.compute(base);
  ASSERT_FALSE(base.empty());
  ASSERT_EQ(fitting.getHeights().size(), n);
  for (std::size_t i = 0; i < n; ++i)
    ASSERT_EQ(std::isnan(fitting.getHeights()[i]), i % 100 == 0);

  // Only non-finite points.
  pcl::PointCloud<pcl::PointXYZ>::Ptr nan(new pcl::PointCloud<pcl::PointXYZ>);
  nan->resize(1000, pcl::PointXYZ(std::nanf(""), 0.f, 0.f));
  fitting.setInputCloud(nan);
  fitting.compute(base);
  EXPECT_TRUE(base.empty());
}

// ---------------------------------------------------------------------------------------------
// HeightRefinement

TEST(HeightRefinement, PresetsWithinThreeHundredthsOfTheLabellingFloor)
{
  for (const std::string& name : sweepCases(SyntheticLimbParameters::presetNames(), 2))
  {
    // The fork: these two stages work on one limb's chart; the pipeline segments a forked cloud
    // limb by limb (PipelineRefined.ForkedLimbEveryLimbSegmentedTheJunctionLeftAlone).
    if (name == "plain" || name == "fork")
      continue;
    SCOPED_TRACE(name);
    LimbRun run = generate(SyntheticLimbParameters::preset(name));
    segment(run);
    const double floor = run.floor();
    EXPECT_LE(run.score.ER, floor + 0.03) << "floor " << floor;
    if (name == "arm")
      EXPECT_LE(run.score.ER, 0.05);
  }
}

TEST(HeightRefinement, FreshVariationsWithinThreeHundredthsOfTheFloor)
{
  for (const auto& [name, parameters] : sweepCases(variations(), 2))
  {
    SCOPED_TRACE(name);
    LimbRun run = generate(parameters);
    segment(run);
    const double floor = run.floor();
    EXPECT_LE(run.score.ER, floor + 0.03) << "floor " << floor;
    EXPECT_LT(run.baseError(), 0.005);
  }
}

TEST(HeightRefinement, TrueCentrelineAlsoNearTheFloor)
{
  LimbRun run = generate(SyntheticLimbParameters::preset("arm"), true);
  segment(run);
  EXPECT_LE(run.score.ER, 0.05);
}

TEST(HeightRefinement, PlainTubeFlagsAlmostNothing)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("plain");
  LimbRun plain = generate(p);
  segment(plain);
  EXPECT_LE(plain.decoration.size(), plain.cloud->size() / 1000);
  p.ellipse_ratio = 0.8;
  p.stray_fraction = 0.003;
  p.density_variation = 0.5;
  p.seed = 41;
  LimbRun elliptic = generate(p);
  segment(elliptic);
  EXPECT_LE(elliptic.decoration.size(), elliptic.cloud->size() / 1000);
}

namespace
{
/** \brief Share of the points of true part \a label that \a labels flag. */
double
flaggedShare(const LimbRun& run, const std::vector<std::uint32_t>& labels, std::uint32_t label)
{
  std::size_t n = 0, flagged = 0;
  for (std::size_t i = 0; i < run.cloud->size(); ++i)
    if ((*run.cloud)[i].label == label)
    {
      ++n;
      flagged += labels[i] != 0;
    }
  return n > 0 ? static_cast<double>(flagged) / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

TEST(HeightRefinement, TallSmoothBodyIsNotDecoration)
{
  // Two raised rings told apart by their shape alone: one 0.5 R high rising over 0.5 R (a hand's
  // or a knee's bulk), and a band 0.1 R high with 0.1 R bevels (a step). The generator labels both;
  // only the step is decoration. (A broad low dome, 1.8 R across and 0.05 R high, is followed by
  // the base surface itself: it is labelled with or without the body filter on no point.)
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("plain");
  p.length = 10.;
  pcl_decoration::BandDecoration tall, step;
  tall.position = 0.5;
  tall.width = 1.6;
  tall.height = 0.5;
  tall.bevel = 0.5;
  step.position = 0.8;
  step.width = 0.6;
  step.height = 0.1;
  step.bevel = 0.1;
  p.bands = {tall, step};
  pcl_decoration::BeadRowDecoration dome;
  dome.path = {{0.2, 1.}, {0.2, 2.}};
  dome.count = 1;
  dome.bead_radius = 0.9;
  dome.height = 0.05;
  p.bead_rows = {dome};
  p.seed = 43;
  LimbRun run = generate(p);
  segment(run);
  const std::vector<std::uint32_t> filtered = run.labels;
  pcl_decoration::HeightRefinementParameters keep_all;
  keep_all.body_filter = false;
  segment(run, nullptr, nullptr, true, keep_all);
  // Labels: 1 the tall ring, 2 the step, 3 the dome. Without the body filter the base method takes
  // the tall ring for decoration...
  EXPECT_GT(flaggedShare(run, run.labels, 1), 0.5);
  EXPECT_LT(flaggedShare(run, run.labels, 3), 0.02);
  // ...with it the tall ring is body, and the step is found as before.
  EXPECT_LT(flaggedShare(run, filtered, 1), 0.02);
  EXPECT_LT(flaggedShare(run, filtered, 3), 0.02);
  EXPECT_GT(flaggedShare(run, filtered, 2), 0.9);
  EXPECT_NEAR(flaggedShare(run, filtered, 2), flaggedShare(run, run.labels, 2), 0.01);
}

TEST(HeightRefinement, SmallBeadsNextToATallBandKeepTheirOwnPeak)
{
  LimbRun run = generate(wideBandAndBeads());
  segment(run);
  EXPECT_LE(run.score.ER, run.floor() + 0.03);
  // The beads (label 2) alone: labelled by half of their own height, not of the band's.
  std::size_t n = 0, wrong = 0;
  for (std::size_t i = 0; i < run.cloud->size(); ++i)
  {
    const pcl_decoration::SurfaceSample sample =
        run.limb->nearestSurfacePoint((*run.cloud)[i].getVector3fMap().cast<double>());
    if (run.limb->labelAt(sample.s, sample.theta) != 2 && (*run.cloud)[i].label != 2)
      continue;
    ++n;
    wrong += ((*run.cloud)[i].label == 2) != (run.labels[i] != 0);
  }
  ASSERT_GT(n, 100u);
  EXPECT_LT(static_cast<double>(wrong) / static_cast<double>(n), 0.25);
}

TEST(HeightRefinement, SeedsHelpAndMissedBlobsAreFound)
{
  LimbRun run = generate(SyntheticLimbParameters::preset("arm"));
  // Template-like seeds: a part of the bracelet only (label 1), every third point.
  auto seeds = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < run.cloud->size(); i += 3)
    if ((*run.cloud)[i].label == 1)
      seeds->push_back(static_cast<pcl::index_t>(i));
  segment(run, seeds, seeds);
  EXPECT_LE(run.score.ER, run.floor() + 0.03);
  // The cord (label 2), which no seed touches, is found too.
  std::size_t cord = 0, found = 0;
  for (std::size_t i = 0; i < run.cloud->size(); ++i)
    if ((*run.cloud)[i].label == 2)
    {
      ++cord;
      found += run.labels[i] != 0;
    }
  ASSERT_GT(cord, 0u);
  EXPECT_GT(static_cast<double>(found) / static_cast<double>(cord), 0.9);
}

TEST(HeightRefinement, StraysAreNeverDecoration)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  p.stray_fraction = 0.01;
  p.seed = 51;
  LimbRun run = generate(p);
  segment(run);
  for (const auto index : run.strays)
    ASSERT_EQ(run.labels[index], 0u);
  // Far strays (0.25 R or more off the surface) are recognised; most strays are background.
  std::size_t far = 0, recognised = 0, strays = 0, labelled = 0;
  std::vector<char> is_stray(run.cloud->size(), 0);
  for (const auto index : run.strays)
    is_stray[index] = 1;
  for (std::size_t i = 0; i < run.cloud->size(); ++i)
  {
    const double d = run.limb->nearestSurfacePoint((*run.cloud)[i].getVector3fMap().cast<double>()).distance;
    if (d < 0.08 * run.radius())
      continue;
    ++strays;
    labelled += run.labels[i] != 0;
    if (d > 0.25 * run.radius())
    {
      ++far;
      recognised += is_stray[i];
    }
  }
  ASSERT_GT(far, 100u);
  EXPECT_GT(static_cast<double>(recognised) / static_cast<double>(far), 0.9);
  EXPECT_LT(static_cast<double>(labelled) / static_cast<double>(strays), 0.1);
  EXPECT_LE(run.score.ER, run.floor() + 0.03);
}

/* A dense scan, whose noise is several times its point spacing (sigma about 4.5 spacings, as the
 * arm at 10M points). By default its blobs are found on a sample (docs/design.md §6.7), which
 * averages the noise away and finds the band. On the whole cloud (the smoothing reach set below
 * its own), the neighbours searched with the heights scaled down (the default height weight) do
 * the same; the 3D nearest (weight 1) are the points at the same noisy height, whose means keep
 * most of the noise, and noise blobs grow over the background. */
TEST(HeightRefinement, DenseNoisyScanSmoothsTheNoiseAway)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("plain");
  p.length = 3.;
  p.radius_profile = {1.};
  p.bend = 0.;
  p.point_count = 400000;  // spacing about 0.0045 R
  p.noise = 0.02;
  pcl_decoration::BandDecoration band;
  band.position = 0.5;
  band.width = 0.4;
  band.height = 0.15;
  band.bevel = 0.05;
  p.bands = {band};
  p.seed = 61;
  LimbRun run = generate(p, true);
  const double sigma = p.noise * run.radius();
  // Robust spread (1.4826 MAD) of the smoothed heights of the background, in sigma.
  const auto backgroundSpread = [&](const LimbRun& r) {
    std::vector<double> values;
    for (std::size_t i = 0; i < r.cloud->size(); ++i)
      if ((*r.cloud)[i].label == 0 && std::isfinite(r.smoothed[i]))
        values.push_back(r.smoothed[i]);
    const double centre = median(values);
    for (double& v : values)
      v = std::abs(v - centre);
    return 1.4826 * median(values) / sigma;
  };
  segment(run);
  const double floor = run.floor();
  EXPECT_LT(backgroundSpread(run), 0.35);
  EXPECT_LE(run.score.ER, floor + 0.03) << "floor " << floor;
  pcl_decoration::HeightRefinementParameters whole;
  whole.smoothing_reach = 1e-3 * run.radius();
  segment(run, nullptr, nullptr, true, whole);
  const double spread = backgroundSpread(run);
  const pcl_decoration::SegmentationScore lowered = run.score;
#ifdef _OPENMP
  // The lowered search gives the same labels on one thread.
  const std::vector<std::uint32_t> labels = run.labels;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  segment(run, nullptr, nullptr, true, whole);
  omp_set_num_threads(threads);
  EXPECT_EQ(run.labels, labels);
#endif
  // Means of 24 independent heights spread 1 / sqrt (24) = 0.20 sigma (measured 0.26; 3D nearest 0.76).
  EXPECT_LT(spread, 0.35);
  EXPECT_LE(lowered.ER, floor + 0.03) << "floor " << floor;
  pcl_decoration::HeightRefinementParameters nearest_3d = whole;
  nearest_3d.height_weight = 1.;
  segment(run, nullptr, nullptr, true, nearest_3d);
  EXPECT_GT(backgroundSpread(run), 0.5);
  // Measured: ER 0.072 lowered, 0.53 with the 3D nearest (floor 0.063).
  EXPECT_GT(run.score.ER, lowered.ER + 0.05) << "3D nearest " << run.score.ER << ", lowered " << lowered.ER;
}

/* A dense scan is labelled as well as a sparse one (docs/design.md §6.7): the arm at 8 times the
 * preset's density (its k_s neighbours reach 0.023 R, under the smoothing reach of 0.05 R) takes
 * the sampled refinement and stays within half a hundredth of the preset's error; the whole cloud's
 * own neighbourhoods (the smoothing reach set below the cloud's) fall behind. */
TEST(HeightRefinement, DenseScanErrorDoesNotGrowWithTheDensity)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  LimbRun sparse = generate(p, true);
  segment(sparse);
  p.point_count *= 8;
  LimbRun dense = generate(p, true);
  segment(dense);
  EXPECT_LE(dense.score.ER, sparse.score.ER + 0.005) << "preset density " << sparse.score.ER;
  const pcl_decoration::SegmentationScore sampled = dense.score;
  pcl_decoration::HeightRefinementParameters whole;
  whole.smoothing_reach = 1e-3 * dense.radius();
  segment(dense, nullptr, nullptr, true, whole);
  EXPECT_GT(dense.score.ER, sampled.ER + 0.002) << "sampled " << sampled.ER << ", whole " << dense.score.ER;
}

/* The sampled refinement (here forced on a small arm by a smoothing reach 1.75 times its own, so
 * three points to a sample cell) labels within a few hundredths of the whole cloud's refinement
 * smoothed over as far (k_s 3 times as many), only points in blobs, and the same labels on one
 * thread and on two. */
TEST(HeightRefinement, SampledRefinementAgreesWithTheWholeCloud)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  p.point_count = 40000;
  p.seed = 71;
  LimbRun run = generate(p, true);
  pcl_decoration::HeightRefinementParameters as_far;
  as_far.smoothing_neighbours = 70;
  segment(run, nullptr, nullptr, true, as_far);
  const pcl_decoration::SegmentationScore whole = run.score;
  pcl_decoration::HeightRefinementParameters sampled;
  sampled.smoothing_reach = 0.17 * run.radius();  // this density's k_s reach 0.0975 R
  segment(run, nullptr, nullptr, true, sampled);
  EXPECT_LE(run.score.ER, whole.ER + 0.03) << "whole " << whole.ER;
  std::size_t labelled = 0;
  for (std::size_t i = 0; i < run.labels.size(); ++i)
  {
    ASSERT_LE(run.labels[i], 1u);
    labelled += run.labels[i];
    if (run.labels[i])
      ASSERT_GT(run.smoothed[i], 0.f) << "point " << i << " labelled off every blob";
  }
  EXPECT_GT(labelled, run.labels.size() / 20);
#ifdef _OPENMP
  const std::vector<std::uint32_t> labels = run.labels;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  segment(run, nullptr, nullptr, true, sampled);
  omp_set_num_threads(threads);
  EXPECT_EQ(run.labels, labels);
#endif
}

/* The positions the neighbour search sees keep each point's chart position and scale its height
 * by the weight (checked against the surface's own projection); the default weight follows the
 * spacing over the noise, and is 1 without noise. */
TEST(HeightRefinement, LoweredPositionsScaleTheHeightsOnly)
{
  SyntheticLimbParameters p = SyntheticLimbParameters::preset("arm");
  p.point_count = 5000;
  LimbRun run = generate(p, true);
  segment(run);
  std::vector<int> kept;
  for (std::size_t i = 0; i < run.coordinates.size(); ++i)
    if (run.coordinates[i].allFinite())
      kept.push_back(static_cast<int>(i));
  const auto n = static_cast<Eigen::Index>(kept.size());
  ASSERT_GT(n, 4000);
  Eigen::Matrix3Xf points(3, n);
  Eigen::Matrix2Xd chart(2, n);
  Eigen::VectorXd heights(n);
  for (Eigen::Index c = 0; c < n; ++c)
  {
    const Eigen::Vector3d coordinates = run.coordinates[kept[c]].cast<double>();
    points.col(c) = (*run.cloud)[kept[c]].getVector3fMap();
    chart.col(c) = coordinates.head<2>();
    heights(c) = coordinates(2) - run.base->radius(coordinates(0), coordinates(1));
  }
  const double weight = 0.3, r = run.radius();
  const Eigen::Matrix3Xf lowered = pcl_decoration::detail::loweredPositions(*run.base, points, chart, heights, weight);
  ASSERT_EQ(lowered.cols(), n);
  double worst_s = 0., worst_theta = 0., worst_height = 0.;
  for (Eigen::Index c = 0; c < n; ++c)
  {
    const Eigen::Vector3d q = run.base->project(lowered.col(c).cast<double>());
    worst_s = std::max(worst_s, std::abs(q(0) - chart(0, c)) / r);
    worst_theta = std::max(worst_theta, std::abs(std::remainder(q(1) - chart(1, c), 2. * M_PI)));
    worst_height = std::max(worst_height, std::abs(q(2) - run.base->radius(q(0), q(1)) - weight * heights(c)) / r);
  }
  EXPECT_LT(worst_s, 1e-4);
  EXPECT_LT(worst_theta, 1e-4);
  EXPECT_LT(worst_height, 1e-4);

  // The default: the spacing over the chart's area against twice the noise.
  const double length = chart.row(0).maxCoeff() - chart.row(0).minCoeff();
  const double spacing = std::sqrt(length * 2. * M_PI * r / static_cast<double>(n));
  EXPECT_NEAR(pcl_decoration::detail::defaultHeightWeight(chart, r, 4. * spacing), 0.125, 1e-9);
  EXPECT_EQ(pcl_decoration::detail::defaultHeightWeight(chart, r, 0.1 * spacing), 1.);
  EXPECT_EQ(pcl_decoration::detail::defaultHeightWeight(chart, r, 0.), 1.);
  EXPECT_EQ(pcl_decoration::detail::defaultHeightWeight(chart, r, std::numeric_limits<double>::quiet_NaN()), 1.);
  EXPECT_EQ(pcl_decoration::detail::defaultHeightWeight(Eigen::Matrix2Xd(2, 0), r, 0.01), 1.);
}

/* The chart-grid neighbour search is exact: the same k nearest (3D distance) as a brute-force scan,
 * on a strongly bent limb (where the chart distance on the inside of the bend exceeds the 3D
 * distance), with an overlapping second scan pass (near-duplicate points) and strays. */
TEST(HeightRefinement, SurfaceNeighboursAreTheExactNearest)
{
  SyntheticLimbParameters parameters = SyntheticLimbParameters::preset("arm");
  parameters.point_count = 12000;
  parameters.bend = 1.2;
  parameters.overlap_fraction = 0.3;
  parameters.seed = 21;
  LimbRun run = generate(parameters, true);
  segment(run);
  const int k = 24;
  std::vector<int> kept;
  double min_base_radius = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < run.coordinates.size(); ++i)
    if (run.coordinates[i].allFinite())
    {
      kept.push_back(static_cast<int>(i));
      min_base_radius = std::min(min_base_radius, run.base->radius(run.coordinates[i](0), run.coordinates[i](1)));
    }
  ASSERT_GT(kept.size(), 10000u);
  const auto n = static_cast<Eigen::Index>(kept.size());
  Eigen::Matrix3Xf points(3, n);
  Eigen::Matrix2Xd chart(2, n);
  for (Eigen::Index c = 0; c < n; ++c)
  {
    points.col(c) = (*run.cloud)[kept[c]].getVector3fMap();
    chart.col(c) = run.coordinates[kept[c]].head<2>().cast<double>();
  }
  // Strays: every 250th point moved outwards from the axis by 0.2 to 3 radii (the same chart
  // position), whose k nearest lie many cells away.
  std::vector<Eigen::Index> strays;
  for (Eigen::Index c = 0; c < n; c += 250)
  {
    Eigen::Matrix3d frame;
    const Eigen::Vector3d centre = run.base->centre(chart(0, c), frame);
    const double factor = 1.2 + 2.8 * static_cast<double>(strays.size() % 7) / 6.;
    points.col(c) = (centre + factor * (points.col(c).cast<double>() - centre)).cast<float>();
    strays.push_back(c);
  }
  pcl_decoration::detail::NeighbourTable neighbours;
  std::vector<float> sqr_distances;
  double max_radius = 0.;
  for (const int i : kept)
    max_radius = std::max(max_radius, static_cast<double>(run.coordinates[i](2)));
  const double clearance = pcl_decoration::detail::chartClearance(*run.base, max_radius);
  EXPECT_LT(clearance, 0.9);  // the bend compresses the inside
  pcl_decoration::detail::surfaceNeighbours(points, chart, min_base_radius, clearance, k, neighbours, &sqr_distances);
  ASSERT_EQ(neighbours.size(), static_cast<std::size_t>(n * k));
  // Every 7th point and every stray against all points: the same distances (to rounding), and the
  // same neighbours wherever the distance is not tied (to rounding) with the next or previous.
  std::size_t wrong_distance = 0, wrong_neighbour = 0;
  std::vector<std::pair<double, int>> all(static_cast<std::size_t>(n));
  std::vector<Eigen::Index> checked = strays;
  for (Eigen::Index i = 0; i < n; i += 7)
    checked.push_back(i);
  for (const Eigen::Index i : checked)
  {
    for (Eigen::Index j = 0; j < n; ++j)
      all[j] = {(points.col(j) - points.col(i)).cast<double>().squaredNorm(), static_cast<int>(j)};
    std::partial_sort(all.begin(), all.begin() + k + 1, all.end());
    for (int j = 0; j < k; ++j)
    {
      const double tolerance = 1e-5 * all[k].first + 1e-12;
      wrong_distance += std::abs(sqr_distances[i * k + j] - all[j].first) > tolerance;
      const bool tied =
          (j > 0 && all[j].first - all[j - 1].first <= tolerance) || all[j + 1].first - all[j].first <= tolerance;
      wrong_neighbour += !tied && neighbours[i * k + j] != all[j].second;
    }
  }
  EXPECT_EQ(wrong_distance, 0u);
  EXPECT_EQ(wrong_neighbour, 0u);
}

TEST(HeightRefinement, ChartCellOrderIsASpatialPermutation)
{
  // 20000 points shuffled over a chart 10 long around a tube of radius 1, the second half a copy
  // of the first: the order must list every column once, walk the chart in small steps, and keep
  // the column order between coinciding points (a stable sort).
  const Eigen::Index half = 10000, n = 2 * half;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> along(0., 10.), around(0., 2. * M_PI);
  Eigen::Matrix2Xd chart(2, n);
  for (Eigen::Index c = 0; c < half; ++c)
    chart.col(c) << along(random), around(random);
  chart.rightCols(half) = chart.leftCols(half);
  const auto step = [&](Eigen::Index a, Eigen::Index b) {
    const double dt = std::abs(chart(1, a) - chart(1, b));
    return std::hypot(chart(0, a) - chart(0, b), std::min(dt, 2. * M_PI - dt));
  };
  const std::vector<int> order = pcl_decoration::detail::chartCellOrder(chart, 1., 16.);
  ASSERT_EQ(order.size(), static_cast<std::size_t>(n));
  std::vector<int> sorted(order), identity(order.size());
  std::sort(sorted.begin(), sorted.end());
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(sorted, identity);
  std::vector<int> place(order.size());
  for (std::size_t f = 0; f < order.size(); ++f)
    place[static_cast<std::size_t>(order[f])] = static_cast<int>(f);
  double walked = 0., shuffled = 0.;
  for (Eigen::Index f = 1; f < n; ++f)
  {
    walked += step(order[f - 1], order[f]);
    shuffled += step(f - 1, f);
  }
  // Cells of 16 points are 0.22 wide here; random steps average about 3.5.
  const double side = std::sqrt(10. * 2. * M_PI * 16. / static_cast<double>(n));
  EXPECT_LT(walked / static_cast<double>(n - 1), 1.5 * side);
  EXPECT_GT(shuffled / static_cast<double>(n - 1), 10. * side);
  for (Eigen::Index c = 0; c < half; ++c)
    ASSERT_LT(place[c], place[c + half]) << c;

  // Degenerate charts: the identity where the radius, a coordinate or the extent is not finite, a
  // permutation (and no huge grid) on a huge extent or a single spot.
  Eigen::Matrix2Xd odd = chart.leftCols(100);
  const std::vector<int> first(identity.begin(), identity.begin() + 100);
  EXPECT_EQ(pcl_decoration::detail::chartCellOrder(odd, 0., 16.), first);
  EXPECT_EQ(pcl_decoration::detail::chartCellOrder(odd, std::numeric_limits<double>::infinity(), 16.), first);
  odd(0, 7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pcl_decoration::detail::chartCellOrder(odd, 1., 16.), first);
  odd(0, 7) = 1e308;
  odd(0, 8) = -1e308;  // the extent overflows to infinity
  std::vector<int> huge = pcl_decoration::detail::chartCellOrder(odd, 1e300, 16.);
  std::sort(huge.begin(), huge.end());
  EXPECT_EQ(huge, first);
  odd(0, 8) = 0.;
  huge = pcl_decoration::detail::chartCellOrder(odd, 1e300, 16.);
  std::sort(huge.begin(), huge.end());
  EXPECT_EQ(huge, first);
  odd.colwise() = Eigen::Vector2d(3., 1.);
  EXPECT_EQ(pcl_decoration::detail::chartCellOrder(odd, 1., 16.), first);
}

TEST(HeightRefinement, DeterministicAnyThreadCount)
{
  LimbRun a = generate(SyntheticLimbParameters::preset("beads"), true);
  LimbRun b = a;
  b.base.reset(new BSplineSurface);
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
#endif
  segment(a);
#ifdef _OPENMP
  omp_set_num_threads(std::max(2, threads));
#endif
  segment(b);
#ifdef _OPENMP
  omp_set_num_threads(threads);
#endif
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.decoration, b.decoration);
  ASSERT_EQ(a.heights.size(), b.heights.size());
  for (std::size_t i = 0; i < a.heights.size(); ++i)
    ASSERT_EQ(a.heights[i], b.heights[i]);
}

TEST(HeightRefinement, OwnProjectionAgreesWithTheFittingsCoordinates)
{
  LimbRun a = generate(SyntheticLimbParameters::preset("arm"), true);
  LimbRun b = a;
  b.base.reset(new BSplineSurface);
  segment(a);
  segment(b, nullptr, nullptr, false);
  ASSERT_EQ(a.labels.size(), b.labels.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.labels.size(); ++i)
    differ += a.labels[i] != b.labels[i];
  EXPECT_LE(differ, a.labels.size() / 1000);
}

TEST(HeightRefinement, BadInputGivesEmptyResults)
{
  HeightRefinement<pcl::PointXYZ> refinement;
  pcl::Indices decoration{1, 2, 3};
  refinement.segment(decoration);  // no cloud
  EXPECT_TRUE(decoration.empty());
  EXPECT_FALSE(refinement.getErrorMessage().empty());

  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(100, pcl::PointXYZ(1.f, 2.f, 3.f));
  refinement.setInputCloud(cloud);
  refinement.segment(decoration);  // no surface
  EXPECT_TRUE(decoration.empty());
  refinement.setBaseSurface(std::make_shared<BSplineSurface>());
  refinement.segment(decoration);  // empty surface
  EXPECT_TRUE(decoration.empty());
  EXPECT_TRUE(refinement.getLabels().empty());

  LimbRun run = generate(SyntheticLimbParameters::preset("plain"), true);
  segment(run);
  pcl::PointCloud<pcl::PointXYZ>::Ptr few(new pcl::PointCloud<pcl::PointXYZ>);
  for (std::size_t i = 0; i < 10; ++i)
    few->push_back(pcl::PointXYZ((*run.cloud)[i].x, (*run.cloud)[i].y, (*run.cloud)[i].z));
  refinement.setInputCloud(few);
  refinement.setBaseSurface(run.base);
  refinement.segment(decoration);  // too few points
  EXPECT_TRUE(decoration.empty());
  EXPECT_FALSE(refinement.getErrorMessage().empty());

  pcl::copyPointCloud(*run.cloud, *cloud);
  refinement.setInputCloud(cloud);
  const pcl_decoration::LimbChart::Ptr of_few(new pcl_decoration::LimbChart);
  ASSERT_TRUE(of_few->compute(*few, run.axis));
  refinement.setLimbChart(of_few);  // the chart of another cloud
  refinement.segment(decoration);
  EXPECT_TRUE(decoration.empty());
  EXPECT_NE(refinement.getErrorMessage().find("the limb chart is of a cloud of 10 points"), std::string::npos)
      << refinement.getErrorMessage();
  refinement.setLimbChart(nullptr);

  pcl_decoration::HeightRefinementParameters nonsensical;
  nonsensical.peak_fraction = 1.5;
  refinement.setParameters(nonsensical);
  pcl::copyPointCloud(*run.cloud, *cloud);
  refinement.setInputCloud(cloud);
  refinement.segment(decoration);
  EXPECT_TRUE(decoration.empty());
  EXPECT_NE(refinement.getErrorMessage().find("invalid parameter peak_fraction = 1.5"), std::string::npos);
}
