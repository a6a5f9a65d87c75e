/**
 * \file test_segmentation.cpp
 * \brief Tests of the template method (paper §3.3-3.4): the standard-form template, the
 *        correlation, candidates and regions on profiles with known edges, the FilterIndices
 *        contract of TemplateDecorationSegmentation, and the accuracy of the whole pipeline on
 *        synthetic limbs with ground truth (fresh seeds, presets and variations).
 */

#include <pcl_decoration/base_surface_hole_filling.h>
#include <pcl_decoration/bspline_surface_fitting.h>
#include <pcl_decoration/chunked_decoration_segmentation.h>
#include <pcl_decoration/cross_section_centring.h>
#include <pcl_decoration/decoration_candidates.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/decoration_solid.h>
#include <pcl_decoration/differentiation_graph_feature.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/height_refinement.h>
#include <pcl_decoration/impl/ball_maximum.h>
#include <pcl_decoration/impl/euclidean_clusters.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/l1_medial_skeleton.h>
#include <pcl_decoration/level_set_skeleton.h>
#include <pcl_decoration/limb_graft.h>
#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/polygon_mesh_checks.h>
#include <pcl_decoration/rectangular_surface_classification.h>
#include <pcl_decoration/standard_form_template.h>
#include <pcl_decoration/synthetic_limb.h>
#include <pcl_decoration/template_decoration_segmentation.h>

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <gtest/gtest.h>

#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <tuple>
#include <type_traits>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace
{
using namespace pcl_decoration;
using pcl_decoration_test::sweepCases;

/** \brief An open profile of a raised band: d = 0 outside, \a height on [lo + bevel, hi - bevel],
 *  linear bevels, sampled every \a spacing with Gaussian noise \a noise. */
Profile
bandProfile(double lo, double hi, double height, double bevel, double spacing, double noise, double period,
            std::uint32_t seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0., noise);
  Profile profile;
  profile.period = period;
  const double length = period > 0. ? period : 10.;
  for (double l = 0.; l < length; l += spacing)
  {
    double d = 0.;
    // On a ring the band may cross l = 0: measure from lo round the period.
    const double x = period > 0. ? std::fmod(l - lo + 2. * period, period) + lo : l;
    if (x > lo && x < hi)
      d = height * std::min({1., (x - lo) / bevel, (hi - x) / bevel});
    profile.l.push_back(static_cast<float>(l));
    profile.d.push_back(static_cast<float>(d + gauss(rng)));
    profile.indices.push_back(static_cast<pcl::index_t>(profile.indices.size()));
  }
  return profile;
}

CandidateParameters
candidateParameters(double h)
{
  CandidateParameters p;
  p.level = 0.25;
  p.radius = 12. * h;
  p.edge_width = 24. * h;
  p.min_step = 1.5 * h;
  p.spacing = h;
  p.form.a = 2. * h;
  p.form.b = p.form.a + 24. * h;
  p.form.level = 4. * h;
  return p;
}

struct Limb
{
  SyntheticLimb limb;
  pcl::PointCloud<pcl::PointXYZL> labelled;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  std::vector<std::uint32_t> truth;

  explicit Limb(const SyntheticLimbParameters& p) : limb(p)
  {
    limb.generate(labelled);
    pcl::copyPointCloud(labelled, *cloud);
    for (const auto& point : labelled)
      truth.push_back(point.label);
  }

  /** \brief The cloud's profiles (RectangularSurfaceClassification) around the true centreline. */
  RectangularSurfaceProfiles::ConstPtr
  profiles() const
  {
    pcl::PointCloud<AxisPoint>::Ptr axis(new pcl::PointCloud<AxisPoint>);
    limb.centreline(*axis);
    RectangularSurfaceClassification<pcl::PointXYZ> rsc;
    rsc.setInputCloud(cloud);
    rsc.setAxis(axis);
    pcl::PointCloud<RectangularSurfacePoint> surface;
    rsc.compute(surface);
    return rsc.getProfiles();
  }
};

SyntheticLimbParameters
preset(const std::string& name, std::uint32_t seed)
{
  auto p = SyntheticLimbParameters::preset(name);
  p.seed = seed;
  return p;
}

/** \brief The pipeline with default parameters but \a method on a limb: its score and its parts. */
SegmentationScore
segmentLimb(const Limb& limb, std::vector<pcl::PointIndices>& parts, SegmentationMethod method)
{
  DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(limb.cloud);
  DecorationSegmentationParameters with_method;
  with_method.method = method;
  pipeline.setParameters(with_method);
  pipeline.segment(parts);
  EXPECT_TRUE(pipeline.getErrorMessage().empty()) << pipeline.getErrorMessage();
  return evaluateLabels(limb.truth, partLabels(parts, limb.cloud->size()));
}

/** \brief Fraction of the points of a plain tube (no decoration) that \a method puts in a part. */
double
flaggedOnPlainTube(std::uint32_t seed, SegmentationMethod method)
{
  const Limb limb(preset("plain", seed));
  std::vector<pcl::PointIndices> parts;
  segmentLimb(limb, parts, method);
  std::size_t flagged = 0;
  for (const auto& part : parts)
    flagged += part.indices.size();
  return static_cast<double>(flagged) / static_cast<double>(limb.cloud->size());
}
}  // namespace

// --- The local-peak rule's ball maximum against a kd-tree radius search ----------------------

