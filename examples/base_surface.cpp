/**
 * \file base_surface.cpp
 * \brief pcl_decoration_base_surface: decoration labels by height above a robust base surface
 *        (beyond the paper; docs/design.md §1, §6), one stage after the other.
 *
 *   pcl_decoration_base_surface IN OUT [--base BASE.pcd] [options]
 *
 * IN is a .pcd or .ply point cloud, or a .ply, .obj or .stl mesh (its surface is sampled first). OUT
 * gets the same points in the same order as a binary PCD with fields x y z label (0 background,
 * 1 decoration; the parts come from clustering later). --base also writes the fitted base surface
 * as points (x y z) at every input point's (s, theta): the body with the decoration taken off.
 * When IN has a label field, one JSON line compares the labels with it. On bad input the program
 * prints one line naming the problem, exits non-zero and writes nothing.
 *
 * The program is a tutorial of the stages:
 *   IN -> MedialAxisEstimation (axis) -> BSplineSurfaceFitting (robust base surface: the radius
 *   over (s, theta), a periodic cubic B-spline with trimmed reweighting) -> HeightRefinement
 *   (heights above the base, blobs, half of the local peak) -> labels.
 * Option parsing, loading and saving: tool_support.h.
 */

#include "parameter_options.h"
#include "tool_support.h"

#include <pcl_decoration/bspline_surface_fitting.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/height_refinement.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/medial_axis_estimation.h>

#include <pcl/common/io.h>
#include <pcl/console/print.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>

namespace
{
using Clock = std::chrono::steady_clock;

double
secondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

namespace tools = pcl_decoration_tools;

void
printUsage(const char* program)
{
  std::cout << "usage: " << program << " IN OUT [options]\n"
            << "  IN   .pcd or .ply point cloud, or .ply/.obj/.stl mesh (surface sampled)\n"
            << "  OUT  .pcd of the same points, x y z label (1 decoration, 0 background)\n"
            << "options (lengths in the cloud's units; 0 = derived from the cloud's radius R and noise sigma):\n"
            << "  --base FILE                 also write the fitted base surface at every point's (s, theta)\n"
            << "  --mesh-samples N            points sampled on a mesh input (default 100000)\n"
            << "  --help                      this text\n"
            << "the base surface (BSplineSurfaceFitting):\n";
  tools::printOptions<pcl_decoration::BSplineSurfaceParameters>(std::cout, "--");
  std::cout << "the height refinement (HeightRefinement):\n";
  tools::printOptions<pcl_decoration::HeightRefinementParameters>(std::cout, "--");
}

}  // namespace

