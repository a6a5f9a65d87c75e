/**
 * \file benchmarks/pipeline.cpp
 * \brief pcl_decoration_bench_pipeline: time and peak memory of the whole default pipeline
 *        (DecorationSegmentationPipeline, SegmentationMethod::Refined: axis, profiles, graphs,
 *        template segmentation, base surface, height refinement, SOR, clustering), then the hole
 *        filling of the removed decoration (BaseSurfaceHoleFilling) and the closed solid of every
 *        part (DecorationSolid: its points and watertight mesh), on generator
 *        clouds ("arm" preset) of 90k, 1M and 10M points, per stage, median of repeated runs;
 *        and, in the same run, pcl::DifferenceOfNormalsEstimation (+ Euclidean clusters) and
 *        pcl::RegionGrowing on the 90k cloud as the reference, with our total as a ratio to each.
 *
 *   pcl_decoration_bench_pipeline [--sizes N,N,...] [--repeat R] [--no-reference]
 *   pcl_decoration_bench_pipeline --chunked N [--chunk-points P] [--length L] [--compare]
 *
 * --chunked: ChunkedDecorationSegmentation (runs of at most P points, default 8M) on the arm
 * preset made L radii long (default 24: three arms end to end, the decorations where the preset
 * puts them along it), N points: time, peak memory, slabs, ER and parts; with --compare also the
 * one-piece pipeline on the same cloud afterwards (the peak printed is the chunked run's) and the
 * share of the labels that differ.
 *
 * Each size runs in a child process of its own (this program with --child N R), so that its peak
 * resident memory (VmHWM, generation of the cloud included) is its own. --repeat R: runs per size
 * (default 5 up to 1M points, 1 beyond).
 *
 * Targets (Release, 2 cores): 90k <= 0.5 s, 1M <= 5 s, 10M <= 60 s within 6 GB peak memory, and
 * the 1M/90k time ratio <= 13.
 */

#include "pcl_reference.h"
#include "part_solids.h"

#include <pcl_decoration/base_surface_hole_filling.h>
#include <pcl_decoration/chunked_decoration_segmentation.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/synthetic_limb.h>

#include <pcl/common/time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace
{
/** \brief The stages in the order printed; "total" is the sum of the pipeline's total, the filling
 *  and the solids. */
const std::vector<std::string> stage_names = {"axis",         "classification", "graph", "template",
                                              "base_surface", "refinement",     "sor",   "clusters",
                                              "filling",      "solids",         "total"};

double
median(std::vector<double> values)
{
  if (values.empty())
    return 0.;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

/** \brief Peak resident memory of this process so far, in MB (VmHWM). */
double
peakMemoryMB()
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0)
      return std::atof(line.c_str() + 6) / 1024.;
  return 0.;
}

pcl::PointCloud<pcl::PointXYZL>::Ptr
generate(std::size_t points, double& seconds, double length = 0.)
{
  pcl_decoration::SyntheticLimbParameters parameters = pcl_decoration::SyntheticLimbParameters::preset("arm");
  parameters.point_count = points;
  if (length > 0.)
    parameters.length = length;
  parameters.seed = 7;
  pcl::StopWatch watch;
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZL>);
  pcl_decoration::SyntheticLimb(parameters).generate(*cloud);
  seconds = watch.getTimeSeconds();
  return cloud;
}

/** \brief A generated arm as the pipeline sees it: its points, whether each is decoration, the
 *  generation's seconds. */
struct Generated
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  std::vector<std::uint32_t> truth;
  double seconds = 0.;
};

/** \brief The arm of generate() without its labelled copy (freed before any run). */
Generated
generateUnlabelled(std::size_t points, double length = 0.)
{
  Generated g;
  const auto labelled = generate(points, g.seconds, length);
  pcl::copyPointCloud(*labelled, *g.cloud);
  g.truth.resize(labelled->size());
  for (std::size_t i = 0; i < g.truth.size(); ++i)
    g.truth[i] = (*labelled)[i].label != 0;
  return g;
}