TEST(PeakRule, BallMaximumIsTheLargestValueARadiusSearchFinds)
{
  // The peak rule's "largest peak within the peak radius" on its grid, against pcl::search::KdTree
  // radiusSearch over the same points (what the rule used before): a noisy tube with duplicates, a
  // far stray, values with ties (a region's points share its peak) and a NaN; queries on the tube
  // and outside its box; a radius of the tube's scale, one far below the spacing (the grid's cells
  // then grow) and one beyond the whole cloud; a floor above every value.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  std::normal_distribution<float> noise(0.f, 0.02f);
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 4000; ++i)
  {
    const float t = 6.2831853f * unit(rng), s = 10.f * unit(rng), r = 1.f + noise(rng);
    cloud->push_back(pcl::PointXYZ(s, r * std::cos(t), r * std::sin(t)));
  }
  for (int i = 0; i < 200; ++i)
    cloud->push_back((*cloud)[i]);                    // duplicates
  cloud->push_back(pcl::PointXYZ(80.f, -30.f, 2.f));  // a far stray
  std::vector<float> values(cloud->size());
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = 0.1f * static_cast<float>(std::uniform_int_distribution<int>(0, 20)(rng));
  values[17] = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Matrix3Xf points = cloud->getMatrixXfMap(3, 4, 0);
  pcl::search::KdTree<pcl::PointXYZ> tree(false);
  tree.setInputCloud(cloud);
  std::vector<pcl::PointXYZ> queries;
  for (std::size_t i = 0; i < cloud->size(); i += 13)
    queries.push_back((*cloud)[i]);
  queries.emplace_back(-50.f, 40.f, 3.f);
  queries.emplace_back(5.f, 0.f, 0.f);  // the axis: the tube within the largest radius only
  std::size_t compared = 0, raised = 0;
  for (const double radius : {0.3, 1e-4, 200.})
  {
    const pcl_decoration::detail::BallMaximum ball(points, values, radius);
    for (const pcl::PointXYZ& q : queries)
      for (const float floor : {0.f, 0.75f, 5.f})
      {
        pcl::Indices found;
        std::vector<float> distances;
        tree.radiusSearch(q, radius, found, distances);
        float expected = floor;
        for (const auto k : found)
          expected = std::max(expected, values[k]);
        EXPECT_EQ(ball.maximum(q.getVector3fMap(), floor), expected)
            << "radius " << radius << " floor " << floor << " query " << q;
        ++compared;
        raised += expected > floor;
      }
  }
  EXPECT_GT(compared, 2900u);
  EXPECT_GT(raised, 500u);  // the radii find values above the floors, not only the floors
  // No points, or no radius (zero, infinite, NaN): the floor.
  const pcl_decoration::detail::BallMaximum empty(Eigen::Matrix3Xf(3, 0), {}, 1.);
  EXPECT_EQ(empty.maximum(Eigen::Vector3f::Zero(), 0.25f), 0.25f);
  for (const double radius : {0., std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
  {
    const pcl_decoration::detail::BallMaximum no_radius(points, values, radius);
    EXPECT_EQ(no_radius.maximum(points.col(0), 0.25f), 0.25f) << radius;
  }
}

// --- The standard form and Eq. 2 -------------------------------------------------------------

TEST(TemplateSegmentation, StandardFormGraphHasFootAndTopLobes)
{
  const double h = 0.01;
  StandardForm form{2. * h, 26. * h, 4. * h, 16};
  const auto rising = standardFormTemplate(form, 12. * h, 0.25 * h, true, true);
  const auto falling = standardFormTemplate(form, 12. * h, 0.25 * h, true, false);
  ASSERT_EQ(rising.size(), 33u);
  ASSERT_EQ(falling.size(), 33u);
  // The rising step bends towards +d at its foot (left, concave: alpha > 0) and towards -d at its
  // top (right, convex: alpha < 0); the falling step is its mirror image.
  const auto left = std::max_element(rising.begin(), rising.begin() + 16);
  const auto right = std::min_element(rising.begin() + 17, rising.end());
  EXPECT_GT(*left, 0.3f);
  EXPECT_LT(*right, -0.3f);
  for (std::size_t i = 0; i < rising.size(); ++i)
    EXPECT_NEAR(rising[i], falling[rising.size() - 1 - i], 1e-4);
  // The far ends are flat background and flat decoration: no bend.
  EXPECT_NEAR(rising.front(), 0.f, 1e-4);
  EXPECT_NEAR(rising.back(), 0.f, 1e-4);
  // The unsigned template is the magnitude of the signed one.
  const auto magnitude = standardFormTemplate(form, 12. * h, 0.25 * h, false, true);
  for (std::size_t i = 0; i < rising.size(); ++i)
    EXPECT_NEAR(magnitude[i], std::abs(rising[i]), 1e-4);
  // A degenerate form gives no template.
  EXPECT_TRUE(standardFormTemplate({0., 1., 1., 16}, 1., 0.1, true, true).empty());
  EXPECT_TRUE(standardFormTemplate({0.5, 0.4, 1., 16}, 1., 0.1, true, true).empty());
}

TEST(TemplateSegmentation, CorrelationIsNormalisedAndZeroMean)
{
  const std::vector<float> s{0.f, 1.f, 3.f, 2.f, -1.f, 0.5f};
  std::vector<float> affine, negated, constant(s.size(), 2.f);
  for (const float v : s)
  {
    affine.push_back(3.f * v + 7.f);
    negated.push_back(-v);
  }
  EXPECT_NEAR(templateCorrelation(affine, s), 1., 1e-9);
  EXPECT_NEAR(templateCorrelation(negated, s), -1., 1e-9);
  EXPECT_EQ(templateCorrelation(constant, s), 0.);
  // Independent computation of the same formula.
  const std::vector<float> u{0.3f, -0.2f, 1.1f, 0.7f, 0.0f, -0.4f};
  const double mu = std::accumulate(u.begin(), u.end(), 0.) / u.size();
  const double ms = std::accumulate(s.begin(), s.end(), 0.) / s.size();
  double suv = 0., suu = 0., sss = 0.;
  for (std::size_t i = 0; i < u.size(); ++i)
  {
    suv += (u[i] - mu) * (s[i] - ms);
    suu += (u[i] - mu) * (u[i] - mu);
    sss += (s[i] - ms) * (s[i] - ms);
  }
  EXPECT_NEAR(templateCorrelation(u, s), suv / std::sqrt(suu * sss), 1e-6);
  // NaN pairs are skipped; too many NaN give 0.
  std::vector<float> holes = affine;
  holes[1] = std::nanf("");
  EXPECT_NEAR(templateCorrelation(holes, s), 1., 1e-9);
  std::vector<float> empty(s.size(), std::nanf(""));
  EXPECT_EQ(templateCorrelation(empty, s), 0.);
  EXPECT_EQ(templateCorrelation(u, std::vector<float>(3, 1.f)), 0.);
}

// --- Candidates and regions on profiles with known edges --------------------------------------

TEST(TemplateSegmentation, FindsBothEdgesOfANoisyBandAtHalfHeight)
{
  const double h = 0.01;
  const double lo = 4., hi = 4.8, height = 0.15, bevel = 0.12;
  const Profile profile = bandProfile(lo, hi, height, bevel, 0.25 * h, 0.01, 0., 5);
  const auto graph = computeDifferentiationGraph(profile, 12. * h, true);
  const auto p = candidateParameters(h);
  const auto rising = standardFormTemplate(p.form, p.radius, 0.25 * h, true, true);
  const auto falling = standardFormTemplate(p.form, p.radius, 0.25 * h, true, false);
  const auto candidates = decorationCandidates(graph, p, rising, falling);
  const auto regions = decorationRegions(candidates, 0.3, 0., 1., false);
  ASSERT_EQ(regions.size(), 1u);
  // The half-height edges lie half a bevel inside lo and hi.
  EXPECT_NEAR(regions[0].start, lo + 0.5 * bevel, 3. * h);
  EXPECT_NEAR(regions[0].end, hi - 0.5 * bevel, 3. * h);
  for (const auto& c : candidates)
    if (c.mu > 0.3)
    {
      EXPECT_GT(c.step, 0.5 * height);  // the level difference across the edge
      EXPECT_GT(c.mu, 0.5f);
    }
  // Extending to the nearest E_min moves both ends out to the feet of the bevels.
  const auto extended = decorationRegions(candidates, 0.3, 0., 1., true);
  ASSERT_EQ(extended.size(), 1u);
  EXPECT_LT(extended[0].start, regions[0].start - 0.25 * bevel);
  EXPECT_GT(extended[0].end, regions[0].end + 0.25 * bevel);
  // A threshold above every mu_k leaves no region.
  EXPECT_TRUE(decorationRegions(candidates, 1.0, 0., 1., false).empty());
}

TEST(TemplateSegmentation, SmoothNoisyProfileHasNoRegion)
{
  const double h = 0.01;
  for (std::uint32_t seed = 1; seed <= 5; ++seed)
  {
    const Profile profile = bandProfile(0., 0., 0., 1., 0.25 * h, 0.01, 0., seed);
    const auto graph = computeDifferentiationGraph(profile, 12. * h, true);
    const auto p = candidateParameters(h);
    const auto rising = standardFormTemplate(p.form, p.radius, 0.25 * h, true, true);
    const auto falling = standardFormTemplate(p.form, p.radius, 0.25 * h, true, false);
    EXPECT_TRUE(decorationRegions(decorationCandidates(graph, p, rising, falling), 0.3, 0., 1., false).empty());
  }
}

TEST(TemplateSegmentation, RegionWrapsRoundARing)
{
  const double h = 0.01;
  const double period = 2. * M_PI;  // a ring of radius 1
  // A bump from 6.1 to 6.1 + 0.5 - period: it crosses l = 0.
  const double lo = 6.1, hi = 6.6, bevel = 0.08;
  const Profile profile = bandProfile(lo, hi, 0.12, bevel, 0.25 * h, 0.005, period, 3);
  const auto graph = computeDifferentiationGraph(profile, 12. * h, true);
  const auto p = candidateParameters(h);
  const auto rising = standardFormTemplate(p.form, p.radius, 0.25 * h, true, true);
  const auto falling = standardFormTemplate(p.form, p.radius, 0.25 * h, true, false);
  const auto regions = decorationRegions(decorationCandidates(graph, p, rising, falling), 0.3, period, 1., false);
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_NEAR(std::fmod(regions[0].start, period), lo + 0.5 * bevel, 3. * h);
  EXPECT_NEAR(regions[0].end - regions[0].start, hi - lo - bevel, 6. * h);
  std::vector<unsigned char> flags(profile.size(), 0);
  markRegions(graph, regions, flags);
  for (std::size_t k = 0; k < profile.size(); ++k)
  {
    const double x = std::fmod(profile.l[k] - lo + period, period);
    if (x > 0.5 * bevel + 4. * h && x < hi - lo - 0.5 * bevel - 4. * h)
      EXPECT_TRUE(flags[k]) << "l " << profile.l[k];
    if (x > hi - lo + 4. * h && x < period - 4. * h)
      EXPECT_FALSE(flags[k]) << "l " << profile.l[k];
  }
}

TEST(TemplateSegmentation, RegionHeightsAboveATiltedBackground)
{
  // A band on a tilted background d = 0.3 + 0.05 l, with a taller band 0.3 further on (inside
  // the background window: the refits must leave it out), noise 0.002.
  const double h = 0.01, lo = 4., hi = 4.6, height = 0.1, bevel = 0.1;
  Profile profile = bandProfile(lo, hi, height, bevel, 0.25 * h, 0.002, 0., 9);
  for (std::size_t k = 0; k < profile.size(); ++k)
  {
    const double l = profile.l[k];
    if (l > hi + 0.1 && l < hi + 0.3)
      profile.d[k] += 0.2f;
    profile.d[k] += static_cast<float>(0.3 + 0.05 * l);
  }
  DifferentiationGraph graph;
  static_cast<Profile&>(graph) = profile;
  graph.alpha.assign(profile.size(), 0.f);
  const DecorationRegion region{lo + 0.5 * bevel, hi - 0.5 * bevel, 0.f};
  const RegionHeights rh = regionHeights(graph, region, 12. * h, 6. * h);
  ASSERT_TRUE(rh.measured);
  ASSERT_EQ(rh.samples.size(), rh.heights.size());
  ASSERT_FALSE(rh.samples.empty());
  EXPECT_NEAR(rh.peak, height, 0.005);
  for (std::size_t t = 0; t < rh.samples.size(); ++t)
  {
    const double l = profile.l[rh.samples[t]];
    EXPECT_GE(l, region.start - 1e-6);
    EXPECT_LE(l, region.end + 1e-6);
    const double truth = height * std::min({1., (l - lo) / bevel, (hi - l) / bevel});
    EXPECT_NEAR(rh.heights[t], truth, 0.01) << "l " << l;
  }
  // Without background samples on either side nothing is measured.
  const DecorationRegion everything{-1., 20., 0.f};
  EXPECT_FALSE(regionHeights(graph, everything, 12. * h, 6. * h).measured);
}

// --- The FilterIndices contract ---------------------------------------------------------------

TEST(TemplateSegmentation, NegativeIsTheComplementAndRemovedIndicesMatch)
{
  const Limb limb(preset("arm", 21));
  const RectangularSurfaceProfiles::ConstPtr profiles = limb.profiles();

  TemplateDecorationSegmentation<pcl::PointXYZ> tds(true);
  tds.setInputCloud(limb.cloud);
  tds.setProfiles(profiles);
  pcl::Indices decoration, background;
  tds.filter(decoration);
  const pcl::Indices removed = *tds.getRemovedIndices();
  tds.setNegative(true);
  tds.filter(background);
  ASSERT_FALSE(decoration.empty());
  EXPECT_EQ(decoration.size() + background.size(), limb.cloud->size());
  std::vector<int> seen(limb.cloud->size(), 0);
  for (const auto i : decoration)
    ++seen[i];
  for (const auto i : background)
    ++seen[i];
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
  pcl::Indices a = removed, b = background;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  // The decoration found agrees with the ground truth far better than chance.
  std::vector<std::uint32_t> labels(limb.cloud->size(), 0);
  for (const auto i : decoration)
    labels[i] = 1;
  EXPECT_LT(evaluateLabels(limb.truth, labels).ER, 0.35);
  // The candidates are inspectable, with mu_k in [-1, 1].
  std::size_t accepted = 0;
  for (std::size_t j = 0; j < tds.getStripCount(); ++j)
    for (const auto& c : tds.getStripCandidates(j))
    {
      EXPECT_GE(c.mu, -1.f - 1e-5f);
      EXPECT_LE(c.mu, 1.f + 1e-5f);
      accepted += c.mu > tds.getParameters().threshold;
    }
  EXPECT_GT(accepted, 0u);
  // Organised output: same size, removed points set to NaN.
  pcl::PointCloud<pcl::PointXYZ> organised;
  tds.setNegative(false);
  tds.setKeepOrganized(true);
  tds.filter(organised);
  ASSERT_EQ(organised.size(), limb.cloud->size());
  std::size_t finite = 0;
  for (const auto& point : organised)
    finite += std::isfinite(point.x);
  EXPECT_EQ(finite, decoration.size());
}

// DifferentiationGraphFeature's graphs at its defaults, handed to the template stage: unsigned (the
// paper's alpha), the default foot-top rule refuses them in one line instead of finding nothing;
// signed, at the radius both default to (12 h), they give the very labels the stage finds from the
// profiles by itself.
TEST(TemplateSegmentation, GivenGraphsAtTheFeaturesDefaults)
{
  const Limb limb(preset("arm", 21));
  const RectangularSurfaceProfiles::ConstPtr profiles = limb.profiles();
  TemplateDecorationSegmentation<pcl::PointXYZ> own;
  own.setInputCloud(limb.cloud);
  own.setProfiles(profiles);
  pcl::Indices expected;
  own.filter(expected);
  ASSERT_FALSE(expected.empty());

  DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> feature;
  feature.setInputCloud(limb.cloud);
  feature.setProfiles(profiles);
  pcl::PointCloud<TangentVariation> alpha;
  feature.compute(alpha);
  const double h = profiles->point_spacing;
  EXPECT_DOUBLE_EQ(feature.getUsedRadius(), kGraphRadiusSpacings * h);
  TemplateDecorationSegmentation<pcl::PointXYZ> given;
  given.setInputCloud(limb.cloud);
  given.setDifferentiationGraphs(feature.getRingGraphs(), feature.getStripGraphs(), feature.getUsedRadius(), h);
  pcl::Indices decoration = {0};
  given.filter(decoration);
  EXPECT_TRUE(decoration.empty());
  EXPECT_NE(given.getErrorMessage().find("setSignedAngle(true)"), std::string::npos) << given.getErrorMessage();

  feature.setSignedAngle(true);
  feature.compute(alpha);
  given.setDifferentiationGraphs(feature.getRingGraphs(), feature.getStripGraphs(), feature.getUsedRadius(), h);
  given.filter(decoration);
  EXPECT_EQ(given.getErrorMessage(), "");
  EXPECT_EQ(decoration, expected);
}

// Every class holds itself in PCL's smart pointers, Ptr and ConstPtr (shared_ptr, as PCL 1.13's).
template <typename T>
constexpr bool
hasPointers()
{
  return std::is_same_v<typename T::Ptr, std::shared_ptr<T>> &&
         std::is_same_v<typename T::ConstPtr, std::shared_ptr<const T>>;
}
static_assert(hasPointers<MedialAxisEstimation<pcl::PointXYZ>>() && hasPointers<L1MedialSkeleton>() &&
              hasPointers<LevelSetSkeleton>() && hasPointers<CrossSectionCentring>() &&
              hasPointers<RectangularSurfaceClassification<pcl::PointXYZ>>() &&
              hasPointers<DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation>>() &&
              hasPointers<TemplateDecorationSegmentation<pcl::PointXYZ>>() &&
              hasPointers<BSplineSurfaceFitting<pcl::PointXYZ>>() && hasPointers<BSplineSurface>() &&
              hasPointers<HeightRefinement<pcl::PointXYZ>>() && hasPointers<BaseSurfaceHoleFilling<pcl::PointXYZ>>() &&
              hasPointers<DecorationSolid<pcl::PointXYZ>>() &&
              hasPointers<DecorationSegmentationPipeline<pcl::PointXYZ>>() &&
              hasPointers<ChunkedDecorationSegmentation<pcl::PointXYZ>>() && hasPointers<SyntheticLimb>() &&
              hasPointers<LimbGraft>());

TEST(TemplateSegmentation, LocalHalfPeakRuleKeepsTheBeadsOwnHalfHeight)
{
  // On a ring of beads the union of ring and strip regions also labels every bead's flanks (a
  // profile cutting a bead off its crest sees a lower bump); the local half-peak rule removes
  // them, and removes only marked points.
  const Limb limb(preset("beads", 23));
  const RectangularSurfaceProfiles::ConstPtr profiles = limb.profiles();
  TemplateDecorationSegmentation<pcl::PointXYZ> tds;
  tds.setInputCloud(limb.cloud);
  tds.setProfiles(profiles);
  EXPECT_EQ(tds.getParameters().peak_fraction, 0.5);
  const auto score = [&](const pcl::Indices& decoration) {
    std::vector<std::uint32_t> labels(limb.cloud->size(), 0);
    for (const auto i : decoration)
      labels[i] = 1;
    return evaluateLabels(limb.truth, labels);
  };
  pcl::Indices with_rule, union_only;
  tds.filter(with_rule);
  const std::vector<float> heights = tds.getPointHeights(), peaks = tds.getLocalPeaks();
  TemplateSegmentationParameters union_rule;
  union_rule.peak_fraction = 0.;
  tds.setParameters(union_rule);
  tds.filter(union_only);
  ASSERT_EQ(heights.size(), limb.cloud->size());
  EXPECT_TRUE(std::includes(union_only.begin(), union_only.end(), with_rule.begin(), with_rule.end()));
  // Every kept point reaches half its local peak, every dropped one does not.
  for (const auto i : with_rule)
    if (std::isfinite(heights[i]))  // NaN: held only by regions with too little background
      EXPECT_GE(heights[i], 0.5f * peaks[i]);
  std::size_t dropped = 0;
  for (const auto i : union_only)
    if (!std::binary_search(with_rule.begin(), with_rule.end(), i))
    {
      ++dropped;
      EXPECT_LT(heights[i], 0.5f * peaks[i]);
    }
  EXPECT_GT(dropped, 0u);
  // The local peaks are the beads' height (0.13 R), measured.
  std::vector<float> kept_peaks;
  for (const auto i : with_rule)
    if (peaks[i] > 0.f)
      kept_peaks.push_back(peaks[i]);
  std::nth_element(kept_peaks.begin(), kept_peaks.begin() + kept_peaks.size() / 2, kept_peaks.end());
  EXPECT_NEAR(kept_peaks[kept_peaks.size() / 2], 0.13 * limb.limb.meanRadius(), 0.03 * limb.limb.meanRadius());
  // Mostly flanks go: the over-detection falls by more than half, the under-detection rises less.
  const auto before = score(union_only), after = score(with_rule);
  EXPECT_LT(after.overdetected_ratio, 0.5 * before.overdetected_ratio);
  EXPECT_LT(after.undetected_ratio - before.undetected_ratio,
            0.5 * (before.overdetected_ratio - after.overdetected_ratio));
  EXPECT_LT(after.ER, before.ER);
  // A peak fraction above 1 is refused.
  TemplateSegmentationParameters above_one;
  above_one.peak_fraction = 1.5;
  tds.setParameters(above_one);
  pcl::Indices out{1};
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  tds.filter(out);
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(tds.getErrorMessage().empty());
}

TEST(TemplateSegmentation, BadInputGivesEmptyOutput)
{
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  TemplateDecorationSegmentation<pcl::PointXYZ> tds;
  pcl::Indices out{1, 2, 3};
  tds.filter(out);  // no input
  EXPECT_TRUE(out.empty());
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int k = 0; k < 100; ++k)
    cloud->push_back(pcl::PointXYZ(0.01f * k, 0.f, 0.f));
  tds.setInputCloud(cloud);
  out = {1};
  tds.filter(out);  // no profiles
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(tds.getErrorMessage().empty());
  auto profiles = std::make_shared<RectangularSurfaceProfiles>();
  Profile bad;
  bad.l = {0.f, 1.f};
  bad.d = {1.f, 1.f};
  bad.indices = {0, 1000};  // not a point of the cloud
  profiles->strips.push_back(bad);
  tds.setProfiles(profiles);
  tds.filter(out);
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(tds.getErrorMessage().empty());
}

