/**
 * \file benchmarks/segmentation.cpp
 * \brief pcl_decoration_bench_segmentation: accuracy and time of the refined default
 *        (DecorationSegmentationPipeline, SegmentationMethod::Refined) beside the template method
 *        (SegmentationMethod::Template), default parameters, on the synthetic
 *        presets and on variations it was not tuned on (units, radii, bends, noise, seeds), with the
 *        labelling floor beside every error ratio; and, on the same clouds, what a PCL user would try
 *        instead: pcl::DifferenceOfNormalsEstimation thresholding + Euclidean clusters, and
 *        pcl::RegionGrowing (largest region = background), each the best of a small grid.
 *
 *   pcl_decoration_bench_segmentation [--quick] [--no-baselines] [--rule literal] [--extend]
 *                                     [--threshold T] [--level L] [--seed S] [--case NAME]
 *                                     [--min-cluster-size N] [--cluster-h F]
 *                                     [--axis-method centred|l1|pca] [--axis-working-points N] [--axis-samples N]
 *                                     [--no-body-filter]
 *
 * Columns: labelling floor; refined ER, IoU, parts found; template ER, IoU, parts found; true
 * parts; the refined method with the §3.4 SOR passes switched on (refined_modification) and the
 * height refinement's own labels before clustering, to decide whether SOR helps after it; the
 * per-stage time of the refined default.
 *
 * Targets: refined (issue 6) ER <= floor + 0.03 everywhere, ER <= 0.05 on arm, <= 0.1 % of the
 * points flagged on the plain tube, base surface + refinement <= 0.2 s on 90k points; template
 * (issue 5) ER <= 0.15 on arm, <= 0.35 on the other decorated presets, <= 0.2 % flagged on plain.
 * The fork preset (a Y, issue 21) is measured but outside the targets: the pipeline follows one
 * axis, so its row shows how far a forked limb is from being handled.
 */

// PCL's own classes first, before pcl_decoration/point_types.h defines PCL_NO_PRECOMPILE: the
// baselines then use the instantiations in PCL's libraries (their kd-tree set-up would otherwise
// need FLANN's LZ4 at link time).
#include "pcl_reference.h"

#include <pcl/common/time.h>

#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/synthetic_limb.h>

#include <boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
using pcl_decoration::SyntheticLimbParameters;

struct Case
{
  std::string name;
  SyntheticLimbParameters parameters;
};

/** \brief The presets, then variations of them (fresh seeds throughout). */
std::vector<Case>
cases(std::uint32_t seed, bool quick)
{
  std::vector<Case> list;
  for (const auto& name : SyntheticLimbParameters::presetNames())
  {
    auto p = SyntheticLimbParameters::preset(name);
    p.seed = seed;
    list.push_back({name, p});
  }
  if (quick)
    return list;
  const auto variation = [&](const std::string& preset, const std::string& what, auto change) {
    auto p = SyntheticLimbParameters::preset(preset);
    p.seed = seed + 100;
    change(p);
    list.push_back({preset + "/" + what, p});
  };
  variation("arm", "mm", [](SyntheticLimbParameters& p) { p.units = "mm"; });
  variation("arm", "m_r2cm", [](SyntheticLimbParameters& p) {
    p.units = "m";
    p.radius = 2.;
  });
  variation("arm", "bend1.0", [](SyntheticLimbParameters& p) { p.bend = 1.0; });
  variation("arm", "noise0.5%", [](SyntheticLimbParameters& p) { p.noise = 0.005; });
  variation("arm", "noise2%", [](SyntheticLimbParameters& p) { p.noise = 0.02; });
  variation("arm", "60k", [](SyntheticLimbParameters& p) { p.point_count = 60000; });
  variation("thin_bands", "mm_r6cm", [](SyntheticLimbParameters& p) {
    p.units = "mm";
    p.radius = 6.;
  });
  variation("beads", "bend0.8", [](SyntheticLimbParameters& p) { p.bend = 0.8; });
  variation("elliptic", "noise1.5%", [](SyntheticLimbParameters& p) { p.noise = 0.015; });
  variation("plain", "m_bend1.0", [](SyntheticLimbParameters& p) {
    p.units = "m";
    p.bend = 1.0;
  });
  variation("plain", "noise2%", [](SyntheticLimbParameters& p) { p.noise = 0.02; });
  variation("beads", "ellipse0.8", [](SyntheticLimbParameters& p) { p.ellipse_ratio = 0.8; });
  variation("elliptic", "45k", [](SyntheticLimbParameters& p) { p.point_count = 45000; });
  variation("arm", "overlap+density", [](SyntheticLimbParameters& p) {
    p.overlap_fraction = 0.3;
    p.density_variation = 0.5;
  });
  variation("thin_bands", "m_r2", [](SyntheticLimbParameters& p) {
    p.units = "m";
    p.radius = 2.;
  });
  variation("plain", "ellipse0.8_strays", [](SyntheticLimbParameters& p) {
    p.ellipse_ratio = 0.8;
    p.stray_fraction = 0.002;
  });
  return list;
}