/** \brief One size: \a repeat runs of the pipeline; prints "key value" lines for the parent. */
int
child(std::size_t points, int repeat)
{
  const Generated g = generateUnlabelled(points);
  const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud = g.cloud;
  const std::vector<std::uint32_t>& truth = g.truth;
  const double generation = g.seconds;
  std::map<std::string, std::vector<double>> runs;
  std::vector<pcl::PointIndices> parts;
  for (int r = 0; r < repeat; ++r)
  {
    pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
    pipeline.setInputCloud(cloud);
    pipeline.segment(parts);
    if (!pipeline.getErrorMessage().empty())
    {
      std::fprintf(stderr, "pipeline failed: %s\n", pipeline.getErrorMessage().c_str());
      return 1;
    }
    // The completed background: generated points where the parts were removed.
    pcl::StopWatch watch;
    pcl::PointCloud<pcl::PointNormal> generated;
    pipeline.fillHoles(generated);
    const double fill_seconds = watch.getTimeSeconds();
    if (!pipeline.getErrorMessage().empty())
    {
      std::fprintf(stderr, "hole filling failed: %s\n", pipeline.getErrorMessage().c_str());
      return 1;
    }
    // The closed solid of every part (its points with normals and its watertight mesh).
    watch.reset();
    const std::string solid_error = bench::buildPartSolids(pipeline);
    const double solid_seconds = watch.getTimeSeconds();
    if (!solid_error.empty())
    {
      std::fprintf(stderr, "solid failed: %s\n", solid_error.c_str());
      return 1;
    }
    const auto& t = pipeline.getTimings();
    const double values[] = {t.axis,
                             t.classification,
                             t.graph,
                             t.segmentation,
                             t.base_surface,
                             t.refinement,
                             t.modification,
                             t.clustering,
                             fill_seconds,
                             solid_seconds,
                             t.total + fill_seconds + solid_seconds};
    for (std::size_t s = 0; s < stage_names.size(); ++s)
      runs[stage_names[s]].push_back(values[s]);
  }
  const auto score = pcl_decoration::evaluateLabels(truth, pcl_decoration::partLabels(parts, cloud->size()));
  std::printf("points %zu\nrepeat %d\ngeneration %.4f\n", cloud->size(), repeat, generation);
  for (const auto& name : stage_names)
    std::printf("%s %.4f\n", name.c_str(), median(runs[name]));
  std::printf("er %.4f\nparts %zu\npeak_mb %.0f\n", score.ER, parts.size(), peakMemoryMB());
  return 0;
}

/** \brief The chunked run on \a points points of an arm \a length radii long, in runs of at most
 *  \a chunk_points; with \a compare the one-piece run after it. Prints "key value" lines. */
int
chunkedChild(std::size_t points, std::size_t chunk_points, double length, bool compare)
{
  const Generated g = generateUnlabelled(points, length);
  const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud = g.cloud;
  const std::vector<std::uint32_t>& truth = g.truth;
  const double generation = g.seconds;
  pcl_decoration::ChunkedDecorationSegmentation<pcl::PointXYZ> chunked;
  chunked.setInputCloud(cloud);
  pcl_decoration::ChunkParameters chunking;
  chunking.max_chunk_points = chunk_points;
  chunked.setParameters(chunking);
  std::vector<pcl::PointIndices> parts;
  pcl::StopWatch watch;
  chunked.segment(parts);
  const double seconds = watch.getTimeSeconds();
  if (!chunked.getErrorMessage().empty())
  {
    std::fprintf(stderr, "chunked run failed: %s\n", chunked.getErrorMessage().c_str());
    return 1;
  }
  std::size_t run_points = 0;
  for (const auto& c : chunked.getChunks())
    run_points += c.run_points;
  const auto labels = pcl_decoration::partLabels(parts, cloud->size());
  std::printf("points %zu\ngeneration %.4f\ntotal %.4f\nslabs %zu\nrun_points %zu\nradius %.4f\ner %.4f\nparts %zu\n"
              "peak_mb %.0f\n",
              cloud->size(), generation, seconds, chunked.getChunks().size(), run_points, chunked.getRadius(),
              pcl_decoration::evaluateLabels(truth, labels).ER, parts.size(), peakMemoryMB());
  if (!compare)
    return 0;
  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(cloud);
  watch.reset();
  pipeline.segment(parts);
  const double one_seconds = watch.getTimeSeconds();
  const auto one = pcl_decoration::partLabels(parts, cloud->size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < one.size(); ++i)
    differ += (one[i] != 0) != (labels[i] != 0);
  std::printf("one_total %.4f\none_er %.4f\none_parts %zu\ndiffer %.6f\none_peak_mb %.0f\n", one_seconds,
              pcl_decoration::evaluateLabels(truth, one).ER, parts.size(),
              static_cast<double>(differ) / static_cast<double>(one.size()), peakMemoryMB());
  return 0;
}