// --- Euclidean clusters on a grid against pcl::EuclideanClusterExtraction -------------------------

/** \brief PCL's clusters of \a ids in \a cloud, each ascending, in the order of their smallest id. */
std::vector<pcl::PointIndices>
pclClusters(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, const pcl::Indices& ids, double tolerance, int min_size,
            int max_size)
{
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setInputCloud(cloud);
  ec.setIndices(pcl::IndicesPtr(new pcl::Indices(ids)));
  ec.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>(false)));
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(min_size);
  ec.setMaxClusterSize(max_size);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  for (auto& c : clusters)
    std::sort(c.indices.begin(), c.indices.end());
  std::sort(clusters.begin(), clusters.end(), [](const pcl::PointIndices& a, const pcl::PointIndices& b) {
    return a.indices.front() < b.indices.front();
  });
  return clusters;
}

TEST(EuclideanClusters, SameSetsAsPclsEuclideanClusterExtraction)
{
  // Blobs of points on a noisy sheet, many of them just about a tolerance apart; a subset of the
  // cloud's indices, as the pipeline passes them.
  std::mt19937 rng(17);
  std::normal_distribution<float> noise(0.f, 1.f);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int blob = 0; blob < 60; ++blob)
  {
    const Eigen::Vector3f centre(20.f * unit(rng), 20.f * unit(rng), 0.f);
    const int size = 1 + static_cast<int>(200.f * unit(rng) * unit(rng));
    for (int k = 0; k < size; ++k)
      cloud->push_back(
          pcl::PointXYZ(centre.x() + 0.6f * noise(rng), centre.y() + 0.6f * noise(rng), 0.05f * noise(rng)));
  }
  pcl::Indices ids;
  for (int i = 0; i < static_cast<int>(cloud->size()); ++i)
    if (i % 5 != 3)
      ids.push_back(i);
  Eigen::Matrix3Xf points(3, static_cast<Eigen::Index>(ids.size()));
  for (Eigen::Index c = 0; c < points.cols(); ++c)
    points.col(c) = (*cloud)[ids[c]].getVector3fMap();
  std::size_t compared = 0;
  for (const double tolerance : {0.05, 0.2, 0.45, 1.3})
    for (const auto& [lo, hi] : {std::pair<int, int>{1, 1 << 30}, {5, 120}})
    {
      const auto expected = pclClusters(cloud, ids, tolerance, lo, hi);
      const auto found =
          detail::euclideanClusters(points, ids, tolerance, static_cast<std::size_t>(lo), static_cast<std::size_t>(hi));
      ASSERT_EQ(found.size(), expected.size()) << "tolerance " << tolerance << ", sizes " << lo << "-" << hi;
      for (std::size_t k = 0; k < found.size(); ++k)
        EXPECT_EQ(found[k].indices, expected[k].indices);
      compared += found.size();
    }
  EXPECT_GT(compared, 100u);
  // No tolerance links nothing; a NaN point is its own; mismatched sizes give nothing.
  EXPECT_EQ(detail::euclideanClusters(points, ids, 0., 1, 1 << 30).size(), ids.size());
  points(0, 7) = std::numeric_limits<float>::quiet_NaN();
  const auto with_nan = detail::euclideanClusters(points, ids, 1e6, 1, 1 << 30);
  ASSERT_EQ(with_nan.size(), 2u);
  EXPECT_EQ(with_nan[0].indices.size() + with_nan[1].indices.size(), ids.size());
  EXPECT_TRUE(detail::euclideanClusters(points.leftCols(3), ids, 1., 1, 1 << 30).empty());
}

