/**
 * \file test_robustness.cpp
 * \brief Issue 9, the library side: every class of include/pcl_decoration/ against the awkward
 *        inputs (empty, one point, three points, all NaN / Inf, mixed NaN, organized with holes,
 *        duplicates, collinear points, a plane, a sphere, a cube, two disjoint tubes, far from the
 *        origin, scales 1e-3 and 1e4) and against zero, negative, NaN, infinite and huge
 *        parameters; the file loader against missing, empty, truncated and garbage PCD / PLY
 *        files, a PLY with no vertices and meshes with degenerate faces; the evaluation and the
 *        generator's parameters. Each must give a one-line error and an empty result, or a
 *        sensible result (sizes right, every index once); never a crash or a hang (a hang ends in
 *        ctest's timeout).
 */

#include "robustness_support.h"
#include "test_support.h"

#include <pcl_decoration/bspline_surface_fitting.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/differentiation_graph_feature.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/height_refinement.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/parameter_table.h>
#include <pcl_decoration/rectangular_surface_classification.h>
#include <pcl_decoration/synthetic_limb.h>
#include <pcl_decoration/template_decoration_segmentation.h>

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace
{
using namespace pcl_decoration;
using namespace pcl_decoration_test;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/** Silences PCL_ERROR for the whole binary: the bad inputs make every stage complain. */
class Quiet : public ::testing::Environment
{
public:
  void
  SetUp() override
  {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
};
const auto* const quiet_environment = ::testing::AddGlobalTestEnvironment(new Quiet);

bool
isOneLine(const std::string& message)
{
  return !message.empty() && message.find('\n') == std::string::npos;
}

bool
finitePoint(const pcl::PointXYZ& p)
{
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

/** Every stage from the axis on, on one cloud, checked as it goes: sizes, index bookkeeping, the
 *  error contract (a failure: a one-line error and an empty result). When the estimation refuses
 *  the cloud the later stages take a straight stand-in axis. \a item: the cloud's position in the
 *  sweep (sweepShare picks the pipeline's method by it under the sanitizers). */
void
runEveryStage(const AwkwardCloud& c, std::size_t item)
{
  SCOPED_TRACE(c.name);
  const Cloud& cloud = *c.cloud;
  const pcl::Indices all = allIndices(cloud.size());
  pcl::Indices finite;
  for (const auto i : all)
    if (finitePoint(cloud[i]))
      finite.push_back(i);

  // 1. The medial axis.
  MedialAxisEstimation<pcl::PointXYZ> mae;
  mae.setInputCloud(c.cloud);
  AxisCloud estimated;
  mae.compute(estimated);
  if (estimated.empty())
  {
    EXPECT_TRUE(isOneLine(mae.getErrorMessage())) << "'" << mae.getErrorMessage() << "'";
    EXPECT_TRUE(mae.getBranches().empty());
    EXPECT_FALSE(c.limb_like) << "no axis: " << mae.getErrorMessage();
  }
  else
  {
    EXPECT_TRUE(mae.getErrorMessage().empty());
    EXPECT_FALSE(c.hopeless);
    EXPECT_GE(estimated.size(), 2u);
    for (const auto& a : estimated)
      EXPECT_TRUE(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z) && std::isfinite(a.arc_length));
  }
  const AxisCloud::Ptr axis = estimated.size() >= 2 ? AxisCloud::Ptr(new AxisCloud(estimated)) : straightAxis(cloud);

  // 2. Rings and strips.
  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  rsc.setInputCloud(c.cloud);
  rsc.setAxis(axis);
  const pcl::PointCloud<RectangularSurfacePoint>::Ptr surface(new pcl::PointCloud<RectangularSurfacePoint>);
  rsc.compute(*surface);
  if (cloud.empty())
    EXPECT_TRUE(surface->empty());
  if (!surface->empty())
  {
    ASSERT_EQ(surface->size(), cloud.size());
    std::vector<int> in_ring(cloud.size(), 0), in_strip(cloud.size(), 0);
    for (std::size_t i = 0; i < rsc.getRingCount(); ++i)
      for (const auto k : rsc.getRingIndices(i))
        ++in_ring.at(k);
    for (std::size_t j = 0; j < rsc.getStripCount(); ++j)
      for (const auto k : rsc.getStripIndices(j))
        ++in_strip.at(k);
    for (const auto k : rsc.getUnassignedIndices())
    {
      ++in_ring.at(k);
      ++in_strip.at(k);
    }
    for (std::size_t k = 0; k < cloud.size(); ++k)
    {
      EXPECT_EQ(in_ring[k], 1) << "point " << k << " in " << in_ring[k] << " rings";
      EXPECT_EQ(in_strip[k], 1) << "point " << k << " in " << in_strip[k] << " strips";
      const auto& s = (*surface)[k];
      if (finitePoint(cloud[k]))
      {
        EXPECT_GE(s.ring, 0);
        EXPECT_LT(s.ring, static_cast<int>(rsc.getRingCount()));
        EXPECT_GE(s.sector, 0);
        EXPECT_LT(s.sector, static_cast<int>(rsc.getStripCount()));
      }
      else
        EXPECT_EQ(s.ring, -1);
      if (in_ring[k] != 1 || in_strip[k] != 1)
        break;
    }
  }

  // 3. The differentiation graphs.
  DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> dg;
  dg.setInputCloud(c.cloud);
  dg.setProfiles(rsc.getProfiles());
  dg.setSignedAngle(true);
  pcl::PointCloud<TangentVariation> alpha;
  dg.compute(alpha);
  if (c.limb_like)
    EXPECT_EQ(alpha.size(), cloud.size());
  if (!alpha.empty())  // empty: refused (no spacing to derive the radius from, as for a single point)
  {
    ASSERT_EQ(alpha.size(), cloud.size());
    for (const auto& a : alpha)
    {
      EXPECT_TRUE(std::isnan(a.alpha_u) || std::abs(a.alpha_u) <= M_PI + 1e-4);
      EXPECT_TRUE(std::isnan(a.alpha_v) || std::abs(a.alpha_v) <= M_PI + 1e-4);
    }
  }

  // 4. The template segmentation: decoration and background split the input.
  TemplateDecorationSegmentation<pcl::PointXYZ> tds;
  tds.setInputCloud(c.cloud);
  tds.setProfiles(rsc.getProfiles());
  pcl::Indices decoration, background;
  tds.filter(decoration);
  const std::string error = tds.getErrorMessage();
  tds.setNegative(true);
  tds.filter(background);
  EXPECT_EQ(tds.getErrorMessage(), error);
  if (error.empty())
  {
    expectPartition(decoration, background, all, "template");
    for (const auto i : decoration)
      EXPECT_TRUE(finitePoint(cloud[i]));
  }
  else
  {
    EXPECT_TRUE(isOneLine(error));
    EXPECT_TRUE(decoration.empty());
    EXPECT_TRUE(background.empty());
    EXPECT_FALSE(c.limb_like) << error;
  }

  // 5. The base surface.
  BSplineSurfaceFitting<pcl::PointXYZ> fitting;
  fitting.setInputCloud(c.cloud);
  fitting.setAxis(axis);
  const BSplineSurface::Ptr base(new BSplineSurface);
  fitting.compute(*base);
  if (fitting.getErrorMessage().empty())
  {
    EXPECT_FALSE(c.hopeless);
    EXPECT_FALSE(base->empty());
    ASSERT_EQ(fitting.getHeights().size(), cloud.size());
    for (std::size_t k = 0; k < cloud.size(); ++k)
      if (finitePoint(cloud[k]))
        EXPECT_TRUE(std::isfinite(fitting.getHeights()[k])) << k;
    EXPECT_TRUE(std::isfinite(base->getNoiseLevel()));
    EXPECT_TRUE(std::isfinite(base->getRadius()));
  }
  else
  {
    EXPECT_TRUE(isOneLine(fitting.getErrorMessage())) << fitting.getErrorMessage();
    EXPECT_TRUE(fitting.getHeights().empty());
    EXPECT_FALSE(c.limb_like) << fitting.getErrorMessage();
  }

  // 6. The height refinement (on the fitted surface, or on an empty one: an error).
  HeightRefinement<pcl::PointXYZ> refinement;
  refinement.setInputCloud(c.cloud);
  refinement.setBaseSurface(base);
  pcl::Indices refined;
  refinement.segment(refined);
  if (refinement.getErrorMessage().empty())
  {
    EXPECT_FALSE(base->empty());
    ASSERT_EQ(refinement.getLabels().size(), cloud.size());
    pcl::Indices labelled;
    for (std::size_t k = 0; k < cloud.size(); ++k)
    {
      EXPECT_LE(refinement.getLabels()[k], 1u);
      if (refinement.getLabels()[k])
      {
        labelled.push_back(static_cast<pcl::index_t>(k));
        EXPECT_TRUE(finitePoint(cloud[k]));
      }
    }
    EXPECT_EQ(refined, labelled);
  }
  else
  {
    EXPECT_TRUE(isOneLine(refinement.getErrorMessage())) << refinement.getErrorMessage();
    EXPECT_TRUE(refined.empty());
    EXPECT_FALSE(c.limb_like) << refinement.getErrorMessage();
  }

  // 7. The whole pipeline, both methods (under the sanitizers one of them per cloud, in turn:
  // sweepShare; the limb-like clouds still give each method several).
  const std::vector<SegmentationMethod> methods{SegmentationMethod::Refined, SegmentationMethod::Template};
  for (const SegmentationMethod method : pcl_decoration_test::sweepShare(methods, item))
  {
    SCOPED_TRACE(method == SegmentationMethod::Refined ? "refined" : "template");
    DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
    pipeline.setInputCloud(c.cloud);
    DecorationSegmentationParameters with_method;
    with_method.method = method;
    pipeline.setParameters(with_method);
    std::vector<pcl::PointIndices> parts;
    pipeline.segment(parts);
    if (pipeline.getErrorMessage().empty())
    {
      EXPECT_FALSE(c.hopeless);
      expectValidParts(parts, cloud, c.name);
      if (c.limb_like && method == SegmentationMethod::Refined)
        EXPECT_FALSE(parts.empty()) << "the arm's decoration is not found";
    }
    else
    {
      EXPECT_TRUE(isOneLine(pipeline.getErrorMessage())) << pipeline.getErrorMessage();
      EXPECT_TRUE(parts.empty());
      EXPECT_FALSE(c.limb_like) << pipeline.getErrorMessage();
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Every class, every awkward cloud

TEST(Robustness, EveryStageOnEveryAwkwardCloud)
{
  // The limb-like clouds and the others each take the pipeline's methods in turn.
  std::size_t turn[2] = {0, 0};
  for (const AwkwardCloud& c : awkwardClouds())
    runEveryStage(c, turn[c.limb_like]++);
}

TEST(Robustness, NoInputCloudIsAnError)
{
  MedialAxisEstimation<pcl::PointXYZ> mae;
  AxisCloud axis;
  mae.compute(axis);
  EXPECT_TRUE(axis.empty());
  EXPECT_TRUE(isOneLine(mae.getErrorMessage()));

  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  pcl::PointCloud<RectangularSurfacePoint> surface;
  rsc.compute(surface);
  EXPECT_TRUE(surface.empty());

  DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> dg;
  pcl::PointCloud<TangentVariation> alpha;
  dg.compute(alpha);
  EXPECT_TRUE(alpha.empty());

  TemplateDecorationSegmentation<pcl::PointXYZ> tds;
  pcl::Indices decoration{1, 2, 3};
  tds.filter(decoration);
  EXPECT_TRUE(decoration.empty());

  BSplineSurfaceFitting<pcl::PointXYZ> fitting;
  BSplineSurface base;
  fitting.compute(base);
  EXPECT_TRUE(base.empty());
  EXPECT_TRUE(isOneLine(fitting.getErrorMessage()));

  HeightRefinement<pcl::PointXYZ> refinement;
  pcl::Indices refined{4};
  refinement.segment(refined);
  EXPECT_TRUE(refined.empty());
  EXPECT_TRUE(isOneLine(refinement.getErrorMessage()));

  DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  std::vector<pcl::PointIndices> parts(2);
  pipeline.segment(parts);
  EXPECT_TRUE(parts.empty());
  EXPECT_TRUE(isOneLine(pipeline.getErrorMessage()));
}

TEST(Robustness, MissingOrBrokenPrerequisitesAreErrors)
{
  const Cloud::Ptr cloud = xyz(smallArm(6000));
  // An axis of one sample, a NaN axis, an axis with zero tangents.
  AxisCloud::Ptr one(new AxisCloud), nan_axis(new AxisCloud(*straightAxis(*cloud))),
      flat(new AxisCloud(*straightAxis(*cloud)));
  one->push_back((*nan_axis)[0]);
  (*nan_axis)[3].x = std::numeric_limits<float>::quiet_NaN();
  for (auto& a : *flat)
    a.tangent[0] = a.tangent[1] = a.tangent[2] = 0.f;
  for (const auto& axis : {AxisCloud::Ptr(), AxisCloud::Ptr(new AxisCloud), one, nan_axis, flat})
  {
    RectangularSurfaceClassification<pcl::PointXYZ> rsc;
    rsc.setInputCloud(cloud);
    rsc.setAxis(axis);
    pcl::PointCloud<RectangularSurfacePoint> surface;
    rsc.compute(surface);
    if (axis == flat)  // zero tangents: the polyline's direction stands in (documented)
      EXPECT_EQ(surface.size(), cloud->size());
    else
      EXPECT_TRUE(surface.empty());

    BSplineSurfaceFitting<pcl::PointXYZ> fitting;
    fitting.setInputCloud(cloud);
    fitting.setAxis(axis);
    BSplineSurface base;
    fitting.compute(base);
    EXPECT_EQ(base.empty(), !fitting.getErrorMessage().empty());
    if (axis != flat)
      EXPECT_TRUE(base.empty());
    if (base.empty())
      EXPECT_TRUE(isOneLine(fitting.getErrorMessage()));

    DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
    pipeline.setInputCloud(cloud);
    pipeline.setAxis(axis);
    std::vector<pcl::PointIndices> parts;
    pipeline.segment(parts);
    if (axis && axis != flat)  // nullptr: the pipeline estimates its own axis
    {
      EXPECT_TRUE(parts.empty());
      EXPECT_TRUE(isOneLine(pipeline.getErrorMessage()));
    }
  }
  // Profiles that do not belong to the cloud.
  auto foreign = std::make_shared<RectangularSurfaceProfiles>();
  foreign->rings.resize(1);
  foreign->rings[0].l = {0.f, 1.f};
  foreign->rings[0].d = {1.f, 1.f};
  foreign->rings[0].indices = {0, static_cast<pcl::index_t>(cloud->size() + 5)};
  foreign->rings[0].period = 2.;
  foreign->point_spacing = 0.1;
  TemplateDecorationSegmentation<pcl::PointXYZ> tds;
  tds.setInputCloud(cloud);
  tds.setProfiles(foreign);
  pcl::Indices decoration;
  tds.filter(decoration);
  EXPECT_TRUE(decoration.empty());
  EXPECT_TRUE(isOneLine(tds.getErrorMessage()));
  DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> dg;
  dg.setInputCloud(cloud);
  dg.setProfiles(foreign);
  pcl::PointCloud<TangentVariation> alpha;
  dg.compute(alpha);
  EXPECT_TRUE(alpha.empty());
  // A base surface for another cloud's coordinates: coordinates of the wrong size.
  HeightRefinement<pcl::PointXYZ> refinement;
  refinement.setInputCloud(cloud);
  BSplineSurfaceFitting<pcl::PointXYZ> fitting;
  fitting.setInputCloud(cloud);
  fitting.setAxis(straightAxis(*cloud));
  const BSplineSurface::Ptr base(new BSplineSurface);
  fitting.compute(*base);
  ASSERT_TRUE(fitting.getErrorMessage().empty()) << fitting.getErrorMessage();
  refinement.setBaseSurface(base);
  // A chart of another cloud (of three points).
  pcl::PointCloud<pcl::PointXYZ> three;
  for (int k = 0; k < 3; ++k)
    three.push_back((*cloud)[k]);
  const LimbChart::Ptr other(new LimbChart);
  ASSERT_TRUE(other->compute(three, straightAxis(*cloud)));
  refinement.setLimbChart(other);
  pcl::Indices refined;
  refinement.segment(refined);
  EXPECT_TRUE(refined.empty());
  EXPECT_TRUE(isOneLine(refinement.getErrorMessage()));
  // Indices out of range, or seeds out of range.
  refinement.setLimbChart(nullptr);
  refinement.setSeeds(pcl::IndicesConstPtr(new pcl::Indices{-4, static_cast<pcl::index_t>(cloud->size()) + 9}));
  refinement.segment(refined);
  if (refinement.getErrorMessage().empty())
    EXPECT_EQ(refinement.getLabels().size(), cloud->size());
  else
    EXPECT_TRUE(isOneLine(refinement.getErrorMessage()));
}

TEST(Robustness, TemplateSegmentationKeepsOrganizedClouds)
{
  // The organized arm with holes: filter(cloud) with setKeepOrganized keeps the grid, NaN for the
  // points filtered out; the indices of both sides still split the input.
  AwkwardCloud organized;
  for (const auto& c : awkwardClouds())
    if (c.name == "organized_with_nan")
      organized = c;
  ASSERT_TRUE(organized.cloud);
  const Cloud& cloud = *organized.cloud;
  ASSERT_EQ(cloud.height, 80u);
  MedialAxisEstimation<pcl::PointXYZ> mae;
  mae.setInputCloud(organized.cloud);
  AxisCloud::Ptr axis(new AxisCloud);
  mae.compute(*axis);
  ASSERT_GE(axis->size(), 2u) << mae.getErrorMessage();
  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  rsc.setInputCloud(organized.cloud);
  rsc.setAxis(axis);
  pcl::PointCloud<RectangularSurfacePoint> surface;
  rsc.compute(surface);
  ASSERT_EQ(surface.size(), cloud.size());
  EXPECT_FALSE(surface.is_dense);

  for (const bool negative : {false, true})
  {
    TemplateDecorationSegmentation<pcl::PointXYZ> tds(true);
    tds.setInputCloud(organized.cloud);
    tds.setProfiles(rsc.getProfiles());
    tds.setNegative(negative);
    tds.setKeepOrganized(true);
    Cloud kept;
    tds.filter(kept);
    ASSERT_TRUE(tds.getErrorMessage().empty()) << tds.getErrorMessage();
    EXPECT_EQ(kept.width, cloud.width);
    EXPECT_EQ(kept.height, cloud.height);
    pcl::Indices side;
    tds.filter(side);
    const pcl::Indices removed = *tds.getRemovedIndices();
    expectPartition(side, removed, allIndices(cloud.size()), negative ? "negative" : "positive");
    std::vector<char> in_side(cloud.size(), 0);
    for (const auto i : side)
      in_side[i] = 1;
    for (std::size_t k = 0; k < cloud.size(); ++k)
    {
      if (in_side[k])
        EXPECT_EQ(std::memcmp(&kept[k], &cloud[k], sizeof(pcl::PointXYZ)), 0) << k;
      else
        EXPECT_FALSE(finitePoint(kept[k])) << k;
    }
    EXPECT_FALSE(negative && side.empty());
  }
}

// ---------------------------------------------------------------------------------------------
// Parameters: zero, negative, NaN, infinite, huge

namespace
{
const std::vector<double> kBadReals{0., -1., -1e-9, kNaN, kInf, -kInf, 1e30, 1e-30};
const std::vector<int> kBadCounts{0, -1, -2147483647 - 1, 2147483647};

/** Runs \a run for every bad value set by \a set on a fresh object; \a run returns the object's
 *  error message ("" = success) and checks the result itself. */
template <typename Value>
void
tryValues(const std::string& name, const std::vector<Value>& values, const std::function<std::string(Value)>& run)
{
  for (const Value v : values)
  {
    SCOPED_TRACE(name + " = " + std::to_string(v));
    const std::string error = run(v);
    if (!error.empty())
      EXPECT_TRUE(isOneLine(error)) << error;
    // A refused parameter is named by its field.
    if (error.find("invalid parameter ") != std::string::npos)
      EXPECT_NE(error.find("invalid parameter " + name + " = "), std::string::npos) << error;
  }
}

/** The arm every parameter sweep runs on, with its axis, surface and profiles. Under the sanitizers
 *  (sanitized()) half as big: a bad value takes the same code on 3000 points, each run a whole
 *  instrumented stage (or pipeline). */
struct Fixture
{
  Cloud::Ptr cloud = xyz(smallArm(sanitized() ? 3000 : 6000));
  AxisCloud::Ptr axis{new AxisCloud};
  pcl::PointCloud<RectangularSurfacePoint>::Ptr surface{new pcl::PointCloud<RectangularSurfacePoint>};
  RectangularSurfaceProfiles::ConstPtr profiles;
  Fixture()
  {
    MedialAxisEstimation<pcl::PointXYZ> mae;
    mae.setInputCloud(cloud);
    mae.compute(*axis);
    RectangularSurfaceClassification<pcl::PointXYZ> rsc;
    rsc.setInputCloud(cloud);
    rsc.setAxis(axis);
    rsc.compute(*surface);
    profiles = rsc.getProfiles();
  }
};

const Fixture&
fixture()
{
  static const Fixture f;
  return f;
}
}  // namespace

// The ranges every parameter check is a table of: their bounds, open or closed, finite or not,
// and the text a refusal says them in.
TEST(RobustnessParameters, RangesHoldTheirBoundsAndSayThem)
{
  using namespace pcl_decoration::detail;
  const ParameterRange non_negative = atLeast(0), positive = finiteIn(above(0)), unit = between(0, 1, false, true);
  EXPECT_TRUE(non_negative.contains(0.) && non_negative.contains(kInf));
  EXPECT_FALSE(non_negative.contains(-1e-300) || non_negative.contains(kNaN));
  EXPECT_TRUE(positive.contains(1e-300) && positive.contains(1e300));
  EXPECT_FALSE(positive.contains(0.) || positive.contains(kInf) || positive.contains(kNaN));
  EXPECT_TRUE(unit.contains(0.) && unit.contains(0.999));
  EXPECT_FALSE(unit.contains(1.) || unit.contains(-0.001) || unit.contains(kNaN));
  EXPECT_FALSE(finiteIn(ParameterRange()).contains(-kInf));
  EXPECT_EQ(non_negative.text(), ">= 0");
  EXPECT_EQ(positive.text(), "> 0 and finite");
  EXPECT_EQ(unit.text(), "in [0, 1)");
  EXPECT_EQ(between(0.5, 1, true).text(), "in (0.5, 1]");
  EXPECT_EQ(finiteIn(ParameterRange()).text(), "finite");
  EXPECT_EQ(firstOutOfRange({{"a", 1, non_negative}, {"b", 0, positive}, {"c", -1, non_negative}}),
            "invalid parameter b = 0 (must be > 0 and finite)");
  EXPECT_EQ(firstOutOfRange({{"a", 1, non_negative}, {"b", 2.5, positive}}), "");
}

namespace
{
/** The invariants of one table: every field named as a C++ identifier, every default inside its
 *  range, the choices' words those the struct's value is shown by; collects the options in
 *  \a options ("<prefix><option>"), each new. */
template <typename P>
void
expectSoundTable(const std::string& prefix, std::set<std::string>& options)
{
  using Kind = typename ParameterField<P>::Kind;
  const P defaults;
  std::set<std::string> names;
  for (const ParameterField<P>& field : parameterTable<P>())
  {
    SCOPED_TRACE(field.name);
    EXPECT_TRUE(names.insert(field.name).second) << "twice in its table";
    EXPECT_TRUE(!field.name.empty() &&
                field.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz_0123456789") == std::string::npos);
    if (field.kind == Kind::Real || field.kind == Kind::Count)
      EXPECT_TRUE(field.range.contains(field.get(defaults))) << field.get(defaults) << " not " << field.range.text();
    if (field.kind == Kind::Choice)
    {
      EXPECT_FALSE(field.choices.empty());
      EXPECT_FALSE(field.shown(defaults).empty()) << "the default is none of the choices";
    }
    if (field.kind == Kind::Switch)
      EXPECT_NE(field.get(defaults) != 0., field.switch_to) << "a switch sets the default";
    if (field.option.empty())
      continue;
    EXPECT_EQ(field.option.find_first_not_of("abcdefghijklmnopqrstuvwxyz-0123456789"), std::string::npos);
    EXPECT_TRUE(options.insert(prefix + field.option).second) << prefix << field.option << " twice";
    EXPECT_EQ(field.value.empty(), field.kind == Kind::Switch);
    EXPECT_FALSE(field.help.empty());
  }
}
}  // namespace

// The one table per parameter struct that the stages' checks, the tools' options and the sweeps
// below read: sound, and no option twice in the tool that registers them all.
TEST(RobustnessParameters, TablesAreSound)
{
  std::set<std::string> segment_options;
  expectSoundTable<DecorationSegmentationParameters>("--", segment_options);
  expectSoundTable<MedialAxisParameters>("--axis-", segment_options);
  expectSoundTable<TemplateSegmentationParameters>("--", segment_options);
  expectSoundTable<BSplineSurfaceParameters>("--", segment_options);
  expectSoundTable<HeightRefinementParameters>("--", segment_options);
  EXPECT_GE(segment_options.size(), 70u);
  // A count set from any number is defined: truncated, and saturated at its type's bounds.
  const auto& table = parameterTable<BSplineSurfaceParameters>();
  const auto max_rounds =
      std::find_if(table.begin(), table.end(), [](const auto& f) { return f.name == "max_rounds"; });
  ASSERT_NE(max_rounds, table.end());
  BSplineSurfaceParameters p;
  max_rounds->set(p, 7.9);
  EXPECT_EQ(p.max_rounds, 7);
  max_rounds->set(p, 1e300);
  EXPECT_EQ(p.max_rounds, std::numeric_limits<int>::max());
  max_rounds->set(p, -kInf);
  EXPECT_EQ(p.max_rounds, std::numeric_limits<int>::lowest());
  max_rounds->set(p, kNaN);
  EXPECT_EQ(p.max_rounds, 0);
  EXPECT_EQ(detail::firstOutOfRange(table, p), "invalid parameter max_rounds = 0 (must be >= 1)");
}

TEST(RobustnessParameters, MedialAxisEstimation)
{
  const Fixture& f = fixture();
  ASSERT_GE(f.axis->size(), 2u);
  const auto run = [&f](const std::function<void(MedialAxisParameters&)>& set) {
    MedialAxisEstimation<pcl::PointXYZ> mae;
    mae.setInputCloud(f.cloud);
    MedialAxisParameters p;
    set(p);
    mae.setParameters(p);
    AxisCloud axis;
    mae.compute(axis);
    EXPECT_EQ(axis.empty(), !mae.getErrorMessage().empty());
    for (const auto& a : axis)
      EXPECT_TRUE(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z));
    return mae.getErrorMessage();
  };
  using Real = std::function<std::string(double)>;
  using Count = std::function<std::string(int)>;
  using Kind = ParameterField<MedialAxisParameters>::Kind;
  const auto reals = fieldsOf<MedialAxisParameters>(Kind::Real);
  // Each run is a whole estimation on the fixture's arm; under the sanitizers each parameter tries
  // one of the bad values, in turn (sweepShare: the parameters still try every value).
  for (std::size_t k = 0; k < reals.size(); ++k)
    tryValues<double>(reals[k]->name, sweepShare(kBadReals, k), Real([&, field = reals[k]](double v) {
                        return run([&](MedialAxisParameters& p) {
                          p.method = MedialAxisMethod::Centred;  // skeleton and centring both
                          field->set(p, v);
                        });
                      }));
  const auto counts = fieldsOf<MedialAxisParameters>(Kind::Count);
  for (std::size_t k = 0; k < counts.size(); ++k)
    tryValues<int>(
        counts[k]->name, sweepShare(kBadCounts, k, kBadCounts.size() / 4),
        Count([&, field = counts[k]](int v) { return run([&](MedialAxisParameters& p) { field->set(p, v); }); }));
}

TEST(RobustnessParameters, TinySlabThicknessIsRaisedToHoldPoints)
{
  // A slab of 1e-6 (a unit slip) once meant a slab and a bucket per micro-length: gigabytes and an
  // abort on a 6000-point arm. It is raised to 100 points per slab on average; the axis stays near
  // the default one.
  const Fixture& f = fixture();
  ASSERT_GE(f.axis->size(), 2u);
  for (const float thickness : {1e-6f, 1e-4f})
  {
    MedialAxisEstimation<pcl::PointXYZ> mae;
    mae.setInputCloud(f.cloud);
    MedialAxisParameters p;
    p.slab_thickness = thickness;
    mae.setParameters(p);
    AxisCloud axis;
    mae.compute(axis);
    ASSERT_TRUE(mae.getErrorMessage().empty()) << mae.getErrorMessage();
    ASSERT_GE(axis.size(), 2u);
    double radius = 0., worst = 0.;
    for (const auto& a : *f.axis)
      radius += a.radius / static_cast<double>(f.axis->size());
    for (const auto& a : axis)
    {
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& b : *f.axis)
        nearest = std::min(nearest, static_cast<double>((a.getVector3fMap() - b.getVector3fMap()).norm()));
      worst = std::max(worst, nearest);
    }
    EXPECT_LT(worst, 0.25 * radius) << "slab " << thickness;
  }
}

TEST(RobustnessParameters, RectangularSurfaceClassificationAndGraph)
{
  const Fixture& f = fixture();
  ASSERT_GE(f.axis->size(), 2u);
  const auto classify = [&f](int sectors, double spacing) {
    RectangularSurfaceClassification<pcl::PointXYZ> rsc;
    rsc.setInputCloud(f.cloud);
    rsc.setAxis(f.axis);
    rsc.setSectorCount(sectors);
    rsc.setPointSpacing(spacing);
    pcl::PointCloud<RectangularSurfacePoint> surface;
    rsc.compute(surface);
    EXPECT_TRUE(surface.empty() || surface.size() == f.cloud->size());
    EXPECT_EQ(surface.empty(), !rsc.getErrorMessage().empty()) << rsc.getErrorMessage();
    if (!surface.empty())
      EXPECT_GE(rsc.getStripCount(), 1u);
    return rsc.getErrorMessage();
  };
  tryValues<int>("sector_count", {-1, -2147483647 - 1, 2147483647, 1, 2, 100000},
                 std::function<std::string(int)>([&](int m) { return classify(m, 0.); }));
  tryValues<double>("point_spacing", kBadReals,
                    std::function<std::string(double)>([&](double h) { return classify(0, h); }));

  tryValues<double>("graph radius", kBadReals, std::function<std::string(double)>([&f](double r) {
                      DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> dg;
                      dg.setInputCloud(f.cloud);
                      dg.setProfiles(f.profiles);
                      dg.setRadiusSearch(r);
                      pcl::PointCloud<TangentVariation> alpha;
                      dg.compute(alpha);
                      EXPECT_TRUE(alpha.empty() || alpha.size() == f.cloud->size());
                      EXPECT_EQ(alpha.empty(), !dg.getErrorMessage().empty()) << dg.getErrorMessage();
                      if (r > 0. && std::isfinite(r))
                        EXPECT_EQ(alpha.size(), f.cloud->size());
                      return dg.getErrorMessage();
                    }));
  // k-nearest search is refused.
  DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> dg;
  dg.setInputCloud(f.cloud);
  dg.setProfiles(f.profiles);
  dg.setKSearch(8);
  pcl::PointCloud<TangentVariation> alpha;
  dg.compute(alpha);
  EXPECT_TRUE(alpha.empty());
  EXPECT_NE(dg.getErrorMessage().find("k-nearest"), std::string::npos) << dg.getErrorMessage();
  // tangentVariation itself.
  Profile profile;
  profile.l = {0.f, 1.f, 2.f, 3.f, 4.f};
  profile.d = {0.f, 0.f, 1.f, 0.f, 0.f};
  for (const double r : kBadReals)
  {
    const auto a = tangentVariation(profile, r, true);
    EXPECT_TRUE(a.empty() || a.size() == profile.size()) << r;
  }
}

TEST(RobustnessParameters, TemplateDecorationSegmentation)
{
  const Fixture& f = fixture();
  const auto run = [&f](const std::function<void(TemplateSegmentationParameters&)>& set) {
    TemplateDecorationSegmentation<pcl::PointXYZ> tds;
    tds.setInputCloud(f.cloud);
    tds.setProfiles(f.profiles);
    TemplateSegmentationParameters p;
    set(p);
    tds.setParameters(p);
    pcl::Indices decoration, background;
    tds.filter(decoration);
    tds.setNegative(true);
    tds.filter(background);
    if (tds.getErrorMessage().empty())
      expectPartition(decoration, background, allIndices(f.cloud->size()), "template");
    else
      EXPECT_TRUE(decoration.empty() && background.empty());
    return tds.getErrorMessage();
  };
  for (const auto* field :
       fieldsOf<TemplateSegmentationParameters>(ParameterField<TemplateSegmentationParameters>::Kind::Real))
    for (const CandidateRule rule : {CandidateRule::FootAndTop, CandidateRule::EveryAreaEdge})
      tryValues<double>(field->name, kBadReals, std::function<std::string(double)>([&, field, rule](double v) {
                          return run([&](TemplateSegmentationParameters& p) {
                            p.rule = rule;
                            p.extend_to_minimum = rule == CandidateRule::EveryAreaEdge;
                            field->set(p, v);
                          });
                        }));
  // 2147483647: RobustnessParameters.HugeCountsAreRefused.
  tryValues<int>("half_samples", {0, -1, -2147483647 - 1, 64}, std::function<std::string(int)>([&](int n) {
                   return run([n](TemplateSegmentationParameters& p) { p.half_samples = n; });
                 }));
}

TEST(RobustnessParameters, BSplineSurfaceFittingAndHeightRefinement)
{
  const Fixture& f = fixture();
  ASSERT_GE(f.axis->size(), 2u);
  const LimbChart::Ptr chart(new LimbChart);
  ASSERT_TRUE(chart->compute(*f.cloud, f.axis));
  const auto fit = [&f, &chart](const BSplineSurfaceParameters& p, BSplineSurface::Ptr& base) {
    BSplineSurfaceFitting<pcl::PointXYZ> fitting;
    fitting.setInputCloud(f.cloud);
    fitting.setLimbChart(chart);
    fitting.setParameters(p);
    base.reset(new BSplineSurface);
    fitting.compute(*base);
    EXPECT_EQ(base->empty(), !fitting.getErrorMessage().empty());
    if (fitting.getErrorMessage().empty())
      EXPECT_EQ(fitting.getHeights().size(), f.cloud->size());
    return fitting.getErrorMessage();
  };
  using FitKind = ParameterField<BSplineSurfaceParameters>::Kind;
  for (const auto* field : fieldsOf<BSplineSurfaceParameters>(FitKind::Real))
    tryValues<double>(field->name, kBadReals, std::function<std::string(double)>([&, field](double v) {
                        BSplineSurfaceParameters p;
                        field->set(p, v);
                        BSplineSurface::Ptr base;
                        return fit(p, base);
                      }));
  for (const auto* field : fieldsOf<BSplineSurfaceParameters>(FitKind::Count))
    tryValues<int>(field->name, kBadCounts, std::function<std::string(int)>([&, field](int v) {
                     BSplineSurfaceParameters p;
                     field->set(p, v);
                     BSplineSurface::Ptr base;
                     return fit(p, base);
                   }));

  BSplineSurface::Ptr base;
  ASSERT_EQ(fit(BSplineSurfaceParameters(), base), "");
  const auto refine = [&](const HeightRefinementParameters& p) {
    HeightRefinement<pcl::PointXYZ> refinement;
    refinement.setInputCloud(f.cloud);
    refinement.setBaseSurface(base);
    refinement.setLimbChart(chart);
    refinement.setParameters(p);
    pcl::Indices decoration;
    refinement.segment(decoration);
    if (refinement.getErrorMessage().empty())
      EXPECT_EQ(refinement.getLabels().size(), f.cloud->size());
    else
      EXPECT_TRUE(decoration.empty());
    return refinement.getErrorMessage();
  };
  using HeightKind = ParameterField<HeightRefinementParameters>::Kind;
  for (const auto* field : fieldsOf<HeightRefinementParameters>(HeightKind::Real))
    tryValues<double>(field->name, kBadReals, std::function<std::string(double)>([&, field](double v) {
                        HeightRefinementParameters p;
                        field->set(p, v);
                        return refine(p);
                      }));
  // label_neighbours 2147483647: RobustnessParameters.HugeCountsAreRefused.
  for (const auto* field : fieldsOf<HeightRefinementParameters>(HeightKind::Count))
    tryValues<int>(field->name, {0, -1, -2147483647 - 1, field->name == "label_neighbours" ? 1000 : 2147483647},
                   std::function<std::string(int)>([&, field](int v) {
                     HeightRefinementParameters p;
                     field->set(p, v);
                     return refine(p);
                   }));
}

TEST(RobustnessParameters, Pipeline)
{
  const Fixture& f = fixture();
  const auto run = [&f](const std::function<void(DecorationSegmentationParameters&)>& set) {
    DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
    pipeline.setInputCloud(f.cloud);
    DecorationSegmentationParameters p;
    set(p);
    pipeline.setParameters(p);
    std::vector<pcl::PointIndices> parts;
    pipeline.segment(parts);
    if (pipeline.getErrorMessage().empty())
      expectValidParts(parts, *f.cloud, "pipeline");
    else
      EXPECT_TRUE(parts.empty());
    return pipeline.getErrorMessage();
  };
  using Kind = ParameterField<DecorationSegmentationParameters>::Kind;
  const auto reals = fieldsOf<DecorationSegmentationParameters>(Kind::Real);
  // Each run is a whole pipeline on the fixture's arm; under the sanitizers each parameter goes
  // through one of the two methods with a quarter of the bad values, in turn (sweepShare): every
  // bad value is still tried, and each method on half the parameters.
  const std::vector<SegmentationMethod> methods{SegmentationMethod::Refined, SegmentationMethod::Template};
  for (std::size_t k = 0; k < reals.size(); ++k)
    for (const SegmentationMethod method : sweepShare(methods, k))
      tryValues<double>(reals[k]->name, sweepShare(kBadReals, k, kBadReals.size() / 4),
                        std::function<std::string(double)>([&, field = reals[k], method](double v) {
                          return run([&](DecorationSegmentationParameters& p) {
                            p.method = method;
                            p.refined_modification = true;
                            field->set(p, v);
                          });
                        }));
  // template_sample, a size, takes the values below instead.
  std::vector<const ParameterField<DecorationSegmentationParameters>*> counts;
  for (const auto* field : fieldsOf<DecorationSegmentationParameters>(Kind::Count))
    if (field->name != "template_sample")
      counts.push_back(field);
  for (std::size_t k = 0; k < counts.size(); ++k)
    for (const SegmentationMethod method : sweepShare(methods, k))
      tryValues<int>(counts[k]->name, sweepShare(kBadCounts, k, kBadCounts.size() / 2),
                     std::function<std::string(int)>([&, field = counts[k], method](int v) {
                       return run([&](DecorationSegmentationParameters& p) {
                         p.method = method;
                         p.refined_modification = true;
                         field->set(p, v);
                       });
                     }));
  // A template sample of a few points (or none left: more than the cloud) is no error of the input.
  for (const std::size_t sample :
       {std::size_t(1), std::size_t(2), std::size_t(10), std::size_t(100), std::numeric_limits<std::size_t>::max()})
  {
    const std::string message = run([&](DecorationSegmentationParameters& p) { p.template_sample = sample; });
    EXPECT_TRUE(message.empty() || isOneLine(message)) << "template_sample " << sample << ": " << message;
  }
}

// ---------------------------------------------------------------------------------------------
// Files

TEST(RobustnessFiles, EveryBadFileIsRefusedWithOneLine)
{
  const TempFolder folder;
  for (const std::string& path : writeBadFiles(folder))
  {
    pcl::PointCloud<pcl::PointXYZL> cloud;
    cloud.resize(5);
    InputCloudInfo info;
    info.has_label = true;
    EXPECT_FALSE(loadInputCloud(path, cloud, info, 1000)) << path;
    EXPECT_TRUE(cloud.empty()) << path;
    EXPECT_TRUE(isOneLine(info.error)) << path << ": '" << info.error << "'";
    EXPECT_EQ(info.error.rfind(path, 0), 0u) << "the message names the file: " << info.error;
    EXPECT_FALSE(info.from_mesh);
  }
}

TEST(RobustnessFiles, GoodFilesOfEveryEncodingLoadTheSamePoints)
{
  const TempFolder folder;
  writeBadFiles(folder);
  const pcl::PointCloud<pcl::PointXYZL> arm = smallArm(3000);
  for (const std::string name :
       {"good_ascii.pcd", "good_binary.pcd", "good_compressed.pcd", "good_ascii.ply", "good_binary.ply"})
  {
    pcl::PointCloud<pcl::PointXYZL> cloud;
    InputCloudInfo info;
    ASSERT_TRUE(loadInputCloud(folder / name, cloud, info)) << name << ": " << info.error;
    ASSERT_EQ(cloud.size(), arm.size()) << name;
    EXPECT_TRUE(info.has_label) << name;
    for (std::size_t k = 0; k < arm.size(); k += 97)
    {
      EXPECT_NEAR(cloud[k].x, arm[k].x, 1e-3 * (1. + std::abs(arm[k].x))) << name;
      EXPECT_EQ(cloud[k].label, arm[k].label) << name;
    }
  }
}

TEST(RobustnessFiles, NonFiniteAndOrganizedCloudsLoadAsTheyAre)
{
  // A cloud with NaN / Inf points and an organized one load unchanged (is_dense false), and the
  // pipeline then leaves the non-finite points in the background.
  const TempFolder folder;
  pcl::PointCloud<pcl::PointXYZL> arm = smallArm(4000);
  arm.resize(4000);
  for (std::size_t k = 0; k < arm.size(); k += 5)
    arm[k].y = (k % 2) ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  arm.width = 80;
  arm.height = 50;
  arm.is_dense = false;
  for (const bool binary : {false, true})
  {
    const std::string path = folder / (binary ? "nan_binary.pcd" : "nan_ascii.pcd");
    binary ? pcl::io::savePCDFileBinary(path, arm) : pcl::io::savePCDFileASCII(path, arm);
    pcl::PointCloud<pcl::PointXYZL> cloud;
    InputCloudInfo info;
    ASSERT_TRUE(loadInputCloud(path, cloud, info)) << info.error;
    ASSERT_EQ(cloud.size(), arm.size());
    EXPECT_EQ(cloud.width, 80u);
    EXPECT_EQ(cloud.height, 50u);
    EXPECT_FALSE(cloud.is_dense);
    for (std::size_t k = 0; k < arm.size(); ++k)
      EXPECT_EQ(std::isfinite(cloud[k].y), std::isfinite(arm[k].y)) << k;
  }
}

TEST(RobustnessFiles, DegenerateMeshesSampleOnlyTheirRealTriangles)
{
  const TempFolder folder;
  // Two real triangles and a degenerate one, a face with an index out of range, a NaN vertex.
  writeText(folder / "mixed.ply",
            "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 5\nproperty list uchar int vertex_indices\nend_header\n"
            "0 0 0\n1 0 0\n0 1 0\n2 2 2\n2 2 2\nnan 0 0\n3 0 1 2\n3 3 4 3\n3 0 1 9\n3 0 5 1\n4 0 1 3 2\n");
  pcl::PointCloud<pcl::PointXYZL> cloud;
  InputCloudInfo info;
  ASSERT_TRUE(loadInputCloud(folder / "mixed.ply", cloud, info, 500)) << info.error;
  EXPECT_TRUE(info.from_mesh);
  ASSERT_EQ(cloud.size(), 500u);
  for (const auto& p : cloud)
  {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    EXPECT_LE(p.x + p.y, 4.f + 1e-4f);
  }
  // No samples asked of a mesh: an error, not a crash.
  EXPECT_FALSE(loadInputCloud(folder / "mixed.ply", cloud, info, 0));
  EXPECT_TRUE(isOneLine(info.error));
  // sampleMeshSurface on a mesh with no polygons, or with no vertices.
  pcl::PolygonMesh empty;
  pcl::PointCloud<pcl::PointXYZ> samples;
  EXPECT_FALSE(sampleMeshSurface(empty, 100, 1, samples));
  EXPECT_TRUE(samples.empty());
}

// ---------------------------------------------------------------------------------------------
// Evaluation and generator parameters

TEST(RobustnessEvaluation, MismatchedOrEmptyInputs)
{
  EXPECT_THROW(evaluateLabels({0, 1}, {0}), std::invalid_argument);
  const SegmentationScore none = evaluateLabels({}, {});
  EXPECT_EQ(none.points, 0u);
  EXPECT_EQ(none.ER, 0.);
  const SegmentationScore all_wrong = evaluateLabels({0, 0}, {1, 2});
  EXPECT_TRUE(std::isinf(all_wrong.ER));
  EXPECT_NE(all_wrong.toJson().find("null"), std::string::npos);
  EXPECT_EQ(all_wrong.toJson().find("inf"), std::string::npos);
  EXPECT_EQ(all_wrong.toJson().find("nan"), std::string::npos);
  const SegmentationScore huge_labels = evaluateLabels({4294967295u, 0}, {4294967295u, 4294967295u});
  EXPECT_EQ(huge_labels.gt_parts, 1u);

  pcl::PointCloud<pcl::PointXYZL> a, b;
  a.resize(3);
  b.resize(2);
  EXPECT_THROW(evaluateClouds(a, b), std::invalid_argument);
  b.resize(3);
  a[1].x = b[1].x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NO_THROW(evaluateClouds(a, b));
  b[2].y = 1.f;
  EXPECT_THROW(evaluateClouds(a, b), std::invalid_argument);
  b[2].y = 0.f;
  EXPECT_THROW(evaluateClouds(a, b, kNaN), std::invalid_argument);
  EXPECT_NO_THROW(evaluateClouds(a, b, kInf));
  a.clear();
  b.clear();
  EXPECT_EQ(evaluateClouds(a, b).points, 0u);
}

TEST(RobustnessGenerator, NonsensicalParametersThrowInvalidArgument)
{
  using P = SyntheticLimbParameters;
  const std::vector<std::pair<std::string, std::function<void(P&)>>> cases{
      {"radius 0", [](P& p) { p.radius = 0.; }},
      {"radius -1", [](P& p) { p.radius = -1.; }},
      {"radius nan", [](P& p) { p.radius = kNaN; }},
      {"radius inf", [](P& p) { p.radius = kInf; }},
      {"length 0", [](P& p) { p.length = 0.; }},
      {"length nan", [](P& p) { p.length = kNaN; }},
      {"length 1e30", [](P& p) { p.length = 1e30; }},
      {"profile empty", [](P& p) { p.radius_profile.clear(); }},
      {"profile 0",
       [](P& p) {
         p.radius_profile = {1., 0., 1.};
       }},
      {"profile nan",
       [](P& p) {
         p.radius_profile = {1., kNaN};
       }},
      {"bend nan", [](P& p) { p.bend = kNaN; }},
      {"bend 1e9", [](P& p) { p.bend = 1e9; }},
      {"ellipse 0", [](P& p) { p.ellipse_ratio = 0.; }},
      {"ellipse nan", [](P& p) { p.ellipse_ratio = kNaN; }},
      {"points 0", [](P& p) { p.point_count = 0; }},
      {"points huge", [](P& p) { p.point_count = std::numeric_limits<std::size_t>::max(); }},
      {"noise -1", [](P& p) { p.noise = -1.; }},
      {"noise nan", [](P& p) { p.noise = kNaN; }},
      {"noise inf", [](P& p) { p.noise = kInf; }},
      {"density 2", [](P& p) { p.density_variation = 2.; }},
      {"density nan", [](P& p) { p.density_variation = kNaN; }},
      {"overlap -1", [](P& p) { p.overlap_fraction = -1.; }},
      {"overlap nan", [](P& p) { p.overlap_fraction = kNaN; }},
      {"strays -1", [](P& p) { p.stray_fraction = -1.; }},
      {"strays nan", [](P& p) { p.stray_fraction = kNaN; }},
      {"strays 1e30", [](P& p) { p.stray_fraction = 1e30; }},
      {"units", [](P& p) { p.units = "furlong"; }},
      {"band width nan",
       [](P& p) {
         p.bands.push_back(BandDecoration());
         p.bands.back().width = kNaN;
       }},
      {"band width -1",
       [](P& p) {
         p.bands.push_back(BandDecoration());
         p.bands.back().width = -1.;
       }},
      {"band height nan",
       [](P& p) {
         p.bands.push_back(BandDecoration());
         p.bands.back().height = kNaN;
       }},
      {"band ornament -5",
       [](P& p) {
         p.bands.push_back(BandDecoration());
         p.bands.back().ornament_count = -5;
       }},
      {"strand empty path",
       [](P& p) {
         p.strands.push_back(StrandDecoration());
         p.strands.back().paths = {{}};
       }},
      {"strand nan",
       [](P& p) {
         p.strands.push_back(StrandDecoration());
         p.strands.back().paths = {{Eigen::Vector2d(0.2, 0.), Eigen::Vector2d(kNaN, 1.)}};
       }},
      {"beads -1",
       [](P& p) {
         p.bead_rows.push_back(BeadRowDecoration());
         p.bead_rows.back().path = {Eigen::Vector2d(0.2, 0.), Eigen::Vector2d(0.4, 1.)};
         p.bead_rows.back().count = -1;
       }},
      {"beads huge",
       [](P& p) {
         p.bead_rows.push_back(BeadRowDecoration());
         p.bead_rows.back().path = {Eigen::Vector2d(0.2, 0.), Eigen::Vector2d(0.4, 1.)};
         p.bead_rows.back().count = 2147483647;
       }},
      {"hole nan",
       [](P& p) {
         p.holes.push_back(ScanHole());
         p.holes.back().radius = kNaN;
       }},
      {"hole -1", [](P& p) {
         p.holes.push_back(ScanHole());
         p.holes.back().radius = -1.;
       }}};
  for (const auto& [name, set] : cases)
  {
    P p = P::preset("arm");
    p.point_count = 2000;
    set(p);
    try
    {
      const SyntheticLimb limb(p);
      // Accepted: then it must generate a sensible cloud (finite points, labels in range).
      pcl::PointCloud<pcl::PointXYZL> cloud;
      limb.generate(cloud);
      EXPECT_FALSE(cloud.empty()) << name;
      for (const auto& q : cloud)
      {
        ASSERT_TRUE(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) << name;
        ASSERT_LE(q.label, limb.partCount()) << name;
      }
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_TRUE(isOneLine(e.what())) << name << ": " << e.what();
    }
  }
  EXPECT_THROW(SyntheticLimbParameters::preset("no such preset"), std::invalid_argument);
  EXPECT_THROW(SyntheticLimbParameters::preset(""), std::invalid_argument);
}

TEST(RobustnessGenerator, QueriesOnNonFinitePointsAreNaNNotCrashes)
{
  auto p = SyntheticLimbParameters::preset("arm");
  p.point_count = 2000;
  const SyntheticLimb limb(p);
  const Eigen::Vector3d nan_point(kNaN, 0., 0.), inf_point(kInf, kInf, 0.), far(1e30, -1e30, 1e30);
  EXPECT_TRUE(std::isnan(limb.nearestSurfacePoint(nan_point).distance));
  EXPECT_TRUE(std::isnan(limb.nearestSurfacePoint(inf_point).distance));
  const SurfaceSample s = limb.nearestSurfacePoint(far);
  EXPECT_TRUE(std::isnan(s.distance) || s.distance > 1e20);
  EXPECT_TRUE(std::isnan(limb.distanceToBackground(nan_point)) || std::isinf(limb.distanceToBackground(nan_point)));
  for (const double s_value : {-1e30, kNaN, 1e30})
    for (const double theta : {kNaN, 1e30, -7.})
    {
      (void)limb.labelAt(s_value, theta);
      (void)limb.decorationHeight(s_value, theta);
      (void)limb.surfacePoint(s_value, theta);
    }
  pcl::PointCloud<AxisPoint> axis;
  for (const double step : {-1., 0., kNaN, 1e-300, 1e30})
  {
    limb.centreline(axis, step);
    EXPECT_LE(axis.size(), 10000000u) << step;
  }
  pcl::PointCloud<pcl::PointXYZL> empty;
  EXPECT_NO_THROW(limb.labellingFloor(empty));
}

// Counts and lengths far beyond any scan are refused with one line: a 2^32-sample template, a
// 2^31-neighbour refinement and a window wider than 1e7 samples used to allocate without bound or
// read out of bounds.
TEST(RobustnessParameters, HugeCountsAreRefused)
{

  const Fixture& f = fixture();
  TemplateDecorationSegmentation<pcl::PointXYZ> tds;
  tds.setInputCloud(f.cloud);
  tds.setProfiles(f.profiles);
  TemplateSegmentationParameters huge_template;
  huge_template.half_samples = 2147483647;
  tds.setParameters(huge_template);
  pcl::Indices decoration;
  tds.filter(decoration);
  EXPECT_TRUE(isOneLine(tds.getErrorMessage()));
  for (const double huge : {2147483647., 1e30})
  {
    TemplateDecorationSegmentation<pcl::PointXYZ> wide;
    wide.setInputCloud(f.cloud);
    wide.setProfiles(f.profiles);
    TemplateSegmentationParameters window;
    window.window_half_width = huge;
    wide.setParameters(window);
    wide.filter(decoration);
    EXPECT_TRUE(isOneLine(wide.getErrorMessage())) << huge;
  }

  BSplineSurfaceFitting<pcl::PointXYZ> fitting;
  fitting.setInputCloud(f.cloud);
  fitting.setAxis(f.axis);
  const BSplineSurface::Ptr base(new BSplineSurface);
  fitting.compute(*base);
  HeightRefinement<pcl::PointXYZ> refinement;
  refinement.setInputCloud(f.cloud);
  refinement.setBaseSurface(base);
  HeightRefinementParameters huge_count;
  huge_count.label_neighbours = 2147483647;
  refinement.setParameters(huge_count);
  pcl::Indices refined;
  refinement.segment(refined);
  EXPECT_TRUE(isOneLine(refinement.getErrorMessage()));
}
