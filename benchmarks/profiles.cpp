/**
 * \file benchmarks/profiles.cpp
 * \brief pcl_decoration_bench_profiles: time of RectangularSurfaceClassification plus
 *        DifferentiationGraphFeature (paper §3.1-3.2) on a 90k-point synthetic limb with its true
 *        axis; target <= 0.15 s for both stages together. Prints the median of several runs.
 *
 *   pcl_decoration_bench_profiles [--preset arm] [--points 90000] [--runs 7]
 */

#include <pcl_decoration/differentiation_graph_feature.h>
#include <pcl_decoration/rectangular_surface_classification.h>
#include <pcl_decoration/synthetic_limb.h>

#include <pcl/common/io.h>
#include <pcl/common/time.h>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

int
main(int argc, char** argv)
{
  std::string preset = "arm";
  std::size_t points = 90000;
  int runs = 7;
  for (int a = 1; a + 1 < argc; a += 2)
  {
    const std::string arg = argv[a];
    if (arg == "--preset")
      preset = argv[a + 1];
    else if (arg == "--points")
      points = std::stoul(argv[a + 1]);
    else if (arg == "--runs")
      runs = std::max(1, std::stoi(argv[a + 1]));
  }
  auto parameters = pcl_decoration::SyntheticLimbParameters::preset(preset);
  parameters.point_count = points;
  const pcl_decoration::SyntheticLimb limb(parameters);
  pcl::PointCloud<pcl::PointXYZL> labelled;
  limb.generate(labelled);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(labelled, *cloud);
  pcl::PointCloud<pcl_decoration::AxisPoint>::Ptr axis(new pcl::PointCloud<pcl_decoration::AxisPoint>);
  limb.centreline(*axis);

  std::vector<double> classification_times, graph_times, totals, cpu_totals;
  std::size_t rings = 0, strips = 0, undefined = 0;
  double spacing = 0., radius = 0.;
  for (int run = 0; run < runs; ++run)
  {
    const std::clock_t cpu_start = std::clock();
    pcl::StopWatch watch;
    pcl_decoration::RectangularSurfaceClassification<pcl::PointXYZ> rsc;
    rsc.setInputCloud(cloud);
    rsc.setAxis(axis);
    pcl::PointCloud<pcl_decoration::RectangularSurfacePoint> surface;
    rsc.compute(surface);
    const double classification = watch.getTimeSeconds();
    watch.reset();
    pcl_decoration::DifferentiationGraphFeature<pcl::PointXYZ, pcl_decoration::TangentVariation> dg;
    dg.setInputCloud(cloud);
    dg.setProfiles(rsc.getProfiles());
    pcl::PointCloud<pcl_decoration::TangentVariation> alpha;
    dg.compute(alpha);
    const double graph = watch.getTimeSeconds();
    classification_times.push_back(classification);
    graph_times.push_back(graph);
    totals.push_back(classification + graph);
    cpu_totals.push_back(double(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    rings = rsc.getRingCount();
    strips = rsc.getStripCount();
    spacing = rsc.getProfiles()->point_spacing;
    radius = dg.getUsedRadius();
    undefined = 0;
    for (const auto& a : alpha)
      undefined += !std::isfinite(a.alpha_u) || !std::isfinite(a.alpha_v);
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  std::printf("preset %s, %zu points, %zu axis samples (true centreline), %zu rings, %zu strips, h %.4g, radius %.4g\n",
              preset.c_str(), cloud->size(), axis->size(), rings, strips, spacing, radius);
  std::printf("points with an undefined alpha (u or v): %zu (%.2f %%)\n", undefined, 100. * undefined / cloud->size());
  std::printf("median of %d runs, %d threads: classification %.4f s, differentiation graph %.4f s, total %.4f s "
              "(target <= 0.15 s: %s)\n",
              runs, threads, median(classification_times), median(graph_times), median(totals),
              median(totals) <= 0.15 ? "met" : "MISSED");
  // On a shared machine the wall time includes waiting for a core: the CPU time shows the work.
  std::printf("median CPU time (all threads) per run: %.4f s\n", median(cpu_totals));
  return 0;
}