// --- The pipeline: parts, invariants, accuracy -------------------------------------------------

/** \brief Every point at most one label, only finite points in parts, parts largest first,
 *  timings adding up, the same parts with one thread: for \a method on an arm with NaN points. */
void
expectPartsInvariantsAndDeterminism(SegmentationMethod method)
{
  SyntheticLimbParameters p = preset("arm", 31);
  p.point_count = pcl_decoration_test::sanitizedPointCount(p.point_count);
  Limb limb(p);
  // A few NaN points: they must stay background and never reach the clustering.
  for (std::size_t k = 0; k < limb.cloud->size(); k += 9973)
    (*limb.cloud)[k].x = std::numeric_limits<float>::quiet_NaN();
  std::vector<pcl::PointIndices> parts, again;
  DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(limb.cloud);
  DecorationSegmentationParameters with_method;
  with_method.method = method;
  pipeline.setParameters(with_method);
  pipeline.segment(parts);
  ASSERT_FALSE(parts.empty());
  std::vector<int> count(limb.cloud->size(), 0);
  for (std::size_t k = 0; k < parts.size(); ++k)
  {
    if (k > 0)
      EXPECT_GE(parts[k - 1].indices.size(), parts[k].indices.size());
    for (const auto i : parts[k].indices)
    {
      ++count[i];
      EXPECT_TRUE(std::isfinite((*limb.cloud)[i].x));
    }
  }
  EXPECT_TRUE(std::all_of(count.begin(), count.end(), [](int n) { return n <= 1; }));
  const auto labels = partLabels(parts, limb.cloud->size());
  EXPECT_EQ(labels.size(), limb.cloud->size());
  const auto& t = pipeline.getTimings();
  EXPECT_GE(t.total, t.axis + t.classification + t.graph + t.segmentation + t.base_surface + t.refinement +
                         t.modification + t.clustering - 1e-3);
  EXPECT_EQ(method == SegmentationMethod::Refined, t.base_surface > 0. && t.refinement > 0.);
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  pipeline.segment(again);
  omp_set_num_threads(threads);
#else
  pipeline.segment(again);
#endif
  ASSERT_EQ(parts.size(), again.size());
  for (std::size_t k = 0; k < parts.size(); ++k)
    EXPECT_EQ(parts[k].indices, again[k].indices);
}

TEST(Pipeline, EveryPointOneLabelPartsLargestFirstAndDeterministic)
{
  expectPartsInvariantsAndDeterminism(SegmentationMethod::Template);
}

TEST(Pipeline, ArmPresetMeetsTarget)
{
  for (const std::uint32_t seed : sweepCases<std::uint32_t>({41u, 42u}))
  {
    const Limb limb(preset("arm", seed));
    std::vector<pcl::PointIndices> parts;
    const auto score = segmentLimb(limb, parts, SegmentationMethod::Template);
    const double floor = limb.limb.labellingFloor(limb.labelled);
    EXPECT_LE(score.ER, 0.15) << "seed " << seed << ", floor " << floor;
    EXPECT_GE(score.ER, floor - 0.02);  // nothing beats the floor but chance
    EXPECT_GE(parts.size(), 2u);
  }
}

TEST(Pipeline, OtherDecoratedPresetsMeetTarget)
{
  for (const std::string& name : sweepCases<std::string>({"thin_bands", "elliptic"}))
  {
    const Limb limb(preset(name, 43));
    std::vector<pcl::PointIndices> parts;
    const auto score = segmentLimb(limb, parts, SegmentationMethod::Template);
    EXPECT_LE(score.ER, 0.35) << name << ", floor " << limb.limb.labellingFloor(limb.labelled);
  }
}

// The beads preset: rings and strips that cut a bead's flank see a low bump and label its upper
// half; the local half-peak rule of TemplateDecorationSegmentation removes those flanks (ER
// 0.43-0.50 without it, 0.13-0.16 with it on seeds 7 and 11-13).
TEST(Pipeline, BeadsPresetMeetsTarget)
{
  for (const std::uint32_t seed : sweepCases<std::uint32_t>({43u, 46u}))
  {
    const Limb limb(preset("beads", seed));
    std::vector<pcl::PointIndices> parts;
    const auto score = segmentLimb(limb, parts, SegmentationMethod::Template);
    EXPECT_LE(score.ER, 0.35) << "seed " << seed << ", floor " << limb.limb.labellingFloor(limb.labelled);
    EXPECT_FALSE(parts.empty());
  }
}

TEST(Pipeline, PlainTubeIsAlmostNeverFlagged)
{
  for (const std::uint32_t seed : sweepCases<std::uint32_t>({44u, 45u}))
  {
    EXPECT_LE(flaggedOnPlainTube(seed, SegmentationMethod::Template), 0.002) << "seed " << seed;
  }
}

TEST(Pipeline, VariationsNotTunedOn)
{
  struct Variation
  {
    std::string preset;
    std::function<void(SyntheticLimbParameters&)> change;
    double max_er;
  };
  const std::vector<Variation> variations{{"arm", [](SyntheticLimbParameters& p) { p.units = "mm"; }, 0.2},
                                          {"arm",
                                           [](SyntheticLimbParameters& p) {
                                             p.units = "m";
                                             p.radius = 2.5;
                                           },
                                           0.2},
                                          {"arm", [](SyntheticLimbParameters& p) { p.bend = 0.9; }, 0.2},
                                          {"arm", [](SyntheticLimbParameters& p) { p.noise = 0.015; }, 0.25},
                                          {"thin_bands",
                                           [](SyntheticLimbParameters& p) {
                                             p.units = "mm";
                                             p.radius = 6.;
                                           },
                                           0.35},
                                          {"elliptic", [](SyntheticLimbParameters& p) { p.noise = 0.005; }, 0.35},
                                          {"beads",
                                           [](SyntheticLimbParameters& p) {
                                             p.units = "mm";
                                             p.radius = 2.;
                                             p.bend = 0.6;
                                           },
                                           0.35}};
  const std::size_t cases = sweepCases(variations, 2).size();  // the first two under the sanitizers
  for (std::size_t k = 0; k < cases; ++k)
  {
    auto p = preset(variations[k].preset, 50 + static_cast<std::uint32_t>(k));
    variations[k].change(p);
    const Limb limb(p);
    std::vector<pcl::PointIndices> parts;
    const auto score = segmentLimb(limb, parts, SegmentationMethod::Template);
    EXPECT_LE(score.ER, variations[k].max_er) << "variation " << k << " of " << variations[k].preset;
  }
  // The plain tube in metres, bent further: still (almost) nothing flagged.
  auto p = preset("plain", 60);
  p.units = "m";
  p.bend = 0.9;
  const Limb limb(p);
  std::vector<pcl::PointIndices> parts;
  segmentLimb(limb, parts, SegmentationMethod::Template);
  std::size_t flagged = 0;
  for (const auto& part : parts)
    flagged += part.indices.size();
  EXPECT_LE(flagged, 0.002 * limb.cloud->size());
}