/** \brief Runs one size in a child process and reads its "key value" lines. */
std::map<std::string, double>
runChild(const std::string& command)
{
  std::map<std::string, double> values;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe)
    return values;
  char key[64];
  double value;
  while (std::fscanf(pipe, "%63s %lf", key, &value) == 2)
    values[key] = value;
  if (pclose(pipe) != 0)
    values.clear();
  return values;
}

/** \brief Median seconds of \a repeat runs of \a job. */
template <typename Job>
double
timed(int repeat, Job job)
{
  std::vector<double> seconds;
  for (int r = 0; r < repeat; ++r)
  {
    pcl::StopWatch watch;
    job();
    seconds.push_back(watch.getTimeSeconds());
  }
  return median(seconds);
}

/** \brief The reference methods on the same 90k cloud: median seconds of DoN (normals at two
 *  scales, DoN, threshold, Euclidean clusters) and of RegionGrowing (normals, regions), at the
 *  parameters that scored best in pcl_decoration_bench_segmentation. */
std::pair<double, double>
referenceSeconds(std::size_t points, int repeat)
{
  double generation = 0.;
  const auto labelled = generate(points, generation);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(*labelled, *cloud);
  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;  // for h and R only
  pipeline.setInputCloud(cloud);
  std::vector<pcl::PointIndices> parts;
  pipeline.segment(parts);
  const double h = pipeline.getPointSpacing();
  const double R = pipeline.getBaseSurface() ? pipeline.getBaseSurface()->getRadius() : 10. * h;
  const double don = timed(repeat, [&] {
    const auto tree = pcl_reference::kdTree(cloud);
    const auto small = pcl_reference::normalsAt<pcl::PointNormal>(cloud, tree, 3. * h);
    const auto large = pcl_reference::normalsAt<pcl::PointNormal>(cloud, tree, 0.3 * R);
    pcl_reference::euclideanClusters(cloud, pcl_reference::differenceOfNormalsAbove(cloud, small, large, 0.1), 3. * h,
                                     20);
  });
  const double region_growing = timed(repeat, [&] {
    const auto tree = pcl_reference::kdTree(cloud);
    pcl_reference::regionGrowingLabels(cloud, tree, pcl_reference::normalsAt<pcl::Normal>(cloud, tree, 4. * h), 10.,
                                       0.05);
  });
  return {don, region_growing};
}

std::vector<std::size_t>
parseSizes(const std::string& text)
{
  std::vector<std::size_t> sizes;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ','))
    sizes.push_back(static_cast<std::size_t>(std::stod(item)));
  return sizes;
}
}  // namespace