std::vector<std::uint32_t>
groundTruth(const pcl::PointCloud<pcl::PointXYZL>& cloud)
{
  std::vector<std::uint32_t> labels;
  for (const auto& p : cloud)
    labels.push_back(p.label);
  return labels;
}

/** \brief Best ER of the DoN baseline over a small grid: DoN magnitude between normals at a small
 *  and a large scale above a threshold, then Euclidean clusters. */
pcl_decoration::SegmentationScore
donBaseline(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const std::vector<std::uint32_t>& truth, double h,
            double R, std::string& best)
{
  const auto tree = pcl_reference::kdTree(cloud);
  pcl_decoration::SegmentationScore best_score;
  best_score.U_N = best_score.O_N = std::numeric_limits<std::size_t>::max() / 2;
  const auto normals_large = pcl_reference::normalsAt<pcl::PointNormal>(cloud, tree, 0.3 * R);
  for (const double small : {3., 6.})
  {
    const auto normals_small = pcl_reference::normalsAt<pcl::PointNormal>(cloud, tree, small * h);
    for (const double threshold : {0.05, 0.1, 0.15, 0.2, 0.3})
    {
      const pcl::Indices flagged =
          pcl_reference::differenceOfNormalsAbove(cloud, normals_small, normals_large, threshold);
      const auto parts = pcl_reference::euclideanClusters(cloud, flagged, 3. * h, 20);
      const auto score = pcl_decoration::evaluateLabels(truth, pcl_decoration::partLabels(parts, cloud->size()));
      // U_N + O_N orders like ER and still works on a plain tube (N = 0).
      if (score.U_N + score.O_N < best_score.U_N + best_score.O_N)
      {
        best_score = score;
        char text[64];
        std::snprintf(text, sizeof(text), "small %.0fh, t %.2f", small, threshold);
        best = text;
      }
    }
  }
  return best_score;
}

/** \brief Best ER of pcl::RegionGrowing over a small grid: the largest region is the background,
 *  every other region (and every unassigned point) decoration. */
pcl_decoration::SegmentationScore
regionGrowingBaseline(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const std::vector<std::uint32_t>& truth,
                      double h, std::string& best)
{
  const auto tree = pcl_reference::kdTree(cloud);
  const auto normals = pcl_reference::normalsAt<pcl::Normal>(cloud, tree, 4. * h);
  pcl_decoration::SegmentationScore best_score;
  best_score.U_N = best_score.O_N = std::numeric_limits<std::size_t>::max() / 2;
  for (const double angle : {5., 10., 20., 30.})
    for (const double curvature : {0.05, 0.2})
    {
      const auto score = pcl_decoration::evaluateLabels(
          truth, pcl_reference::regionGrowingLabels(cloud, tree, normals, angle, curvature));
      if (score.U_N + score.O_N < best_score.U_N + best_score.O_N)
      {
        best_score = score;
        char text[64];
        std::snprintf(text, sizeof(text), "angle %.0f deg, curv %.2f", angle, curvature);
        best = text;
      }
    }
  return best_score;
}
}  // namespace

