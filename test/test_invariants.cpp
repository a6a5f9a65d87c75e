/**
 * \file test_invariants.cpp
 * \brief Issue 9, the invariants: decoration and background are disjoint and together the input
 *        (each index once, also with indices, NaN points and duplicates); setNegative gives
 *        exactly the complement; every stage gives identical results across runs and thread
 *        counts (1 and 2 OpenMP threads); a rigid motion plus a uniform scale of the input changes
 *        at most 0.5 % of the labels of the whole default pipeline.
 */

#include "robustness_support.h"

#include <pcl_decoration/bspline_surface_fitting.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/differentiation_graph_feature.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/height_refinement.h>
#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/rectangular_surface_classification.h>
#include <pcl_decoration/template_decoration_segmentation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <cstring>
#include <numeric>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace
{
using namespace pcl_decoration;
using namespace pcl_decoration_test;

/** Everything every stage computes on one cloud, for comparing runs bit for bit. */
struct StageResults
{
  std::vector<float> axis;     ///< every float of every axis sample
  std::vector<float> surface;  ///< ring, sector and coordinates of every point
  std::vector<float> alpha;
  pcl::Indices template_decoration, template_background;
  std::vector<float> heights;  ///< base-surface heights
  pcl::Indices refined;
  std::vector<std::vector<pcl::index_t>> parts_refined, parts_template;
};

/** Compares float vectors bitwise (NaN equal to NaN). */
bool
sameBits(const std::vector<float>& a, const std::vector<float>& b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

/** \brief \a pipeline run with default parameters but \a method on \a cloud: its parts (no error
 *  expected). */
std::vector<pcl::PointIndices>
pipelineParts(DecorationSegmentationPipeline<pcl::PointXYZ>& pipeline, const Cloud::Ptr& cloud,
              SegmentationMethod method)
{
  pipeline.setInputCloud(cloud);
  DecorationSegmentationParameters parameters;
  parameters.method = method;
  pipeline.setParameters(parameters);
  std::vector<pcl::PointIndices> parts;
  pipeline.segment(parts);
  EXPECT_TRUE(pipeline.getErrorMessage().empty()) << pipeline.getErrorMessage();
  return parts;
}

std::vector<std::vector<pcl::index_t>>
partIndices(const std::vector<pcl::PointIndices>& parts)
{
  std::vector<std::vector<pcl::index_t>> out;
  for (const auto& part : parts)
    out.emplace_back(part.indices.begin(), part.indices.end());
  return out;
}

StageResults
runStages(const Cloud::Ptr& cloud)
{
  StageResults r;
  MedialAxisEstimation<pcl::PointXYZ> mae;
  mae.setInputCloud(cloud);
  const AxisCloud::Ptr axis(new AxisCloud);
  mae.compute(*axis);
  EXPECT_GE(axis->size(), 2u) << mae.getErrorMessage();
  for (const auto& branch : mae.getBranches())
    for (const auto& a : branch)
    {
      r.axis.insert(r.axis.end(), {a.x, a.y, a.z, a.radius, a.arc_length});
      r.axis.insert(r.axis.end(), a.tangent, a.tangent + 3);
      r.axis.insert(r.axis.end(), a.normal, a.normal + 3);
      r.axis.insert(r.axis.end(), a.binormal, a.binormal + 3);
    }

  RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  rsc.setInputCloud(cloud);
  rsc.setAxis(axis);
  const pcl::PointCloud<RectangularSurfacePoint>::Ptr surface(new pcl::PointCloud<RectangularSurfacePoint>);
  rsc.compute(*surface);
  for (const auto& s : *surface)
    r.surface.insert(r.surface.end(), {float(s.ring), float(s.sector), s.u_l, s.u_d, s.v_l, s.v_d});

  DifferentiationGraphFeature<pcl::PointXYZ, TangentVariation> dg;
  dg.setInputCloud(cloud);
  dg.setProfiles(rsc.getProfiles());
  dg.setSignedAngle(true);
  pcl::PointCloud<TangentVariation> alpha;
  dg.compute(alpha);
  for (const auto& a : alpha)  // the fields only: the aligned struct has padding
    r.alpha.insert(r.alpha.end(), {a.alpha_u, a.alpha_v});

  TemplateDecorationSegmentation<pcl::PointXYZ> tds;
  tds.setInputCloud(cloud);
  tds.setProfiles(rsc.getProfiles());
  tds.filter(r.template_decoration);
  tds.setNegative(true);
  tds.filter(r.template_background);

  BSplineSurfaceFitting<pcl::PointXYZ> fitting;
  fitting.setInputCloud(cloud);
  fitting.setAxis(axis);
  fitting.setDecorationMask(pcl::IndicesConstPtr(new pcl::Indices(r.template_decoration)));
  const BSplineSurface::Ptr base(new BSplineSurface);
  fitting.compute(*base);
  r.heights = fitting.getHeights();

  HeightRefinement<pcl::PointXYZ> refinement;
  refinement.setInputCloud(cloud);
  refinement.setBaseSurface(base);
  refinement.setSeeds(pcl::IndicesConstPtr(new pcl::Indices(r.template_decoration)));
  refinement.segment(r.refined);

  for (const SegmentationMethod method : {SegmentationMethod::Refined, SegmentationMethod::Template})
  {
    DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
    const std::vector<pcl::PointIndices> parts = pipelineParts(pipeline, cloud, method);
    (method == SegmentationMethod::Refined ? r.parts_refined : r.parts_template) = partIndices(parts);
  }
  return r;
}

void
expectSame(const StageResults& a, const StageResults& b, const std::string& what)
{
  EXPECT_TRUE(sameBits(a.axis, b.axis)) << what << ": axis";
  EXPECT_TRUE(sameBits(a.surface, b.surface)) << what << ": classification";
  EXPECT_TRUE(sameBits(a.alpha, b.alpha)) << what << ": differentiation graph";
  EXPECT_EQ(a.template_decoration, b.template_decoration) << what << ": template decoration";
  EXPECT_EQ(a.template_background, b.template_background) << what << ": template background";
  EXPECT_TRUE(sameBits(a.heights, b.heights)) << what << ": base-surface heights";
  EXPECT_EQ(a.refined, b.refined) << what << ": height refinement";
  EXPECT_EQ(a.parts_refined, b.parts_refined) << what << ": refined parts";
  EXPECT_EQ(a.parts_template, b.parts_template) << what << ": template parts";
}

std::vector<std::uint32_t>
pipelineLabels(const Cloud::Ptr& cloud, SegmentationMethod method = SegmentationMethod::Refined)
{
  DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  const std::vector<pcl::PointIndices> parts = pipelineParts(pipeline, cloud, method);
  expectValidParts(parts, *cloud, "pipeline");
  return partLabels(parts, cloud->size());
}

/** Fraction of points whose decoration / background label differs. */
double
changedFraction(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b)
{
  EXPECT_EQ(a.size(), b.size());
  std::size_t changed = 0;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k)
    changed += (a[k] != 0) != (b[k] != 0);
  return a.empty() ? 0. : double(changed) / double(a.size());
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Partition and complement

TEST(Invariants, TemplateSegmentationSplitsTheIndicesExactly)
{
  // The arm with NaN points, duplicated points and an index subset with repeats left out.
  Cloud::Ptr cloud = xyz(smallArm(15000, 5));
  const std::size_t n = cloud->size();
  for (std::size_t k = 0; k < n; k += 13)
    (*cloud)[k].z = std::numeric_limits<float>::quiet_NaN();
  cloud->insert(cloud->end(), cloud->begin(), cloud->begin() + 500);
  cloud->width = static_cast<std::uint32_t>(cloud->size());
  cloud->is_dense = false;
  MedialAxisEstimation<pcl::PointXYZ> mae;
  mae.setInputCloud(cloud);
  const AxisCloud::Ptr axis(new AxisCloud);
  mae.compute(*axis);
  ASSERT_GE(axis->size(), 2u) << mae.getErrorMessage();

  std::mt19937 rng(4);
  pcl::IndicesPtr subset(new pcl::Indices);
  for (std::size_t k = 0; k < cloud->size(); ++k)
    if (rng() % 3)
      subset->push_back(static_cast<pcl::index_t>(k));
  for (const pcl::IndicesPtr& indices : {pcl::IndicesPtr(), subset})
  {
    const std::string what = indices ? "index subset" : "whole cloud";
    RectangularSurfaceClassification<pcl::PointXYZ> rsc;
    rsc.setInputCloud(cloud);
    if (indices)
      rsc.setIndices(indices);
    rsc.setAxis(axis);
    pcl::PointCloud<RectangularSurfacePoint> surface;
    rsc.compute(surface);
    ASSERT_EQ(surface.size(), indices ? indices->size() : cloud->size()) << what;

    TemplateDecorationSegmentation<pcl::PointXYZ> tds(true);
    tds.setInputCloud(cloud);
    if (indices)
      tds.setIndices(indices);
    tds.setProfiles(rsc.getProfiles());
    pcl::Indices decoration, background;
    tds.filter(decoration);
    ASSERT_TRUE(tds.getErrorMessage().empty()) << tds.getErrorMessage();
    const pcl::Indices removed_positive = *tds.getRemovedIndices();
    tds.setNegative(true);
    tds.filter(background);
    const pcl::Indices removed_negative = *tds.getRemovedIndices();
    const pcl::Indices all = indices ? *indices : allIndices(cloud->size());
    EXPECT_FALSE(decoration.empty()) << what;
    expectPartition(decoration, background, all, what);
    EXPECT_EQ(removed_positive, background) << what << ": removed indices are not the other side";
    EXPECT_EQ(removed_negative, decoration) << what;
    for (const auto i : decoration)
      EXPECT_TRUE(std::isfinite((*cloud)[i].z)) << what << ": a NaN point is decoration";
    // Filtering a cloud gives the same points as the indices.
    Cloud filtered;
    tds.setNegative(false);
    tds.filter(filtered);
    EXPECT_EQ(filtered.size(), decoration.size()) << what;
  }
}

TEST(Invariants, PipelinePartsAndBackgroundAreTheInput)
{
  Cloud::Ptr cloud = xyz(smallArm(20000, 6));
  for (std::size_t k = 0; k < cloud->size(); k += 17)
    (*cloud)[k].x = std::numeric_limits<float>::infinity();
  cloud->is_dense = false;
  for (const SegmentationMethod method : {SegmentationMethod::Refined, SegmentationMethod::Template})
  {
    DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
    const std::vector<pcl::PointIndices> parts = pipelineParts(pipeline, cloud, method);
    ASSERT_FALSE(parts.empty());
    expectValidParts(parts, *cloud, "pipeline");
    // Largest first; labels 1..K in that order; background = label 0 = the rest.
    for (std::size_t k = 1; k < parts.size(); ++k)
      EXPECT_GE(parts[k - 1].indices.size(), parts[k].indices.size());
    const auto labels = partLabels(parts, cloud->size());
    pcl::Indices decoration, background;
    for (std::size_t k = 0; k < labels.size(); ++k)
      (labels[k] ? decoration : background).push_back(static_cast<pcl::index_t>(k));
    pcl::Indices from_parts;
    for (const auto& part : parts)
      from_parts.insert(from_parts.end(), part.indices.begin(), part.indices.end());
    std::sort(from_parts.begin(), from_parts.end());
    EXPECT_EQ(from_parts, decoration);
    expectPartition(decoration, background, allIndices(cloud->size()), "pipeline labels");
    // The refined decoration and the template decoration are subsets of the finite points.
    for (const auto i : pipeline.getModifiedDecoration())
      EXPECT_TRUE(std::isfinite((*cloud)[i].x));
  }
}

TEST(Invariants, HeightRefinementLabelsEveryPointOnce)
{
  const Cloud::Ptr cloud = xyz(smallArm(15000, 8));
  MedialAxisEstimation<pcl::PointXYZ> mae;
  mae.setInputCloud(cloud);
  const AxisCloud::Ptr axis(new AxisCloud);
  mae.compute(*axis);
  ASSERT_GE(axis->size(), 2u);
  BSplineSurfaceFitting<pcl::PointXYZ> fitting;
  fitting.setInputCloud(cloud);
  fitting.setAxis(axis);
  const BSplineSurface::Ptr base(new BSplineSurface);
  fitting.compute(*base);
  ASSERT_TRUE(fitting.getErrorMessage().empty()) << fitting.getErrorMessage();
  pcl::IndicesPtr subset(new pcl::Indices);
  for (std::size_t k = 0; k < cloud->size(); k += 2)
    subset->push_back(static_cast<pcl::index_t>(k));
  HeightRefinement<pcl::PointXYZ> refinement;
  refinement.setInputCloud(cloud);
  refinement.setIndices(subset);
  refinement.setBaseSurface(base);
  pcl::Indices decoration;
  refinement.segment(decoration);
  ASSERT_TRUE(refinement.getErrorMessage().empty()) << refinement.getErrorMessage();
  ASSERT_EQ(refinement.getLabels().size(), subset->size());
  pcl::Indices expected;
  for (std::size_t k = 0; k < subset->size(); ++k)
    if (refinement.getLabels()[k])
      expected.push_back((*subset)[k]);
  EXPECT_EQ(decoration, expected);
  EXPECT_FALSE(decoration.empty());
}

// ---------------------------------------------------------------------------------------------
// Determinism

TEST(Invariants, EveryStageIsIdenticalAcrossRunsAndThreadCounts)
{
  // One, two and four or more threads, each run once (the default count's run is the first), all
  // compared with the one-thread run; the Release run also repeats the default set-up. Under the
  // sanitizers (sanitized()) a fifth of the arm and no repeat: the same parallel loops over 6000
  // points, each run a whole instrumented one (a race shows as a thread count that differs).
  const Cloud::Ptr cloud = xyz(smallArm(sanitized() ? 6000 : 30000, 10));
  const StageResults first = runStages(cloud);
  EXPECT_FALSE(first.parts_refined.empty());
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  std::map<int, StageResults> by_count{{threads, first}};
  for (const int count : {1, 2, std::max(threads, 4)})
    if (by_count.count(count) == 0)
    {
      omp_set_num_threads(count);
      by_count.emplace(count, runStages(cloud));
    }
  omp_set_num_threads(threads);
  if (!sanitized())
    expectSame(first, runStages(cloud), "second run");
  expectSame(by_count.at(1), by_count.at(2), "2 threads");
  expectSame(by_count.at(1), by_count.at(std::max(threads, 4)), "4+ threads");
#else
  expectSame(first, runStages(cloud), "second run");
  GTEST_SKIP() << "built without OpenMP: one thread only";
#endif
}

// ---------------------------------------------------------------------------------------------
// Rigid motion and uniform scale

TEST(Invariants, RigidMotionAndUniformScaleChangeAtMostHalfAPercent)
{
  // The default arm (90k points, the main job's input) moved and scaled several ways; the
  // whole default pipeline's labels may change on at most 0.5 % of the points.
  auto p = SyntheticLimbParameters::preset("arm");
  p.seed = 21;
  pcl::PointCloud<pcl::PointXYZL> labelled;
  SyntheticLimb(p).generate(labelled);
  const Cloud::Ptr cloud = xyz(labelled);
  const std::vector<std::uint32_t> reference = pipelineLabels(cloud);
  std::vector<std::uint32_t> truth;
  for (const auto& q : labelled)
    truth.push_back(q.label);
  const double reference_er = evaluateLabels(truth, reference).ER;

  struct Motion
  {
    std::string name;
    Eigen::Affine3d transform;
  };
  const Eigen::Vector3d axis1 = Eigen::Vector3d(1., 2., 3.).normalized(),
                        axis2 = Eigen::Vector3d(-2., 0.5, 1.).normalized();
  using Affine = Eigen::Affine3d;
  const std::vector<Motion> motions{
      {"rotation 1.1 rad, shift", Affine(Eigen::Translation3d(12., -7., 30.)) * Affine(Eigen::AngleAxisd(1.1, axis1))},
      {"rotation 2.7 rad, scale 2.5", Affine(Eigen::Translation3d(-3., 4., 0.5)) *
                                          Affine(Eigen::AngleAxisd(2.7, axis2)) * Affine(Eigen::Scaling(2.5))},
      {"scale 0.01 (cm to m), rotation", Affine(Eigen::AngleAxisd(-0.6, axis1)) * Affine(Eigen::Scaling(0.01))},
      {"scale 10 (cm to mm), shift", Affine(Eigen::Translation3d(500., 500., -200.)) * Affine(Eigen::Scaling(10.))},
      {"half turn", Affine(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()))}};
  // Under the sanitizers the first motion (sweepCases): the others take the same code at the
  // same size, each a whole instrumented 90k-point run.
  for (const Motion& m : pcl_decoration_test::sweepCases(motions))
  {
    const std::vector<std::uint32_t> moved = pipelineLabels(transformed(*cloud, m.transform));
    const double changed = changedFraction(reference, moved);
    EXPECT_LE(changed, 0.005) << m.name << ": " << 100. * changed << " % of the labels changed";
    EXPECT_NEAR(evaluateLabels(truth, moved).ER, reference_er, 0.02) << m.name;
  }
}

TEST(Invariants, PointOrderDoesNotChangeTheLabelsMuch)
{
  // A permutation of the input is a relabelling of the indices: the labels follow the points.
  const pcl::PointCloud<pcl::PointXYZL> labelled = smallArm(30000, 12);
  const Cloud::Ptr cloud = xyz(labelled);
  std::vector<std::size_t> order(cloud->size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(3));
  Cloud::Ptr shuffled(new Cloud);
  for (const auto k : order)
    shuffled->push_back((*cloud)[k]);
  const auto a = pipelineLabels(cloud), b = pipelineLabels(shuffled);
  std::vector<std::uint32_t> back(a.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    back[order[k]] = b[k];
  EXPECT_LE(changedFraction(a, back), 0.005);
}