TEST(Pipeline, BadInputGivesNoPartsAndAMessage)
{
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  std::vector<pcl::PointIndices> parts(3);
  pipeline.segment(parts);  // no input
  EXPECT_TRUE(parts.empty());
  EXPECT_FALSE(pipeline.getErrorMessage().empty());
  // Only NaN points.
  pcl::PointCloud<pcl::PointXYZ>::Ptr nan_cloud(new pcl::PointCloud<pcl::PointXYZ>);
  nan_cloud->resize(500, pcl::PointXYZ(std::nanf(""), 0.f, 0.f));
  pipeline.setInputCloud(nan_cloud);
  pipeline.segment(parts);
  EXPECT_TRUE(parts.empty());
  EXPECT_FALSE(pipeline.getErrorMessage().empty());
  // A flat square: no medial axis.
  pcl::PointCloud<pcl::PointXYZ>::Ptr plane(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j)
      plane->push_back(pcl::PointXYZ(0.01f * i, 0.01f * j, 0.f));
  pipeline.setInputCloud(plane);
  pipeline.segment(parts);
  EXPECT_TRUE(parts.empty());
  EXPECT_FALSE(pipeline.getErrorMessage().empty());
  // A nonsensical parameter.
  const Limb limb(preset("plain", 2));
  pipeline.setInputCloud(limb.cloud);
  DecorationSegmentationParameters nonsensical;
  nonsensical.sor_stddev = -1.;
  pipeline.setParameters(nonsensical);
  pipeline.segment(parts);
  EXPECT_TRUE(parts.empty());
  EXPECT_FALSE(pipeline.getErrorMessage().empty());
}

// --- The refined default: template, base surface, height refinement ----------------------------

TEST(PipelineRefined, IsTheDefaultAndKeepsTheInvariants)
{
  EXPECT_EQ(DecorationSegmentationPipeline<pcl::PointXYZ>().getParameters().method, SegmentationMethod::Refined);
  EXPECT_EQ(DecorationSegmentationParameters().method, SegmentationMethod::Refined);
  expectPartsInvariantsAndDeterminism(SegmentationMethod::Refined);
}

/** \brief Number of parts that overlap a true part by more than half of it. */
std::size_t
partsFound(const Limb& limb, const std::vector<pcl::PointIndices>& parts)
{
  const auto labels = partLabels(parts, limb.cloud->size());
  std::uint32_t true_parts = 0;
  for (const auto t : limb.truth)
    true_parts = std::max(true_parts, t);
  std::size_t found = 0;
  for (std::uint32_t k = 1; k <= true_parts; ++k)
  {
    std::size_t size = 0, hit = 0;
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (limb.truth[i] == k)
      {
        ++size;
        hit += labels[i] > 0 ? 1 : 0;
      }
    found += 2 * hit > size ? 1 : 0;
  }
  return found;
}

TEST(PipelineRefined, DecoratedPresetsWithinTheLabellingFloor)
{
  for (const std::string& name : sweepCases<std::string>({"arm", "thin_bands", "beads", "elliptic"}, 2))
  {
    const Limb limb(preset(name, 43));
    std::vector<pcl::PointIndices> parts;
    const auto score = segmentLimb(limb, parts, SegmentationMethod::Refined);
    const double floor = limb.limb.labellingFloor(limb.labelled);
    EXPECT_LE(score.ER, floor + 0.03) << name << ", floor " << floor;
    EXPECT_GE(score.ER, floor - 0.02) << name;  // nothing beats the floor but chance
    if (name == "arm")
      EXPECT_LE(score.ER, 0.05) << "floor " << floor;
    // Every true part is mostly covered (beads: a row is one part in the truth only where its
    // beads touch, so at least as many covered parts as the truth's parts minus none).
    std::uint32_t true_parts = 0;
    for (const auto t : limb.truth)
      true_parts = std::max(true_parts, t);
    EXPECT_EQ(partsFound(limb, parts), true_parts) << name;
  }
}

// A forked limb (the fork preset: a band on the main limb and one on its branch, a helical cord
// below the junction, a row of beads beyond the crotch): each limb is segmented on its own chart,
// the junction is left alone. With one axis from the stem into the branch the main limb's band and
// most beads were lost (ER 0.54 against a floor of 0.04).
TEST(PipelineRefined, ForkedLimbEveryLimbSegmentedTheJunctionLeftAlone)
{
  const Limb limb(preset("fork", 43));
  std::vector<pcl::PointIndices> parts;
  DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(limb.cloud);
  pipeline.segment(parts);
  ASSERT_EQ(pipeline.getErrorMessage(), "");
  const auto score = evaluateLabels(limb.truth, partLabels(parts, limb.cloud->size()));
  const double floor = limb.limb.labellingFloor(limb.labelled);
  EXPECT_LE(score.ER, floor + 0.03) << "floor " << floor;
  EXPECT_EQ(partsFound(limb, parts), 4u);
  EXPECT_GE(parts.size(), 4u);
  EXPECT_LE(parts.size(), 5u);
  // Nothing flagged where the two tubes meet: within 1.5 R of the branch's root on the main axis.
  pcl::PointCloud<AxisPoint> branch_axis;
  limb.limb.branchCentreline(1, branch_axis);
  ASSERT_FALSE(branch_axis.empty());
  const Eigen::Vector3f junction = branch_axis.front().getVector3fMap();
  const auto labels = partLabels(parts, limb.labelled.size());
  std::size_t near = 0, flagged = 0;
  for (std::size_t k = 0; k < labels.size(); ++k)
    if ((limb.labelled[k].getVector3fMap() - junction).norm() < 1.5 * limb.limb.meanRadius())
    {
      ++near;
      flagged += labels[k] > 0 && limb.truth[k] == 0;
    }
  EXPECT_GT(near, 1000u);
  EXPECT_LE(flagged, near / 200) << "falsely flagged at the junction";

  // Two limbs, each part on one of them, each with its base surface; the parts and the background
  // hold every point once.
  const auto& limbs = pipeline.getLimbs();
  ASSERT_EQ(limbs.size(), 2u);
  ASSERT_EQ(pipeline.getPartLimbs().size(), parts.size());
  for (std::size_t p = 0; p < parts.size(); ++p)
  {
    const pcl::Indices& own = limbs[pipeline.getPartLimbs()[p]].points;
    for (const auto index : parts[p].indices)
      ASSERT_TRUE(std::binary_search(own.begin(), own.end(), index)) << "part " << p;
  }
  std::vector<int> holders(limb.cloud->size(), 0);
  const pcl::IndicesPtr background = pipeline.getBackground();
  for (const auto index : *background)
    ++holders[index];
  for (const auto& part : parts)
    for (const auto index : part.indices)
      ++holders[index];
  EXPECT_EQ(std::count(holders.begin(), holders.end(), 1), static_cast<std::ptrdiff_t>(holders.size()));

  // The hole filling keeps each limb's points on its own ground (limbOwnership): it fills the
  // decoration's place on both tubes, and nothing inside the main tube or over the branch's
  // opening in it.
  pcl::PointCloud<pcl::PointNormal> generated;
  pipeline.fillHoles(generated);
  ASSERT_EQ(pipeline.getErrorMessage(), "");
  std::vector<pcl::PointCloud<AxisPoint>> axes;
  for (const auto& l : limbs)
  {
    ASSERT_TRUE(l.base);
    axes.push_back(l.axis);
  }
  Eigen::Matrix3Xf positions(3, static_cast<Eigen::Index>(generated.size()));
  for (std::size_t k = 0; k < generated.size(); ++k)
    positions.col(static_cast<Eigen::Index>(k)) = generated[k].getVector3fMap();
  const std::vector<int> owner = limbOwnership(axes, positions);
  EXPECT_EQ(std::count(owner.begin(), owner.end(), -1), 0) << "generated where the limbs meet";
  pcl::PointCloud<AxisPoint> main_axis;
  limb.limb.centreline(main_axis);
  const double R = limb.limb.meanRadius();
  std::size_t on_branch = 0, inside = 0;
  const std::size_t kept = generated.size();
  for (const auto& q : generated)
  {
    double nearest_main = std::numeric_limits<double>::max();
    for (const AxisPoint& a : main_axis)
      nearest_main = std::min(nearest_main, double((a.getVector3fMap() - q.getVector3fMap()).norm()));
    inside += nearest_main < 0.8 * R;
    on_branch += nearest_main > 2. * R;
  }
  EXPECT_GT(on_branch, 2000u) << "the branch's band and beads filled";

  // A part of the branch gets its closed solid on the branch's surface; a part that is not there
  // gets a one-line error and no solid.
  const auto on_side = std::find(pipeline.getPartLimbs().begin(), pipeline.getPartLimbs().end(), 1);
  ASSERT_NE(on_side, pipeline.getPartLimbs().end());
  pcl::PointCloud<pcl::PointNormal> solid;
  pcl::PolygonMesh mesh;
  pipeline.computeSolid(static_cast<std::size_t>(on_side - pipeline.getPartLimbs().begin()), solid, mesh);
  EXPECT_EQ(pipeline.getErrorMessage(), "");
  EXPECT_TRUE(checkClosedSurface(mesh).closed());
  pipeline.computeSolid(parts.size(), solid, mesh);
  EXPECT_NE(pipeline.getErrorMessage(), "");
  EXPECT_EQ(pipeline.getErrorMessage().find('\n'), std::string::npos);
  EXPECT_TRUE(solid.empty() && mesh.polygons.empty());
  // A cloud other than the one segmented is refused, not read.
  const pcl::PointCloud<pcl::PointXYZ>::Ptr fewer(new pcl::PointCloud<pcl::PointXYZ>(*limb.cloud));
  fewer->resize(100);
  pipeline.setInputCloud(fewer);
  pipeline.fillHoles(generated);
  EXPECT_EQ(pipeline.getErrorMessage(), "The input cloud is not the one segment() ran on.");
  EXPECT_TRUE(generated.empty());
  // Before any segment() both stages refuse, in one line, with nothing generated.
  DecorationSegmentationPipeline<pcl::PointXYZ> unrun;
  unrun.fillHoles(generated);
  EXPECT_EQ(unrun.getErrorMessage(), "No segment() before it, or it failed.");
  EXPECT_TRUE(generated.empty());
  unrun.computeSolid(0, solid, mesh);
  EXPECT_EQ(unrun.getErrorMessage(), "No segment() before it, or it failed.");
  EXPECT_LE(inside, kept / 1000) << "filled inside the main tube";
}

