/**
 * \file base_surface.cpp
 * \brief pcl_decoration_bench_base_surface: accuracy and speed of the robust base surface
 *        (BSplineSurfaceFitting) and the height labelling (HeightRefinement) on generator limbs of
 *        90k points, default parameters, axis from MedialAxisEstimation. Prints per case the error
 *        ratio ER beside the labelling floor, the base surface's error against the true background
 *        (median and 95th percentile, in mean radii), and the time of fit + refinement.
 *        (wall clock, median of --repeat runs, and the median process CPU time: the
 *        machine may be shared). Targets: ER <= floor + 0.03 everywhere, ER <= 0.05 on "arm", <= 0.1 % flagged on "plain",
 *        base error median <= 0.005 R, fit + refinement <= 0.2 s at 90k points (Release, 2 cores).
 *
 *   pcl_decoration_bench_base_surface [--repeat N] [--true-axis] [--case NAME]
 *
 * --case runs only the named case (e.g. under callgrind: instruction counts do not depend on the
 * machine's load).
 */

#include <pcl_decoration/bspline_surface_fitting.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/height_refinement.h>
#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/synthetic_limb.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;

struct Case
{
  std::string name;
  pcl_decoration::SyntheticLimbParameters parameters;
};

/** \brief The presets and fresh variations (other units, seeds, radii, ellipses, densities, overlaps). */
std::vector<Case>
cases()
{
  using pcl_decoration::SyntheticLimbParameters;
  std::vector<Case> list;
  for (const std::string& name : SyntheticLimbParameters::presetNames())
    list.push_back({name, SyntheticLimbParameters::preset(name)});
  Case c{"arm mm seed 7", SyntheticLimbParameters::preset("arm")};
  c.parameters.units = "mm";
  c.parameters.seed = 7;
  list.push_back(c);
  c = {"thin_bands m R2 seed 3", SyntheticLimbParameters::preset("thin_bands")};
  c.parameters.units = "m";
  c.parameters.radius = 2.;
  c.parameters.seed = 3;
  list.push_back(c);
  c = {"beads ellipse 0.8 seed 5", SyntheticLimbParameters::preset("beads")};
  c.parameters.ellipse_ratio = 0.8;
  c.parameters.seed = 5;
  list.push_back(c);
  c = {"elliptic 45k seed 9", SyntheticLimbParameters::preset("elliptic")};
  c.parameters.point_count = 45000;
  c.parameters.seed = 9;
  list.push_back(c);
  c = {"arm overlap+density", SyntheticLimbParameters::preset("arm")};
  c.parameters.overlap_fraction = 0.3;
  c.parameters.density_variation = 0.5;
  c.parameters.seed = 11;
  list.push_back(c);
  c = {"wide band + beads", SyntheticLimbParameters::preset("beads")};
  pcl_decoration::BandDecoration band;
  band.position = 0.25;
  band.width = 0.95;
  band.height = 0.2;
  band.bevel = 0.12;
  c.parameters.bands.push_back(band);
  c.parameters.bead_rows[0].count = 12;
  c.parameters.bead_rows[0].height = 0.06;
  c.parameters.bead_rows[0].bead_radius = 0.12;
  c.parameters.bead_rows[0].path = {{0.4, 0.}, {0.4, 2. * M_PI}};
  c.parameters.seed = 13;
  list.push_back(c);
  c = {"plain elliptic cm seed 4", SyntheticLimbParameters::preset("plain")};
  c.parameters.ellipse_ratio = 0.8;
  c.parameters.stray_fraction = 0.002;
  c.parameters.seed = 4;
  list.push_back(c);
  return list;
}

double
quantile(std::vector<double> values, double q)
{
  if (values.empty())
    return std::numeric_limits<double>::quiet_NaN();
  const std::size_t k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}
}  // namespace

