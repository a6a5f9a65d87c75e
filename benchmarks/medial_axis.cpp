/**
 * \file medial_axis.cpp
 * \brief pcl_decoration_bench_medial_axis: speed and accuracy of MedialAxisEstimation on generator
 *        limbs of 90k and 1M points (targets, Release, 2 cores: default axis <= 0.5 s at 90k and
 *        <= 3 s at 1M). Prints, for the pure L1 axis and the default (L1 + centring), the points,
 *        samples, skeleton stages and iterations, centring passes, times, and the distance of the
 *        axis to the true centreline in mean radii (wall-clock and CPU time: on a loaded machine the
 *        CPU time shows the work).
 *
 *   pcl_decoration_bench_medial_axis [--repeat N] [--preset NAME]
 */

#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/synthetic_limb.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace
{
/** \brief Mean and maximum distance (in units of \a radius) from the samples to the polyline \a truth. */
std::pair<double, double>
axisError(const pcl::PointCloud<pcl_decoration::AxisPoint>& axis,
          const pcl::PointCloud<pcl_decoration::AxisPoint>& truth, double radius)
{
  double sum = 0., worst = 0.;
  for (const auto& c : axis)
  {
    const Eigen::Vector3d p = c.getVector3fMap().cast<double>();
    double best = std::numeric_limits<double>::max();
    for (std::size_t k = 0; k + 1 < truth.size(); ++k)
    {
      const Eigen::Vector3d a = truth[k].getVector3fMap().cast<double>();
      const Eigen::Vector3d d = truth[k + 1].getVector3fMap().cast<double>() - a;
      const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0., 1.);
      best = std::min(best, (p - a - t * d).norm());
    }
    sum += best;
    worst = std::max(worst, best);
  }
  return {axis.empty() ? 0. : sum / static_cast<double>(axis.size()) / radius, worst / radius};
}
}  // namespace

int
main(int argc, char** argv)
{
  int repeat = 5;
  std::string preset = "arm";
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string arg = argv[i];
    if (arg == "--repeat")
      repeat = std::max(1, std::atoi(argv[i + 1]));
    else if (arg == "--preset")
      preset = argv[i + 1];
  }
  std::printf(
      "MedialAxisEstimation on the '%s' preset (1 %% noise, 0.5 %% strays, one-sided density), median of %d runs\n",
      preset.c_str(), repeat);
  std::printf("%-8s %-24s %9s %8s %8s %7s %6s %7s %7s %8s %9s %8s %6s %9s %9s\n", "points", "method", "finite",
              "working", "samples", "stages", "iters", "L1 [s]", "passes", "cent[s]", "total[s]", "cpu [s]", "axis",
              "mean [R]", "max [R]");
  for (const std::size_t count : {std::size_t(90000), std::size_t(1000000)})
  {
    pcl_decoration::SyntheticLimbParameters parameters = pcl_decoration::SyntheticLimbParameters::preset(preset);
    parameters.point_count = count;
    parameters.noise = 0.01;
    parameters.stray_fraction = 0.005;
    parameters.density_variation = std::max(parameters.density_variation, 0.5);
    const pcl_decoration::SyntheticLimb limb(parameters);
    pcl::PointCloud<pcl::PointXYZL>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZL>);
    limb.generate(*cloud);
    pcl::PointCloud<pcl_decoration::AxisPoint> truth;
    limb.centreline(truth);
    for (const auto method : {pcl_decoration::MedialAxisMethod::L1Skeleton, pcl_decoration::MedialAxisMethod::Centred,
                              pcl_decoration::MedialAxisMethod::PcaCentred})
    {
      // Every run's statistics and CPU time; the row shows the run of median wall-clock time.
      std::vector<std::pair<pcl_decoration::MedialAxisStatistics, double>> runs;
      pcl::PointCloud<pcl_decoration::AxisPoint> axis;
      for (int r = 0; r < repeat; ++r)
      {
        const std::clock_t cpu_start = std::clock();
        pcl_decoration::MedialAxisEstimation<pcl::PointXYZL> mae;
        mae.setInputCloud(cloud);
        pcl_decoration::MedialAxisParameters parameters;
        parameters.method = method;
        mae.setParameters(parameters);
        mae.compute(axis);
        runs.emplace_back(mae.getStatistics(), static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
      }
      std::sort(runs.begin(), runs.end(),
                [](const auto& a, const auto& b) { return a.first.total_seconds < b.first.total_seconds; });
      const auto& [best, cpu] = runs[runs.size() / 2];
      const auto [mean, worst] = axisError(axis, truth, limb.meanRadius());
      const char* name = method == pcl_decoration::MedialAxisMethod::L1Skeleton ? "pure L1 (paper)"
                         : method == pcl_decoration::MedialAxisMethod::Centred  ? "L1 + centring (default)"
                                                                                : "PCA + centring";
      std::printf("%-8zu %-24s %9zu %8zu %8zu %7d %6d %7.3f %7d %8.3f %9.3f %8.3f %6zu %9.4f %9.4f\n", count, name,
                  best.points, best.working_points, best.samples, best.stages, best.iterations, best.skeleton_seconds,
                  best.centring_passes, best.centring_seconds, best.total_seconds, cpu, axis.size(), mean, worst);
    }
  }
  std::printf("targets: default axis <= 0.5 s at 90k points, <= 3 s at 1M points (Release, 2 cores);\n"
              "times are wall-clock, the median run; cpu is the process CPU time of that run, all threads\n");
  return 0;
}