// Parts are pieces: ten beads round the limb, 0.3 R apart (wider than the gap between pieces,
// piece_gap), make one part, their row; a band 2.5 R from the row stays a part of its own.
TEST(PipelineRefined, ABeadRowIsOnePiece)
{
  SyntheticLimbParameters p = preset("plain", 61);
  BeadRowDecoration row;
  row.path = {{0.3, 0.}, {0.3, 2. * M_PI}};
  row.count = 10;
  row.bead_radius = 0.18;
  row.height = 0.13;
  p.bead_rows = {row};
  BandDecoration band;
  band.position = 0.65;
  band.width = 0.4;
  band.height = 0.12;
  band.bevel = 0.05;
  p.bands = {band};
  const Limb limb(p);
  std::uint32_t true_parts = 0;
  for (const auto t : limb.truth)
    true_parts = std::max(true_parts, t);
  ASSERT_EQ(true_parts, 2u);  // the row (one label in the truth) and the band
  std::vector<pcl::PointIndices> parts;
  const auto score = segmentLimb(limb, parts, SegmentationMethod::Refined);
  EXPECT_LE(score.ER, limb.limb.labellingFloor(limb.labelled) + 0.03);
  EXPECT_EQ(partsFound(limb, parts), true_parts);
  EXPECT_EQ(parts.size(), 2u);
}

// A fragment 1.5-3 R long with a band (too short to be elongated: its axis comes from its normals)
// is segmented as well as a whole limb; before, it was refused (measured ER within 0.003 of the
// floor). So are decorated presets squeezed to 2.5-3 R. Under the sanitizers the shortest fragment
// and the first squeezed preset (sweepCases): the other lengths and presets take the same stages
// at the same sizes, against the same bars.
TEST(PipelineRefined, ShortLimbsWithinTheLabellingFloor)
{
  for (const auto& [length, seed] : sweepCases<std::pair<double, std::uint32_t>>({{1.5, 51}, {2., 52}, {3., 53}}))
  {
    SyntheticLimbParameters p = preset("plain", seed);
    p.length = length;
    p.bend = 0.;
    BandDecoration band;
    band.width = 0.4;
    band.height = 0.15;
    band.bevel = 0.05;
    p.bands = {band};
    const Limb limb(p);
    std::vector<pcl::PointIndices> parts;
    const auto score = segmentLimb(limb, parts, SegmentationMethod::Refined);
    const double floor = limb.limb.labellingFloor(limb.labelled);
    std::printf("  length %.1f R: ER %.4f, floor %.4f, %zu parts\n", length, score.ER, floor, parts.size());
    EXPECT_LE(score.ER, floor + 0.03) << "length " << length << " R, floor " << floor;
    EXPECT_EQ(partsFound(limb, parts), 1u) << "length " << length << " R";
  }
  // Presets squeezed so that decoration covers a quarter to a third of the surface: the base fit's
  // opening cut finds the body under it (before: nothing labelled on thin_bands, ER 0.28 in 11
  // parts on the arm at 3 R).
  for (const auto& [name, length, seed] :
       sweepCases<std::tuple<std::string, double, std::uint32_t>>({{"thin_bands", 2.5, 54}, {"arm", 3., 55}}))
  {
    SyntheticLimbParameters p = preset(name, seed);
    p.length = length;
    const Limb limb(p);
    std::vector<pcl::PointIndices> parts;
    const auto score = segmentLimb(limb, parts, SegmentationMethod::Refined);
    const double floor = limb.limb.labellingFloor(limb.labelled);
    std::printf("  %s at %.1f R: ER %.4f, floor %.4f, %zu parts\n", name.c_str(), length, score.ER, floor,
                parts.size());
    EXPECT_LE(score.ER, floor + 0.03) << name << ", floor " << floor;
    EXPECT_EQ(partsFound(limb, parts), limb.limb.partCount()) << name;
  }
}

TEST(PipelineRefined, PlainTubeAlmostNeverFlagged)
{
  for (const std::uint32_t seed : sweepCases<std::uint32_t>({44u, 45u}))
  {
    EXPECT_LE(flaggedOnPlainTube(seed, SegmentationMethod::Refined), 0.001) << "seed " << seed;
  }
}

TEST(PipelineRefined, VariationsNotTunedOn)
{
  const std::vector<std::pair<std::string, std::function<void(SyntheticLimbParameters&)>>> variations{
      {"arm", [](SyntheticLimbParameters& p) { p.units = "mm"; }},
      {"arm",
       [](SyntheticLimbParameters& p) {
         p.units = "m";
         p.radius = 2.5;
         p.bend = 0.9;
       }},
      {"arm",
       [](SyntheticLimbParameters& p) {
         p.overlap_fraction = 0.3;
         p.density_variation = 0.5;
       }},
      {"thin_bands",
       [](SyntheticLimbParameters& p) {
         p.units = "mm";
         p.radius = 6.;
         p.point_count = 45000;
       }},
      {"beads", [](SyntheticLimbParameters& p) { p.ellipse_ratio = 0.8; }},
      {"elliptic", [](SyntheticLimbParameters& p) {
         p.noise = 0.005;
         p.point_count = 45000;
       }}};
  const std::size_t cases = sweepCases(variations, 2).size();  // the first two under the sanitizers
  for (std::size_t k = 0; k < cases; ++k)
  {
    auto p = preset(variations[k].first, 70 + static_cast<std::uint32_t>(k));
    variations[k].second(p);
    const Limb limb(p);
    std::vector<pcl::PointIndices> parts;
    const auto score = segmentLimb(limb, parts, SegmentationMethod::Refined);
    const double floor = limb.limb.labellingFloor(limb.labelled);
    EXPECT_LE(score.ER, floor + 0.03) << "variation " << k << " of " << variations[k].first << ", floor " << floor;
  }
  // The plain tube in metres, elliptic, with strays: (almost) nothing flagged.
  auto p = preset("plain", 80);
  p.units = "m";
  p.ellipse_ratio = 0.8;
  p.stray_fraction = 0.002;
  const Limb limb(p);
  std::vector<pcl::PointIndices> parts;
  segmentLimb(limb, parts, SegmentationMethod::Refined);
  std::size_t flagged = 0;
  for (const auto& part : parts)
    flagged += part.indices.size();
  EXPECT_LE(flagged, 0.001 * limb.cloud->size());
}

/* A dense cloud's template stages see a sample (template_sample): their detections lie among the
 * sample's points only (a third of the cloud here), the refinement still labels the whole
 * decoration near the floor, the result does not depend on the order of the points, and the
 * template method (which labels by its detections) ignores the sample. */
TEST(PipelineRefined, TemplateSampleSeedsTheWholeCloud)
{
  const Limb limb(preset("arm", 47));
  const double floor = limb.limb.labellingFloor(limb.labelled);
  const auto run = [&](const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, SegmentationMethod method, std::size_t sample,
                       pcl::Indices* template_decoration = nullptr) {
    DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
    pipeline.setInputCloud(cloud);
    DecorationSegmentationParameters p;
    p.method = method;
    p.template_sample = sample;
    pipeline.setParameters(p);
    std::vector<pcl::PointIndices> parts;
    pipeline.segment(parts);
    EXPECT_TRUE(pipeline.getErrorMessage().empty()) << pipeline.getErrorMessage();
    if (template_decoration)
      *template_decoration = pipeline.getTemplateDecoration();
    return partLabels(parts, cloud->size());
  };
  const std::size_t third = limb.cloud->size() / 3;
  pcl::Indices all_detections, sample_detections;
  run(limb.cloud, SegmentationMethod::Refined, 0, &all_detections);
  const auto labels = run(limb.cloud, SegmentationMethod::Refined, third, &sample_detections);
  ASSERT_GT(sample_detections.size(), 100u);
  EXPECT_LT(sample_detections.size(), 0.5 * all_detections.size());
  const auto score = evaluateLabels(limb.truth, labels);
  EXPECT_LE(score.ER, floor + 0.03) << "floor " << floor;

  // The same labels for the cloud reversed (the sample follows the points, not their places).
  pcl::PointCloud<pcl::PointXYZ>::Ptr reversed(new pcl::PointCloud<pcl::PointXYZ>(*limb.cloud));
  std::reverse(reversed->begin(), reversed->end());
  auto reversed_labels = run(reversed, SegmentationMethod::Refined, third);
  std::reverse(reversed_labels.begin(), reversed_labels.end());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < labels.size(); ++i)
    differ += (labels[i] != 0) != (reversed_labels[i] != 0);
  EXPECT_LE(differ, labels.size() / 10000) << "labels that follow the order";

  EXPECT_EQ(run(limb.cloud, SegmentationMethod::Template, third), run(limb.cloud, SegmentationMethod::Template, 0));
}

// ---------------------------------------------------------------------------------------------
// Real anatomy (../shared/data/real/plain: bare statue limbs, every flagged point a false positive)