int
main(int argc, char** argv)
{
  std::vector<std::size_t> sizes = {90000, 1000000, 10000000};
  int repeat = 0;
  bool reference = true, compare = false;
  std::size_t chunked = 0, chunk_points = pcl_decoration::ChunkParameters().max_chunk_points;
  double length = 24.;
  for (int a = 1; a < argc; ++a)
  {
    const std::string arg = argv[a];
    if (arg == "--child" && a + 2 < argc)
      return child(static_cast<std::size_t>(std::stod(argv[a + 1])), std::max(1, std::atoi(argv[a + 2])));
    if (arg == "--chunked-child" && a + 4 < argc)
      return chunkedChild(static_cast<std::size_t>(std::stod(argv[a + 1])),
                          static_cast<std::size_t>(std::stod(argv[a + 2])), std::atof(argv[a + 3]),
                          std::atoi(argv[a + 4]) != 0);
    if (arg == "--chunked" && a + 1 < argc)
      chunked = static_cast<std::size_t>(std::stod(argv[++a]));
    else if (arg == "--chunk-points" && a + 1 < argc)
      chunk_points = static_cast<std::size_t>(std::stod(argv[++a]));
    else if (arg == "--length" && a + 1 < argc)
      length = std::atof(argv[++a]);
    else if (arg == "--compare")
      compare = true;
    else if (arg == "--sizes" && a + 1 < argc)
      sizes = parseSizes(argv[++a]);
    else if (arg == "--repeat" && a + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++a]));
    else if (arg == "--no-reference")
      reference = false;
    else
    {
      std::fprintf(stderr,
                   "usage: %s [--sizes N,N,...] [--repeat R] [--no-reference]\n"
                   "       %s --chunked N [--chunk-points P] [--length L] [--compare]\n",
                   argv[0], argv[0]);
      return 2;
    }
  }
  if (chunked > 0)
  {
    const auto v = runChild(std::string("'") + argv[0] + "' --chunked-child " + std::to_string(chunked) + " " +
                            std::to_string(chunk_points) + " " + std::to_string(length) + " " + (compare ? "1" : "0"));
    if (v.empty())
    {
      std::printf("chunked run of %zu points failed\n", chunked);
      return 1;
    }
    std::printf("ChunkedDecorationSegmentation, arm preset %.0f R long, %.0f points (generated in %.1f s), runs of at "
                "most %zu points: %.0f slabs, %.0f points in the runs (%.2f per point), R %.3f\n",
                length, v.at("points"), v.at("generation"), chunk_points, v.at("slabs"), v.at("run_points"),
                v.at("run_points") / v.at("points"), v.at("radius"));
    std::printf("chunked: %.2f s, peak %.0f MB, ER %.4f, %.0f parts\n", v.at("total"), v.at("peak_mb"), v.at("er"),
                v.at("parts"));
    if (compare)
      std::printf("one piece: %.2f s, peak %.0f MB (the process's, after the chunked run), ER %.4f, %.0f parts; "
                  "labels that differ: %.3f %%\n",
                  v.at("one_total"), v.at("one_peak_mb"), v.at("one_er"), v.at("one_parts"), 100. * v.at("differ"));
    return 0;
  }
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  std::printf(
      "DecorationSegmentationPipeline (default: refined), arm preset, %d threads; seconds, median of the runs\n",
      threads);
  std::printf("%9s %3s %6s", "points", "runs", "gen");
  for (const auto& name : stage_names)
    std::printf(" %8.8s", name.c_str());
  std::printf(" %8s %6s %5s\n", "peak MB", "ER", "parts");
  std::map<std::size_t, double> totals;
  bool met = true;
  for (const std::size_t n : sizes)
  {
    const int runs = repeat > 0 ? repeat : (n <= 1000000 ? 5 : 1);
    const auto v = runChild(std::string("'") + argv[0] + "' --child " + std::to_string(n) + " " + std::to_string(runs));
    if (v.empty())
    {
      std::printf("%9zu  failed\n", n);
      met = false;
      continue;
    }
    std::printf("%9.0f %3.0f %6.2f", v.at("points"), v.at("repeat"), v.at("generation"));
    for (const auto& name : stage_names)
      std::printf(" %8.3f", v.at(name));
    std::printf(" %8.0f %6.3f %5.0f\n", v.at("peak_mb"), v.at("er"), v.at("parts"));
    std::fflush(stdout);
    totals[n] = v.at("total");
    const double limit = n <= 90000 ? 0.5 : n <= 1000000 ? 5. : 60.;
    met = met && v.at("total") <= limit && (n < 10000000 || v.at("peak_mb") <= 6144.);
  }
  if (totals.count(90000) && totals.count(1000000))
  {
    const double ratio = totals[1000000] / totals[90000];
    std::printf("1M / 90k time ratio: %.1f (n log n predicts %.1f; target <= 13)\n", ratio,
                1e6 * std::log(1e6) / (9e4 * std::log(9e4)));
    met = met && ratio <= 13.;
  }
  if (reference && totals.count(90000))
  {
    const auto [don, region_growing] = referenceSeconds(90000, 3);
    std::printf("reference on the 90k cloud: pcl DoN + clusters %.3f s (ours / DoN %.2f), pcl RegionGrowing %.3f s "
                "(ours / RegionGrowing %.2f)\n",
                don, totals[90000] / don, region_growing, totals[90000] / region_growing);
  }
  std::printf("targets: 90k <= 0.5 s, 1M <= 5 s, 10M <= 60 s within 6 GB, 1M/90k <= 13: %s\n", met ? "met" : "NOT met");
  return 0;
}