int
main(int argc, char** argv)
{
  pcl_decoration::BSplineSurfaceParameters base_parameters;
  pcl_decoration::HeightRefinementParameters height_parameters;
  std::string in, out, base_out;
  std::size_t mesh_samples = 100000;
  const int stop = tools::readCommandLine([&] {
    tools::OptionTable table;
    table.values = {{"--base", [&](const std::string&, const std::string& v) { base_out = v; }},
                    {"--mesh-samples", [&](const std::string& o, const std::string& v) {
                       mesh_samples = static_cast<std::size_t>(tools::parseCount(o, v, 10));
                     }}};
    tools::addOptions(table, "--", base_parameters);
    tools::addOptions(table, "--", height_parameters);
    if (tools::walkInOut(argc, argv, table, in, out, tools::OptionStyle::DoubleDash))
    {
      printUsage(argv[0]);
      return true;
    }
    return false;
  });
  if (stop >= 0)
    return stop;

  // 1. The input: a point cloud, or a mesh sampled to one.
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled(new pcl::PointCloud<pcl::PointXYZL>);
  pcl_decoration::InputCloudInfo info;
  if (!tools::loadInput(in, *labelled, info, "error: ", mesh_samples))
    return 1;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(*labelled, *cloud);

  // 2. The axis: ordered samples with frames (T, N, B) and the radius.
  Clock::time_point start = Clock::now();
  pcl_decoration::MedialAxisEstimation<pcl::PointXYZ> mae;
  mae.setInputCloud(cloud);
  pcl::PointCloud<pcl_decoration::AxisPoint>::Ptr axis(new pcl::PointCloud<pcl_decoration::AxisPoint>);
  mae.compute(*axis);
  if (axis->empty())
  {
    std::cerr << "error: no medial axis in '" << in << "': " << mae.getErrorMessage() << "\n";
    return 1;
  }
  const double axis_seconds = secondsSince(start);

  // 3. The base surface: radius over (s, theta), robust to the decoration, on the limb chart (every
  //    point's place around the axis), which the refinement reads too.
  start = Clock::now();
  const auto chart = std::make_shared<pcl_decoration::LimbChart>();
  if (!chart->compute(*cloud, axis))
  {
    std::cerr << "error: the points of '" << in << "' cannot be charted: " << chart->getErrorMessage() << "\n";
    return 1;
  }
  pcl_decoration::BSplineSurfaceFitting<pcl::PointXYZ> fitting;
  fitting.setInputCloud(cloud);
  fitting.setLimbChart(chart);
  fitting.setParameters(base_parameters);
  auto base = std::make_shared<pcl_decoration::BSplineSurface>();
  fitting.compute(*base);
  if (base->empty())
  {
    std::cerr << "error: no base surface for '" << in << "': " << fitting.getErrorMessage() << "\n";
    return 1;
  }
  const double fit_seconds = secondsSince(start);

  // 4. Heights above the base, blobs, labels.
  start = Clock::now();
  pcl_decoration::HeightRefinement<pcl::PointXYZ> refinement;
  refinement.setInputCloud(cloud);
  refinement.setBaseSurface(base);
  refinement.setLimbChart(chart);  // spares projecting the points again
  refinement.setParameters(height_parameters);
  pcl::Indices decoration;
  refinement.segment(decoration);
  if (refinement.getLabels().size() != cloud->size())
  {
    std::cerr << "error: no height labels for '" << in << "': " << refinement.getErrorMessage() << "\n";
    return 1;
  }
  const double refine_seconds = secondsSince(start);

  // 5. The outputs: every input point with its label, and optionally the base surface.
  pcl::PointCloud<pcl::PointXYZL> result;
  pcl::copyPointCloud(*cloud, result);
  for (std::size_t i = 0; i < result.size(); ++i)
    result[i].label = refinement.getLabels()[i];
  if (!tools::savePCD(out, result))
  {
    std::cerr << "error: cannot write '" << out << "'\n";
    return 1;
  }
  if (!base_out.empty())
  {
    pcl::PointCloud<pcl::PointXYZ> surface;
    for (std::size_t k = 0; k < cloud->size(); ++k)
      if (const Eigen::Vector3f c = chart->getCoordinates(static_cast<pcl::index_t>(k)); c.allFinite())
      {
        const Eigen::Vector3f p = base->point(c(0), c(1)).cast<float>();
        surface.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
      }
    if (!tools::savePCD(base_out, surface))
    {
      std::cerr << "error: cannot write '" << base_out << "'\n";
      tools::removeFile(out);
      return 1;
    }
  }
  std::printf("%s: %zu points, radius %.4g, noise %.3g (%.2f %% of R), %d fit rounds, %d blobs, %zu decoration "
              "points (%.1f %%)\n",
              in.c_str(), cloud->size(), base->getRadius(), base->getNoiseLevel(),
              100. * base->getNoiseLevel() / base->getRadius(), fitting.getRoundCount(), refinement.getBlobCount(),
              decoration.size(), 100. * static_cast<double>(decoration.size()) / static_cast<double>(cloud->size()));
  std::printf("time: axis %.3f s, base surface %.3f s, heights and labels %.3f s\n", axis_seconds, fit_seconds,
              refine_seconds);
  if (info.has_label)
  {
    std::vector<std::uint32_t> truth(labelled->size());
    for (std::size_t i = 0; i < truth.size(); ++i)
      truth[i] = (*labelled)[i].label != 0;
    std::cout << pcl_decoration::evaluateLabels(truth, refinement.getLabels()).toJson() << "\n";
  }
  return 0;
}
