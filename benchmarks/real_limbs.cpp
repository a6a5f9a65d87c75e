/**
 * \file benchmarks/real_limbs.cpp
 * \brief pcl_decoration_bench_real_limbs: the default pipeline on real bare limbs (elbows, wrists,
 *        feet, cut ends), plain and with known decorations grafted on (LimbGraft).
 *
 *   pcl_decoration_bench_real_limbs [--data DIR] [--points N] [--seed S] [--skeleton-samples LIST]
 *
 * For every .ply mesh in DIR (default: the shared bare limbs beside the source tree, compiled in),
 * in name order:
 * - plain: the bare limb sampled by area (N points, default 100000, noise 0.005 R), every label 0:
 *   the share of its points the pipeline flags as decoration (all of them false) and its parts;
 * - graft: LimbGraftParameters::standard () on the same limb (two bands, a helical cord, a ring of
 *   beads, at least 1 R from the ends): ER = (U_N + O_N) / N, the labelling floor, ER - floor, the
 *   true parts, the parts the pipeline returns and the true parts found (at least half of their
 *   points labelled decoration, pcl_decoration::foundParts).
 * The pipeline is DecorationSegmentationPipeline<pcl::PointXYZL> with its default parameters, as
 * pcl_decoration_segment runs it. --skeleton-samples 360,380,400,420,440 runs every case once per
 * count of the L1 skeleton's samples (MedialAxisParameters::sample_count): settings that mean the
 * same and move the centred axis by hundredths of R at most, so that the spread of the rows is
 * the method's own sensitivity to a small change of the axis (docs/design.md §6.5 (11)). A stage that fails is printed in its row; the other rows go on.
 * One table line per case, then a summary line over the meshes.
 */

#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/limb_graft.h>

#include <pcl/common/time.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef PCL_DECORATION_REAL_PLAIN_DIR
#define PCL_DECORATION_REAL_PLAIN_DIR "../shared/data/real/plain"
#endif

namespace
{
/** \brief What the pipeline made of one cloud. */
struct Run
{
  std::vector<std::uint32_t> labels;
  double seconds = 0.;
  std::string error;  ///< the pipeline's error message, empty when it ran
};

Run
segment(const pcl::PointCloud<pcl::PointXYZL>::ConstPtr& cloud, int skeleton_samples)
{
  Run run;
  pcl::StopWatch watch;
  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZL> pipeline;
  if (skeleton_samples > 0)
  {
    auto parameters = pipeline.getParameters();
    parameters.axis.sample_count = skeleton_samples;
    pipeline.setParameters(parameters);
  }
  pipeline.setInputCloud(cloud);
  std::vector<pcl::PointIndices> parts;
  try
  {
    pipeline.segment(parts);
    run.error = pipeline.getErrorMessage();
  }
  catch (const std::exception& e)
  {
    run.error = e.what();
  }
  run.seconds = watch.getTimeSeconds();
  if (run.error.empty())
    run.labels = pcl_decoration::partLabels(parts, cloud->size());
  return run;
}

/** \brief Figures summed over the meshes for the summary line. */
struct Summary
{
  int meshes = 0, plain_runs = 0, graft_runs = 0, errors = 0;
  double flagged = 0., er = 0., floor = 0.;
  double worst_flagged = 0., worst_er_over_floor = 0.;
  std::size_t true_parts = 0, found = 0;
};

void
printUsage(const char* program)
{
  std::printf("Usage: %s [--data DIR] [--points N] [--seed S] [--skeleton-samples LIST]\n"
              "The default pipeline on every bare limb mesh (.ply) in DIR (default %s), plain and grafted;\n"
              "with LIST (comma-separated counts, 10 to 100000) once per L1 skeleton sample count.\n",
              program, PCL_DECORATION_REAL_PLAIN_DIR);
}

/** \brief The plain and the grafted case of one mesh: two table lines. */
void
benchMesh(const std::filesystem::path& path, std::size_t points, std::uint32_t seed, int skeleton_samples,
          Summary& summary)
{
  const std::string name =
      path.stem().string() + (skeleton_samples > 0 ? " @" + std::to_string(skeleton_samples) : std::string());
  pcl::PolygonMesh mesh;
  std::string error;
  if (!pcl_decoration::loadInputMesh(path.string(), mesh, error))
  {
    std::printf("%-22s %-6s error: %s\n", name.c_str(), "-", error.c_str());
    ++summary.errors;
    return;
  }
  for (const bool grafted : {false, true})
  {
    const char* kind = grafted ? "graft" : "plain";
    pcl_decoration::LimbGraftParameters parameters =
        grafted ? pcl_decoration::LimbGraftParameters::standard() : pcl_decoration::LimbGraftParameters::plain();
    parameters.point_count = points;
    parameters.seed = seed;
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZL>>();
    double floor = 0.;
    std::size_t true_parts = 0;
    try
    {
      const pcl_decoration::LimbGraft graft(mesh, parameters);
      graft.generate(*cloud);
      floor = grafted ? graft.labellingFloor(*cloud) : 0.;
      true_parts = graft.partCount();
    }
    catch (const std::exception& e)
    {
      std::printf("%-22s %-6s error: %s\n", name.c_str(), kind, e.what());
      ++summary.errors;
      continue;
    }
    const Run run = segment(cloud, skeleton_samples);
    if (!run.error.empty())
    {
      std::printf("%-22s %-6s %8zu  pipeline error: %s\n", name.c_str(), kind, cloud->size(), run.error.c_str());
      ++summary.errors;
      continue;
    }
    std::vector<std::uint32_t> truth(cloud->size());
    for (std::size_t i = 0; i < cloud->size(); ++i)
      truth[i] = (*cloud)[i].label;
    const pcl_decoration::SegmentationScore score = pcl_decoration::evaluateLabels(truth, run.labels);
    const double flagged =
        100. * static_cast<double>(score.O_N + score.N - score.U_N) / static_cast<double>(cloud->size());
    if (!grafted)
    {
      std::printf("%-22s %-6s %8zu %8.2f %7s %7s %8s %5s %6zu %6s %7.2f\n", name.c_str(), kind, cloud->size(), flagged,
                  "-", "-", "-", "0", score.predicted_parts, "-", run.seconds);
      summary.flagged += flagged;
      summary.worst_flagged = std::max(summary.worst_flagged, flagged);
      ++summary.plain_runs;
      continue;
    }
    const std::size_t found = pcl_decoration::foundParts(truth, run.labels);
    std::printf("%-22s %-6s %8zu %8.2f %7.4f %7.4f %+8.4f %5zu %6zu %6zu %7.2f\n", name.c_str(), kind, cloud->size(),
                flagged, score.ER, floor, score.ER - floor, true_parts, score.predicted_parts, found, run.seconds);
    summary.er += score.ER;
    summary.floor += floor;
    summary.worst_er_over_floor = std::max(summary.worst_er_over_floor, score.ER - floor);
    summary.true_parts += true_parts;
    summary.found += found;
    ++summary.graft_runs;
  }
}
}  // namespace