namespace
{
/** \brief A bare real limb as a scanner would give it: 100k points sampled from the mesh, Gaussian
 *  noise of 0.5 % of its radius \a radius (from the data's README). Empty when it cannot be read. */
pcl::PointCloud<pcl::PointXYZ>::Ptr
bareRealLimb(const std::string& name, double radius)
{
  pcl::PointCloud<pcl::PointXYZL> sampled;
  pcl_decoration::InputCloudInfo info;
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  if (!pcl_decoration::loadInputCloud(std::string(PCL_DECORATION_REAL_DATA_DIR) + "/plain/" + name, sampled, info,
                                      100000, 1))
    return cloud;
  std::mt19937 random(7);
  std::normal_distribution<float> noise(0.f, static_cast<float>(0.005 * radius));
  for (const auto& p : sampled)
    cloud->push_back(pcl::PointXYZ(p.x + noise(random), p.y + noise(random), p.z + noise(random)));
  return cloud;
}

/** \brief The default pipeline's share of flagged points on \a cloud (NaN with a message on failure). */
double
flaggedShare(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud)
{
  DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(cloud);
  std::vector<pcl::PointIndices> parts;
  pipeline.segment(parts);
  EXPECT_EQ(pipeline.getErrorMessage(), "");
  std::size_t flagged = 0;
  for (const auto& part : parts)
    flagged += part.indices.size();
  return pipeline.getErrorMessage().empty() ? static_cast<double>(flagged) / static_cast<double>(cloud->size())
                                            : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

TEST(PipelineRefined, BareRealArmWithItsElbowIsNotDecoration)
{
  const auto arm = bareRealLimb("dancinggirl_arm.ply", 0.037);
  ASSERT_EQ(arm->size(), 100000u) << "missing " << PCL_DECORATION_REAL_DATA_DIR << "/plain/dancinggirl_arm.ply";
  // Facet creases, a muscle, the elbow and two cut ends: at most 1 % flagged (0.28 % here; 2.3 %
  // without the body filter).
  EXPECT_LE(flaggedShare(arm), 0.01);
}

namespace
{
/** \brief LimbGraftParameters::standard() (two bands, a helical cord, a ring of 12 beads 0.5 R
 *  apart) grafted on the bare real limb \a name and segmented by the default pipeline: the true
 *  parts found, the parts returned and the error ratio. */
struct GraftedRun
{
  std::size_t found = 0, returned = 0;
  double er = 1.;
};

/** \brief The default pipeline on the grafted limb \a name (the skeleton on \a skeleton_samples
 *  samples where given, else the default), scored against the graft's labels. */
GraftedRun
segmentGraftedRealLimb(const std::string& name, int skeleton_samples = 0)
{
  GraftedRun run;
  pcl::PolygonMesh mesh;
  std::string error;
  const std::string path = std::string(PCL_DECORATION_REAL_DATA_DIR) + "/plain/" + name;
  EXPECT_TRUE(pcl_decoration::loadInputMesh(path, mesh, error)) << path << ": " << error;
  if (!error.empty())
    return run;
  pcl::PointCloud<pcl::PointXYZL> labelled;
  LimbGraft(mesh, LimbGraftParameters::standard()).generate(labelled);
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(labelled, *cloud);
  std::vector<std::uint32_t> truth;
  for (const auto& q : labelled)
    truth.push_back(q.label);
  DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(cloud);
  if (skeleton_samples > 0)
  {
    DecorationSegmentationParameters p;
    p.axis.sample_count = skeleton_samples;
    pipeline.setParameters(p);
  }
  std::vector<pcl::PointIndices> parts;
  pipeline.segment(parts);
  EXPECT_EQ(pipeline.getErrorMessage(), "");
  const auto predicted = partLabels(parts, cloud->size());
  run.found = foundParts(truth, predicted);
  run.returned = parts.size();
  run.er = evaluateLabels(truth, predicted).ER;
  return run;
}

/** \brief The grafted limb \a name's four true parts all found, as 3-5 parts, with an error ratio
 *  of at most \a max_er. */
void
expectGraftedPartsFound(const std::string& name, double max_er)
{
  const GraftedRun run = segmentGraftedRealLimb(name);
  EXPECT_EQ(run.found, 4u) << name;
  EXPECT_GE(run.returned, 3u) << name;
  EXPECT_LE(run.returned, 5u) << name;
  EXPECT_LE(run.er, max_er) << name;
}
}  // namespace

// Known decoration grafted on the bare arm: every true part found, one part per piece within one,
// and the issue's accuracy, within 0.05 of the labelling floor (0.022): ER 0.063 (0.093 before the
// bevels were labelled to the top of their own flank and the ornament's valleys across them).
TEST(PipelineRefined, GraftedRealArmPartsArePieces)
{
  expectGraftedPartsFound("dancinggirl_arm.ply", 0.072);
}

// The same on the child's leg with its foot: the base surface's twenty intervals around follow the
// foot's section (ER 0.464 with twelve), the ring left round the ankle bone by the wide-region
// opening is its flank (7 parts without that rule), and the ball of the foot's top, joined to the
// lowest band across the band's step, is R-sized (ER 0.169 without that rule). ER 0.120 against a
// floor of 0.021: what is left is the ball's skirt and the toes' side beside the band; the target
// is not met.
TEST(PipelineRefined, GraftedRealLegPartsArePieces)
{
  expectGraftedPartsFound("jenner_child_legs.ply", 0.135);
}

// The same grafted leg with the skeleton on 380 samples, a setting that moves the axis by
// hundredths of R: the cord there crosses the ankle bone's swelling, which joins it as one part
// over its flank (ER 0.226 when parts were judged whole); cut at the decoration's flank, the
// swelling is a soft piece of its own and is cleared (docs/design.md §6.5 (12)).
TEST(PipelineRefined, GraftedRealLegUnderAnEquivalentSkeleton)
{
  const GraftedRun run = segmentGraftedRealLimb("jenner_child_legs.ply", 380);
  EXPECT_EQ(run.found, 4u);
  EXPECT_LE(run.er, 0.19);
}

TEST(PipelineRefined, BareRealLegWithItsFootRuns)
{
  // A closed foot at one end: the base radius reaches zero at the toes (this stopped the run with
  // "the base surface has no positive radius"). The foot's sole and instep can pass the rim and
  // height rules (22 % flagged without the body filter); the rules on wide regions
  // (max_part_width), soft humps (max_soft_rim_rise), smooth humps (min_hump_plateau, on basins
  // and on whole parts) and low soft parts (proud_height 0.1 R) leave parts near the ball of the
  // foot whose rim is a steep one: 1.8 % here, 0.10-0.34 % over six noise seeds of the real limbs
  // benchmark (0.3-4.8 % there without the rule on whole parts and with proud_height 0.07 R). The
  // bound guards what is reached; the 1 % target is not met on this noise.
  const auto leg = bareRealLimb("jenner_child_legs.ply", 0.020);
  ASSERT_EQ(leg->size(), 100000u) << "missing " << PCL_DECORATION_REAL_DATA_DIR << "/plain/jenner_child_legs.ply";
  EXPECT_LE(flaggedShare(leg), 0.03);
}

namespace
{
/** \brief The decorated real scan \a name as the segment tool reads it: 100k points sampled from
 *  the mesh (seed 1); empty where the file cannot be read. */
pcl::PointCloud<pcl::PointXYZ>::Ptr
realScan(const std::string& name)
{
  pcl::PointCloud<pcl::PointXYZL> sampled;
  pcl_decoration::InputCloudInfo info;
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  if (pcl_decoration::loadInputCloud(std::string(PCL_DECORATION_REAL_DATA_DIR) + "/" + name, sampled, info, 100000, 1))
    pcl::copyPointCloud(sampled, *cloud);
  return cloud;
}

/** \brief Per point of \a cloud, whether the default pipeline labels it decoration, with the L1
 *  skeleton at \a skeleton_samples samples (0: the default); the pipeline must not fail. */
std::vector<bool>
decorationMask(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, int skeleton_samples = 0)
{
  DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  if (skeleton_samples > 0)
  {
    auto parameters = pipeline.getParameters();
    parameters.axis.sample_count = skeleton_samples;
    pipeline.setParameters(parameters);
  }
  pipeline.setInputCloud(cloud);
  std::vector<pcl::PointIndices> parts;
  pipeline.segment(parts);
  EXPECT_EQ(pipeline.getErrorMessage(), "");
  std::vector<bool> mask(cloud->size(), false);
  for (const auto& part : parts)
    for (const auto index : part.indices)
      mask[index] = true;
  return mask;
}
}  // namespace

// Labels hang on the geometry, not on the bits (docs/design.md §6.8: the medial axis sums and
// takes medians independently of the points' order). The real scan as the tool reads it (100k points sampled from the mesh), the same
// points in a shuffled order, and with a 1e-7 relative jitter (about one float ulp): at most 0.5 %
// of the decoration / background labels change.
TEST(PipelineRefined, RealScanLabelsFollowTheGeometryNotTheBits)
{
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = realScan("zenobia_right_forearm.ply");
  ASSERT_EQ(cloud->size(), 100000u) << "missing " << PCL_DECORATION_REAL_DATA_DIR << "/zenobia_right_forearm.ply";

  std::vector<std::size_t> order(cloud->size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(5));
  const pcl::PointCloud<pcl::PointXYZ>::Ptr shuffled(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto k : order)
    shuffled->push_back((*cloud)[k]);
  std::mt19937 random(11);
  std::normal_distribution<double> jitter(0., 1e-7);
  const pcl::PointCloud<pcl::PointXYZ>::Ptr jittered(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : *cloud)
    jittered->push_back(pcl::PointXYZ(static_cast<float>(p.x * (1. + jitter(random))),
                                      static_cast<float>(p.y * (1. + jitter(random))),
                                      static_cast<float>(p.z * (1. + jitter(random)))));

  const std::vector<bool> reference = decorationMask(cloud), permuted = decorationMask(shuffled),
                          moved = decorationMask(jittered);
  ASSERT_GT(std::count(reference.begin(), reference.end(), true), 3500) << "the manacle's two bands";
  std::size_t order_changed = 0, bits_changed = 0;
  for (std::size_t k = 0; k < order.size(); ++k)
  {
    order_changed += permuted[k] != reference[order[k]];
    bits_changed += moved[k] != reference[k];
  }
  EXPECT_LE(order_changed, cloud->size() / 200) << "labels that follow the point order";
  EXPECT_LE(bits_changed, cloud->size() / 200) << "labels that follow a last-bit jitter";
}

// Labels hang on the limb, not on a setting that means the same (docs/design.md §6.5 (11)): the
// skeleton's 399 samples instead of 400 move the centred axis of Theodoric's left leg by under
// 0.001 R, but they parted the garter band by a gap of one point, and the larger half, judged alone
// (its rim rises over 0.47 R, the limit 0.45 R), lost its labels: 2990 decoration points against
// 6802. The half is judged with the half it is a gap of one point from.
TEST(PipelineRefined, RealGarterBandKeepsItsLabelsUnderAnEquivalentSkeleton)
{
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = realScan("theodoric_left_lower_leg.ply");
  ASSERT_EQ(cloud->size(), 100000u) << "missing " << PCL_DECORATION_REAL_DATA_DIR << "/theodoric_left_lower_leg.ply";
  const std::vector<bool> reference = decorationMask(cloud), other = decorationMask(cloud, 399);
  EXPECT_GT(std::count(reference.begin(), reference.end(), true), 6000) << "the garter band, the rosette";
  EXPECT_GT(std::count(other.begin(), other.end(), true), 6000) << "the garter band, the rosette";
  std::size_t changed = 0;
  for (std::size_t k = 0; k < cloud->size(); ++k)
    changed += other[k] != reference[k];
  EXPECT_LE(changed, cloud->size() / 100) << "labels that follow the skeleton's sample count";
}

// ---------------------------------------------------------------------------------------------
// A cloud in slabs (ChunkedDecorationSegmentation)

namespace
{
/** \brief The chunked run on \a cloud with runs of at most \a most points and \a overlap radii
 *  on each side of a slab: its parts (checked:
 *  disjoint, finite, sorted, largest first, none below the pipeline's smallest part). */
std::vector<pcl::PointIndices>
chunkedParts(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, std::size_t most, double overlap,
             std::size_t* chunk_count = nullptr)
{
  ChunkedDecorationSegmentation<pcl::PointXYZ> chunked;
  chunked.setInputCloud(cloud);
  ChunkParameters chunking;
  chunking.max_chunk_points = most;
  chunking.overlap = overlap;
  chunked.setParameters(chunking);
  std::vector<pcl::PointIndices> parts;
  chunked.segment(parts);
  EXPECT_TRUE(chunked.getErrorMessage().empty()) << chunked.getErrorMessage();
  std::vector<int> count(cloud->size(), 0);
  for (std::size_t k = 0; k < parts.size(); ++k)
  {
    if (k > 0)
      EXPECT_GE(parts[k - 1].indices.size(), parts[k].indices.size());
    EXPECT_TRUE(std::is_sorted(parts[k].indices.begin(), parts[k].indices.end()));
    EXPECT_GE(parts[k].indices.size(), static_cast<std::size_t>(DecorationSegmentationParameters().min_cluster_size));
    for (const auto i : parts[k].indices)
    {
      ++count.at(static_cast<std::size_t>(i));
      EXPECT_TRUE(std::isfinite((*cloud)[i].x));
    }
  }
  EXPECT_TRUE(std::all_of(count.begin(), count.end(), [](int n) { return n <= 1; }));
  std::size_t own = 0;
  for (const SegmentationChunk& c : chunked.getChunks())
  {
    EXPECT_LE(c.run_points, most);
    EXPECT_LE(c.own_points, c.run_points);
    own += c.own_points;
  }
  std::size_t finite = 0;
  for (const auto& p : *cloud)
    finite += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  EXPECT_EQ(own, finite) << "every finite point labelled by exactly one run";
  if (chunk_count)
    *chunk_count = chunked.getChunks().size();
  return parts;
}

/** \brief Points labelled decoration by one of \a a, \a b and not the other, as a fraction. */
double
decorationDisagreement(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b)
{
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    differ += (a[k] != 0) != (b[k] != 0);
  return static_cast<double>(differ) / static_cast<double>(a.size());
}
}  // namespace

TEST(ChunkedSegmentation, ACloudThatFitsOneRunIsThePipelinesRun)
{
  auto p = preset("arm", 5);
  p.point_count = 20000;
  const Limb limb(p);
  std::vector<pcl::PointIndices> plain;
  segmentLimb(limb, plain, SegmentationMethod::Refined);
  std::size_t chunks = 0;
  const std::vector<pcl::PointIndices> chunked =
      chunkedParts(limb.cloud, limb.cloud->size(), ChunkParameters().overlap, &chunks);
  EXPECT_EQ(chunks, 1u);
  ASSERT_EQ(chunked.size(), plain.size());
  for (std::size_t k = 0; k < plain.size(); ++k)
    EXPECT_EQ(chunked[k].indices, plain[k].indices);
}

TEST(ChunkedSegmentation, SlabsLabelEveryPointOnceTheSameForAnyThreadCountOrOrder)
{
  // The arm at 30000 points in runs of at most 12000 with a thin overlap (0.5 R): four or more
  // slabs, every point labelled by one run, the labels near the one-piece run's. The same labels
  // for any thread count and for the cloud reversed. Under the sanitizers (sanitized()) 20000
  // points in runs of at most 8000: as many slabs, each run a whole instrumented one.
  const bool small = pcl_decoration_test::sanitized();
  const std::size_t most = small ? 8000 : 12000;
  auto p = preset("arm", 5);
  p.point_count = small ? 20000 : 30000;
  const Limb limb(p);
  std::vector<pcl::PointIndices> plain;
  segmentLimb(limb, plain, SegmentationMethod::Refined);
  std::size_t chunks = 0;
  const std::vector<pcl::PointIndices> parts = chunkedParts(limb.cloud, most, 0.5, &chunks);
  EXPECT_GE(chunks, 4u);
  EXPECT_FALSE(parts.empty());
  const auto labels = partLabels(parts, limb.cloud->size());
  EXPECT_LE(decorationDisagreement(labels, partLabels(plain, limb.cloud->size())), 0.05);
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(threads > 1 ? 1 : 2);
  EXPECT_EQ(partLabels(chunkedParts(limb.cloud, most, 0.5), limb.cloud->size()), labels);
  omp_set_num_threads(threads);
#endif
  pcl::PointCloud<pcl::PointXYZ>::Ptr reversed(new pcl::PointCloud<pcl::PointXYZ>(*limb.cloud));
  std::reverse(reversed->begin(), reversed->end());
  auto reversed_labels = partLabels(chunkedParts(reversed, most, 0.5), reversed->size());
  std::reverse(reversed_labels.begin(), reversed_labels.end());
  EXPECT_LE(decorationDisagreement(labels, reversed_labels), 0.001);
}

TEST(ChunkedSegmentation, ALongArmInSlabsWithinHalfAPercentOfTheOnePieceRun)
{
  // On a cloud where both fit: the arm made 24 R long (its cord's branches run along it for about
  // 4 R) at 300k points in runs of at most 100k (five slabs, each run 1 R wider on both sides)
  // against one run: at most 0.5 % of the labels differ, the ER within 0.005, the same number of
  // parts. (When the runs took a part that crosses their cut ends for a limb's end, the branches
  // lost a slab's worth of points: ER 0.091 against 0.049, with a 2 R overlap.)
  auto p = preset("arm", 7);
  p.point_count = 300000;
  p.length = 24.;
  const Limb limb(p);
  std::vector<pcl::PointIndices> plain;
  const SegmentationScore one_piece = segmentLimb(limb, plain, SegmentationMethod::Refined);
  std::size_t chunks = 0;
  const std::vector<pcl::PointIndices> parts = chunkedParts(limb.cloud, 100000, ChunkParameters().overlap, &chunks);
  EXPECT_GE(chunks, 5u);
  const auto labels = partLabels(parts, limb.cloud->size());
  const double differ = decorationDisagreement(labels, partLabels(plain, limb.cloud->size()));
  const SegmentationScore score = evaluateLabels(limb.truth, labels);
  std::printf("chunked: %zu slabs, %.3f %% of the labels differ from one run; ER %.4f (one run %.4f), parts %zu "
              "(one run %zu)\n",
              chunks, 100. * differ, score.ER, one_piece.ER, parts.size(), plain.size());
  EXPECT_LE(differ, 0.005);
  EXPECT_NEAR(score.ER, one_piece.ER, 0.005);
  EXPECT_EQ(parts.size(), plain.size());
}

TEST(ChunkedSegmentation, BadParametersAndCloudsAreOneLineErrors)
{
  auto p = preset("arm", 5);
  p.point_count = 6000;
  const Limb limb(p);
  for (const ChunkParameters& bad :
       {ChunkParameters{999, 1.}, ChunkParameters{8000000, 0.}, ChunkParameters{8000000, -1.},
        ChunkParameters{8000000, std::numeric_limits<double>::quiet_NaN()}})
  {
    ChunkedDecorationSegmentation<pcl::PointXYZ> chunked;
    chunked.setInputCloud(limb.cloud);
    chunked.setParameters(bad);
    std::vector<pcl::PointIndices> parts(1);
    chunked.segment(parts);
    EXPECT_TRUE(parts.empty());
    EXPECT_FALSE(chunked.getErrorMessage().empty());
    EXPECT_EQ(chunked.getErrorMessage().find('\n'), std::string::npos);
  }
  // Runs too small for the overlap: refused, not cut into slabs of nothing but overlap.
  ChunkedDecorationSegmentation<pcl::PointXYZ> chunked;
  chunked.setInputCloud(limb.cloud);
  ChunkParameters chunking;
  chunking.max_chunk_points = 1000;
  chunking.overlap = 4.;
  chunked.setParameters(chunking);
  std::vector<pcl::PointIndices> parts(1);
  chunked.segment(parts);
  EXPECT_TRUE(parts.empty());
  EXPECT_NE(chunked.getErrorMessage().find("overlap"), std::string::npos) << chunked.getErrorMessage();
  // No cloud.
  ChunkedDecorationSegmentation<pcl::PointXYZ> empty;
  empty.segment(parts);
  EXPECT_TRUE(parts.empty());
  EXPECT_FALSE(empty.getErrorMessage().empty());
}