int
main(int argc, char** argv)
{
  int repeat = 5;
  bool true_axis = false;
  std::string only;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--true-axis")
      true_axis = true;
    else if (arg == "--case" && i + 1 < argc)
      only = argv[++i];
  }
  std::printf("BSplineSurfaceFitting + HeightRefinement, default parameters, axis: %s, median of %d runs\n",
              true_axis ? "true centreline" : "MedialAxisEstimation", repeat);
  std::printf("%-26s %7s %7s %7s %7s %7s %8s %9s %9s %9s %8s %8s %8s %8s\n", "case", "points", "U_N/N", "O_N/N", "ER",
              "floor", "ER-floor", "flagged%", "base med", "base p95", "fit [s]", "ref [s]", "sum [s]", "cpu [s]");
  for (const Case& c : cases())
  {
    if (!only.empty() && c.name != only)
      continue;
    const pcl_decoration::SyntheticLimb limb(c.parameters);
    pcl::PointCloud<pcl::PointXYZL>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZL>);
    limb.generate(*cloud);
    const double radius = limb.meanRadius();
    pcl::PointCloud<pcl_decoration::AxisPoint>::Ptr axis(new pcl::PointCloud<pcl_decoration::AxisPoint>);
    if (true_axis)
      limb.centreline(*axis);
    else
    {
      pcl_decoration::MedialAxisEstimation<pcl::PointXYZL> mae;
      mae.setInputCloud(cloud);
      mae.compute(*axis);
    }
    std::vector<double> fit_runs, refine_runs, cpu_runs;  // every run; the medians are printed
    const auto chart = std::make_shared<pcl_decoration::LimbChart>();
    pcl_decoration::BSplineSurfaceFitting<pcl::PointXYZL> fitting;
    auto base = std::make_shared<pcl_decoration::BSplineSurface>();
    pcl_decoration::HeightRefinement<pcl::PointXYZL> refinement;
    pcl::Indices decoration;
    for (int r = 0; r < repeat; ++r)
    {
      const Clock::time_point start = Clock::now();
      const std::clock_t cpu_start = std::clock();
      chart->compute(*cloud, axis);
      fitting.setInputCloud(cloud);
      fitting.setLimbChart(chart);
      fitting.compute(*base);
      const Clock::time_point fitted = Clock::now();
      refinement.setInputCloud(cloud);
      refinement.setBaseSurface(base);
      refinement.setLimbChart(chart);
      refinement.segment(decoration);
      const Clock::time_point refined = Clock::now();
      cpu_runs.push_back(static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
      fit_runs.push_back(std::chrono::duration<double>(fitted - start).count());
      refine_runs.push_back(std::chrono::duration<double>(refined - fitted).count());
    }
    const double fit_seconds = quantile(fit_runs, 0.5), refine_seconds = quantile(refine_runs, 0.5),
                 cpu_seconds = quantile(cpu_runs, 0.5);
    std::vector<std::uint32_t> truth(cloud->size()), predicted(cloud->size(), 0);
    for (std::size_t i = 0; i < cloud->size(); ++i)
      truth[i] = (*cloud)[i].label != 0;
    for (const auto index : decoration)
      predicted[index] = 1;
    const pcl_decoration::SegmentationScore score = pcl_decoration::evaluateLabels(truth, predicted);
    const double floor = limb.labellingFloor(*cloud);
    // Base surface against the true background, at every 10th point's (s, theta).
    std::vector<double> base_error;
    for (std::size_t i = 0; i < cloud->size(); i += 10)
      if (const Eigen::Vector3f c = chart->getCoordinates(static_cast<pcl::index_t>(i)); c.allFinite())
        base_error.push_back(limb.distanceToBackground(base->point(c(0), c(1))) / radius);
    const double flagged = 100. * static_cast<double>(decoration.size()) / static_cast<double>(cloud->size());
    std::printf("%-26s %7zu %7.4f %7.4f %7.4f %7.4f %+8.4f %9.3f %9.5f %9.5f %8.3f %8.3f %8.3f %8.3f\n", c.name.c_str(),
                cloud->size(), score.N > 0 ? score.undetected_ratio : 0., score.N > 0 ? score.overdetected_ratio : 0.,
                score.N > 0 ? score.ER : 0., floor, score.N > 0 ? score.ER - floor : 0., flagged,
                quantile(base_error, 0.5), quantile(base_error, 0.95), fit_seconds, refine_seconds,
                fit_seconds + refine_seconds, cpu_seconds);
  }
  std::printf("targets: ER <= floor + 0.03, ER <= 0.05 on arm, <= 0.1 %% flagged on plain, base median <= 0.005 R,"
              " fit + refinement <= 0.2 s at 90k points\n");
  return 0;
}