int
main(int argc, char** argv)
{
  std::string data = PCL_DECORATION_REAL_PLAIN_DIR;
  std::size_t points = 100000;
  std::uint32_t seed = 1;
  std::vector<int> skeleton_samples{0};  // 0: the default
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h")
    {
      printUsage(argv[0]);
      return 0;
    }
    if (arg == "--skeleton-samples" && i + 1 < argc)
    {
      skeleton_samples.clear();
      const std::string list = argv[++i];
      for (std::size_t from = 0; from <= list.size();)
      {
        const std::size_t comma = std::min(list.find(',', from), list.size());
        const std::string item = list.substr(from, comma - from);
        char* end = nullptr;
        const long count = std::strtol(item.c_str(), &end, 10);
        if (item.empty() || *end != '\0' || count < 10 || count > 100000)
        {
          std::fprintf(stderr, "--skeleton-samples needs counts from 10 to 100000, not '%s'\n", item.c_str());
          return 1;
        }
        skeleton_samples.push_back(static_cast<int>(count));
        from = comma + 1;
      }
      continue;
    }
    if ((arg == "--data" || arg == "--points" || arg == "--seed") && i + 1 < argc)
    {
      const std::string value = argv[++i];
      if (arg == "--data")
        data = value;
      else
      {
        char* end = nullptr;
        const unsigned long long number = std::strtoull(value.c_str(), &end, 10);
        if (value.empty() || *end != '\0' || number < (arg == "--points" ? 1ull : 0ull) || number > 4294967295ull)
        {
          std::fprintf(stderr, "%s needs a whole number, not '%s'\n", arg.c_str(), value.c_str());
          return 1;
        }
        if (arg == "--points")
          points = number;
        else
          seed = static_cast<std::uint32_t>(number);
      }
      continue;
    }
    std::fprintf(stderr, "unknown or incomplete option %s (see --help)\n", arg.c_str());
    return 1;
  }

  std::vector<std::filesystem::path> meshes;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(data, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".ply")
      meshes.push_back(entry.path());
  if (ec || meshes.empty())
  {
    std::fprintf(stderr, "no bare limb meshes (.ply) in %s%s\n", data.c_str(), ec ? (": " + ec.message()).c_str() : "");
    return 1;
  }
  std::sort(meshes.begin(), meshes.end());

  // The stages' own PCL_ERROR lines would break the table: each failure is printed in its row.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  std::printf("bare limbs in %s, %zu points, noise 0.005 R, seed %u, default pipeline\n", data.c_str(), points, seed);
  std::printf("%-22s %-6s %8s %8s %7s %7s %8s %5s %6s %6s %7s\n", "mesh", "case", "points", "flag%", "ER", "floor",
              "ER-floor", "true", "parts", "found", "seg s");
  Summary summary;
  pcl::StopWatch watch;
  for (const std::filesystem::path& mesh : meshes)
  {
    ++summary.meshes;
    for (const int samples : skeleton_samples)
      benchMesh(mesh, points, seed, samples, summary);
  }

  const auto mean = [](double sum, int count) { return count > 0 ? sum / count : 0.; };
  std::printf("summary: %d meshes; plain: %.2f %% flagged on average (worst %.2f %%); graft: mean ER %.4f, floor "
              "%.4f, ER - floor %+.4f (worst %+.4f), %zu of %zu true parts found; %d errors; %.1f s\n",
              summary.meshes, mean(summary.flagged, summary.plain_runs), summary.worst_flagged,
              mean(summary.er, summary.graft_runs), mean(summary.floor, summary.graft_runs),
              mean(summary.er - summary.floor, summary.graft_runs), summary.worst_er_over_floor, summary.found,
              summary.true_parts, summary.errors, watch.getTimeSeconds());
  return 0;
}
