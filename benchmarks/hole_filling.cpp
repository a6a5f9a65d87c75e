/**
 * \file hole_filling.cpp
 * \brief pcl_decoration_bench_hole_filling: speed of the hole filling on the base surface
 *        (BaseSurfaceHoleFilling) and of the parts' solids (DecorationSolid) on generator limbs of
 *        90k points, default parameters, after the default pipeline (its parts, background and
 *        base surface). Prints per case the points generated and the medians of --repeat runs
 *        (wall clock and process CPU time: the machine may be shared). Target: filling <= 0.1 s
 *        at 90k points (Release, 2 cores).
 *
 *   pcl_decoration_bench_hole_filling [--repeat N]
 */

#include "part_solids.h"

#include <pcl_decoration/base_surface_hole_filling.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/synthetic_limb.h>

#include <pcl/common/io.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;

double
median(std::vector<double> values)
{
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

/** \brief Median wall-clock and CPU seconds of \a repeat calls of \a run. */
template <typename Run>
std::pair<double, double>
timed(int repeat, const Run& run)
{
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeat; ++r)
  {
    const auto start = Clock::now();
    const std::clock_t cpu_start = std::clock();
    run();
    cpu.push_back(static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    wall.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  return {median(wall), median(cpu)};
}
}  // namespace

int
main(int argc, char** argv)
{
  int repeat = 7;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
  std::printf("BaseSurfaceHoleFilling and DecorationSolid, default parameters, after the default pipeline; "
              "median of %d runs\n",
              repeat);
  std::printf("%-14s %7s %10s %9s %10s %9s %6s %10s %9s\n", "case", "points", "background", "generated", "fill [s]",
              "cpu [s]", "parts", "solids [s]", "cpu [s]");
  for (const std::string name : {"arm", "elliptic", "thin_bands", "beads"})
  {
    const pcl_decoration::SyntheticLimb limb(pcl_decoration::SyntheticLimbParameters::preset(name));
    pcl::PointCloud<pcl::PointXYZL> labelled;
    limb.generate(labelled);
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::copyPointCloud(labelled, *cloud);
    pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
    pipeline.setInputCloud(cloud);
    std::vector<pcl::PointIndices> parts;
    pipeline.segment(parts);
    if (!pipeline.getBaseSurface())
    {
      std::printf("%-14s pipeline failed: %s\n", name.c_str(), pipeline.getErrorMessage().c_str());
      continue;
    }
    pcl::PointCloud<pcl::PointNormal> generated;
    const auto fill = timed(repeat, [&] { pipeline.fillHoles(generated); });
    const auto solids = timed(repeat, [&] { bench::buildPartSolids(pipeline); });
    const std::size_t background = pipeline.getBackground()->size();
    std::printf("%-14s %7zu %10zu %9zu %10.3f %9.3f %6zu %10.3f %9.3f\n", name.c_str(), cloud->size(), background,
                generated.size(), fill.first, fill.second, parts.size(), solids.first, solids.second);
  }
  return 0;
}