int
main(int argc, char** argv)
{
  bool quick = false, baselines = true, true_axis = false, diagnose = false;
  double radius_h = 0., cluster_h = 0.;
  std::uint32_t seed = 7;
  std::string only;  // --case: run only the cases whose name contains this
  pcl_decoration::DecorationSegmentationParameters parameters;
  for (int a = 1; a < argc; ++a)
  {
    const std::string arg = argv[a];
    const bool has_value = a + 1 < argc;
    if (arg == "--quick")
      quick = true;
    else if (arg == "--no-baselines")
      baselines = false;
    else if (arg == "--true-axis")
      true_axis = true;
    else if (arg == "--extend")
      parameters.segmentation.extend_to_minimum = true;
    else if (arg == "--rule" && has_value)
      parameters.segmentation.rule = std::string(argv[++a]) == "literal" ? pcl_decoration::CandidateRule::EveryAreaEdge
                                                                         : pcl_decoration::CandidateRule::FootAndTop;
    else if (arg == "--threshold" && has_value)
      parameters.segmentation.threshold = std::stod(argv[++a]);
    else if (arg == "--level" && has_value)
      parameters.segmentation.level = std::stod(argv[++a]);
    else if (arg == "--seed" && has_value)
      seed = static_cast<std::uint32_t>(std::stoul(argv[++a]));
    else if (arg == "--sigmas" && has_value)
      parameters.segmentation.level_sigmas = std::stod(argv[++a]);
    else if (arg == "--min-step" && has_value)
      parameters.segmentation.min_step = std::stod(argv[++a]);
    else if (arg == "--radius-h" && has_value)
      radius_h = std::stod(argv[++a]);
    else if (arg == "--no-rings")
      parameters.segmentation.use_rings = false;
    else if (arg == "--no-strips")
      parameters.segmentation.use_strips = false;
    else if (arg == "--part-fraction" && has_value)
      parameters.part_height_fraction = std::stod(argv[++a]);
    else if (arg == "--diagnose")
      diagnose = true;
    else if (arg == "--no-modification")
      parameters.modification = false;
    else if (arg == "--no-body-filter")
      parameters.refinement.body_filter = false;
    else if (arg == "--min-cluster-size" && has_value)
      parameters.min_cluster_size = std::stoi(argv[++a]);
    else if (arg == "--cluster-h" && has_value)
      cluster_h = std::stod(argv[++a]);
    else if (arg == "--case" && has_value)
      only = argv[++a];
    else if (arg == "--axis-working-points" && has_value)
      parameters.axis.working_point_count = std::stoi(argv[++a]);
    else if (arg == "--axis-samples" && has_value)
      parameters.axis.sample_count = std::stoi(argv[++a]);
    else if (arg == "--axis-method" && has_value)
    {
      const std::string method = argv[++a];
      if (method != "centred" && method != "l1" && method != "pca")
      {
        std::fprintf(stderr, "--axis-method must be centred, l1 or pca\n");
        return 2;
      }
      parameters.axis.method = method == "l1"    ? pcl_decoration::MedialAxisMethod::L1Skeleton
                               : method == "pca" ? pcl_decoration::MedialAxisMethod::PcaCentred
                                                 : pcl_decoration::MedialAxisMethod::Centred;
    }
    else
    {
      std::fprintf(stderr, "unknown option %s\n", arg.c_str());
      return 2;
    }
  }

  std::printf("%-26s %7s %6s | %6s %6s %5s | %6s %6s %5s | %4s | %8s %8s | %6s %6s | %-26s | %-26s\n", "case", "points",
              "floor", "refER", "refIoU", "parts", "tplER", "tplIoU", "parts", "true", "ref+SOR", "heightER", "ref s",
              "tpl s", "DoN+clusters ER (IoU)", "RegionGrowing ER (IoU)");
  bool template_met = true, refined_met = true;
  double worst_excess = -1., refined_stages = 0.;
  std::size_t arm_points = 0;
  for (const Case& c : cases(seed, quick))
  {
    if (c.name.find(only) == std::string::npos)
      continue;
    const pcl_decoration::SyntheticLimb limb(c.parameters);
    pcl::PointCloud<pcl::PointXYZL> labelled;
    limb.generate(labelled);
    const double floor = limb.labellingFloor(labelled);
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::copyPointCloud(labelled, *cloud);
    const auto truth = groundTruth(labelled);

    pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
    pipeline.setInputCloud(cloud);
    auto case_parameters = parameters;
    if (radius_h > 0.)
    {
      // An explicit graph radius of radius_h point spacings (the default is 12).
      case_parameters.point_spacing = pcl_decoration::estimatePointSpacing<pcl::PointXYZ>(
          cloud, pcl::Indices(boost::counting_iterator<int>(0), boost::counting_iterator<int>(int(cloud->size()))));
      case_parameters.graph_radius = radius_h * case_parameters.point_spacing;
    }
    if (cluster_h > 0.)  // an explicit clustering distance of cluster_h point spacings (the default is 3)
      case_parameters.cluster_tolerance =
          cluster_h *
          pcl_decoration::estimatePointSpacing<pcl::PointXYZ>(
              cloud, pcl::Indices(boost::counting_iterator<int>(0), boost::counting_iterator<int>(int(cloud->size()))));
    if (true_axis)
    {
      pcl::PointCloud<pcl_decoration::AxisPoint>::Ptr axis(new pcl::PointCloud<pcl_decoration::AxisPoint>);
      limb.centreline(*axis);
      pipeline.setAxis(axis);
    }
    // One run per variant; the refined default last, so that the pipeline keeps its results.
    const auto run = [&](pcl_decoration::SegmentationMethod method, bool sor, std::vector<pcl::PointIndices>& parts) {
      auto q = case_parameters;
      q.method = method;
      q.refined_modification = sor;
      pipeline.setParameters(q);
      pipeline.segment(parts);
      return pcl_decoration::evaluateLabels(truth, pcl_decoration::partLabels(parts, cloud->size()));
    };
    std::vector<pcl::PointIndices> template_parts, sor_parts, parts;
    const auto template_score = run(pcl_decoration::SegmentationMethod::Template, false, template_parts);
    const auto template_timings = pipeline.getTimings();
    const auto sor_score = run(pcl_decoration::SegmentationMethod::Refined, true, sor_parts);
    const auto score = run(pcl_decoration::SegmentationMethod::Refined, false, parts);
    std::vector<std::uint32_t> height_labels(cloud->size(), 0);
    for (const auto i : pipeline.getRefinedDecoration())
      height_labels[i] = 1;
    const auto height_score = pcl_decoration::evaluateLabels(truth, height_labels);
    const auto& t = pipeline.getTimings();
    const bool plain = limb.partCount() == 0;
    const auto flagged = [&](const std::vector<pcl::PointIndices>& found) {
      std::size_t count = 0;
      for (const auto& part : found)
        count += part.indices.size();
      return 100. * count / cloud->size();
    };
    const bool preset = c.name.find('/') == std::string::npos;
    const bool targeted = c.name.rfind("fork", 0) != 0;
    if (!targeted)
      ;  // measured only
    else if (plain)
    {
      template_met = template_met && (c.name != "plain" || flagged(template_parts) <= 0.2);
      refined_met = refined_met && flagged(parts) <= 0.1;
    }
    else
    {
      if (c.name == "arm")
        template_met = template_met && template_score.ER <= 0.15;
      else if (preset)
        template_met = template_met && template_score.ER <= 0.35;
      refined_met = refined_met && score.ER <= floor + 0.03 && (c.name != "arm" || score.ER <= 0.05);
      worst_excess = std::max(worst_excess, score.ER - floor);
    }
    if (c.name == "arm")
    {
      refined_stages = t.base_surface + t.refinement;
      arm_points = cloud->size();
    }

    std::string don_text = "-", rg_text = "-";
    if (baselines)
    {
      const double h = pipeline.getPointSpacing();
      const double R = pipeline.getAxis().empty() ? 10. * h : pipeline.getAxis()[pipeline.getAxis().size() / 2].radius;
      std::string don_best, rg_best;
      const auto don = donBaseline(cloud, truth, h, R, don_best);
      const auto rg = regionGrowingBaseline(cloud, truth, h, rg_best);
      char text[128];
      const auto describe = [&](const pcl_decoration::SegmentationScore& score, const std::string& best) {
        if (plain)
          std::snprintf(text, sizeof(text), "flagged %.3f %% %s", 100. * score.O_N / cloud->size(), best.c_str());
        else
          std::snprintf(text, sizeof(text), "%6.3f (%.3f) %s", score.ER, score.IoU, best.c_str());
        return std::string(text);
      };
      don_text = describe(don, don_best);
      rg_text = describe(rg, rg_best);
    }
    if (plain)
      std::printf(
          "%-26s %7zu %6s | %12.3f%% %5zu | %12.3f%% %5zu | %4zu | %7.3f%% %7.3f%% | %6.2f %6.2f | %-26s | %-26s\n",
          c.name.c_str(), cloud->size(), "-", flagged(parts), parts.size(), flagged(template_parts),
          template_parts.size(), limb.partCount(), flagged(sor_parts), 100. * height_score.O_N / cloud->size(), t.total,
          template_timings.total, don_text.c_str(), rg_text.c_str());
    else
      std::printf(
          "%-26s %7zu %6.3f | %6.3f %6.3f %5zu | %6.3f %6.3f %5zu | %4zu | %8.3f %8.3f | %6.2f %6.2f | %-26s | %-26s\n",
          c.name.c_str(), cloud->size(), floor, score.ER, score.IoU, parts.size(), template_score.ER,
          template_score.IoU, template_parts.size(), limb.partCount(), sor_score.ER, height_score.ER, t.total,
          template_timings.total, don_text.c_str(), rg_text.c_str());
    std::printf(
        "    refined U_N/N %.3f O_N/N %.3f | stages: axis %.3f, classification %.3f, graph %.3f, template %.3f, "
        "base surface %.3f, refinement %.3f, SOR %.3f, clusters %.3f s\n",
        score.undetected_ratio, score.overdetected_ratio, t.axis, t.classification, t.graph, t.segmentation,
        t.base_surface, t.refinement, t.modification, t.clustering);
    if (diagnose)
    {
      const auto& tds = pipeline.getTemplateSegmentation();
      for (int group = 0; group < 2; ++group)
      {
        const auto& graphs = group == 0 ? tds.getRingGraphs() : tds.getStripGraphs();
        std::vector<float> magnitudes;
        std::size_t candidates = 0, accepted = 0, regions = 0, starts = 0;
        for (std::size_t k = 0; k < graphs.size(); ++k)
        {
          for (const float a : graphs[k].alpha)
            if (std::isfinite(a))
              magnitudes.push_back(std::abs(a));
          const auto& cs = group == 0 ? tds.getRingCandidates(k) : tds.getStripCandidates(k);
          candidates += cs.size();
          for (const auto& candidate : cs)
          {
            accepted += candidate.mu > tds.getParameters().threshold;
            starts += candidate.start;
          }
          regions += (group == 0 ? tds.getRingRegions(k) : tds.getStripRegions(k)).size();
        }
        std::sort(magnitudes.begin(), magnitudes.end());
        const auto q = [&](double f) {
          return magnitudes.empty() ? 0.f : magnitudes[std::size_t(f * (magnitudes.size() - 1))];
        };
        std::printf("    %s: |alpha| p50 %.3f p90 %.3f p99 %.3f p99.9 %.3f; candidates %zu (starts %zu) accepted %zu "
                    "regions %zu\n",
                    group == 0 ? "rings " : "strips", q(0.5), q(0.9), q(0.99), q(0.999), candidates, starts, accepted,
                    regions);
      }
      for (std::size_t j = 0; j < tds.getStripCount() && j < 48; j += 6)
      {
        std::printf("    strip %zu:", j);
        for (const auto& c : tds.getStripCandidates(j))
          std::printf(" %s%.2f(mu %.2f st %.2f)", c.start ? "S" : "E", c.l / limb.meanRadius(), c.mu,
                      c.step / limb.meanRadius());
        std::printf("\n");
      }
      const auto tscore = pcl_decoration::evaluateLabels(truth, [&] {
        std::vector<std::uint32_t> l(cloud->size(), 0);
        for (auto i : pipeline.getTemplateDecoration())
          l[i] = 1;
        return l;
      }());
      std::printf("    template only: ER %.3f U %.3f O %.3f; h %.4g r %.4g levels %.3f %.3f\n", tscore.ER,
                  tscore.undetected_ratio, tscore.overdetected_ratio, tds.getScale().spacing, tds.getScale().radius,
                  tds.getScale().ring_level, tds.getScale().strip_level);
    }
    std::fflush(stdout);
  }
  std::printf("refined targets (ER <= floor + 0.03 everywhere, <= 0.05 on arm, plain <= 0.1 %% flagged): %s; "
              "worst ER - floor %.3f\n",
              refined_met ? "met" : "MISSED", worst_excess);
  std::printf("refined base surface + refinement on arm (%zu points): %.3f s (target <= 0.2 s)\n", arm_points,
              refined_stages);
  std::printf("template targets (arm ER <= 0.15, other presets ER <= 0.35, plain <= 0.2 %% flagged): %s\n",
              template_met ? "met" : "MISSED");
  return 0;
}
