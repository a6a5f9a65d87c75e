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

void
printUsage(const char* program, const pcl_decoration::BSplineSurfaceParameters& b,
           const pcl_decoration::HeightRefinementParameters& h)
{
  std::cout
      << "usage: " << program << " IN OUT [options]\n"
      << "  IN   .pcd or .ply point cloud, or .ply/.obj/.stl mesh (surface sampled)\n"
      << "  OUT  .pcd of the same points, x y z label (1 decoration, 0 background)\n"
      << "options (lengths in the cloud's units; 0 = derived from the cloud's radius R and noise sigma):\n"
      << "  --base FILE            also write the fitted base surface at every point's (s, theta)\n"
      << "  --knot-spacing L       base: knot spacing along the axis (default 0: 0.75 R)\n"
      << "  --angular-knots N      base: knot intervals around the limb (default " << b.angular_knots << ")\n"
      << "  --smoothness S         base: relative second-difference penalty (default " << b.smoothness << ")\n"
      << "  --upper-cut C          base: trim residuals above C sigma (default " << b.upper_cut << ")\n"
      << "  --lower-cut C          base: trim residuals below -C sigma (default " << b.lower_cut << ")\n"
      << "  --max-rounds N         base: reweighting rounds (default " << b.max_rounds << ")\n"
      << "  --smoothing-k K        heights averaged to find blobs (default " << h.smoothing_neighbours << ")\n"
      << "  --label-k K            neighbours of the label and the stray test (default " << h.label_neighbours << ")\n"
      << "  --smoothing-reach D    smallest reach of the K neighbours; denser: blobs on a sample (default 0: 0.05 R)\n"
      << "  --blob-threshold H     smoothed height of blob points (default 0: max(4 sigma / sqrt(K), 0.012 R))\n"
      << "  --min-blob-area A      (default 0: 0.01 R^2)\n"
      << "  --min-peak H           (default 0: max(3 sigma, 0.02 R))\n"
      << "  --peak-radius L        local peak reach (default 0: 0.3 R)\n"
      << "  --peak-percentile Q    (default " << h.peak_percentile << ")\n"
      << "  --peak-fraction F      decoration above F times the local peak (default " << h.peak_fraction << ")\n"
      << "  --stray-factor F       strays: neighbour distance above F times the median (default " << h.stray_factor
      << ")\n"
      << "  --height-weight W      weight of the height in the neighbour search (default 0: min(1, a / (2 sigma)))\n"
      << "  --max-rim-rise L       longest rim rise of a decoration part (default 0: 0.45 R)\n"
      << "  --min-rim-slope S      flattest rim of a low part (default " << h.min_rim_slope << ")\n"
      << "  --proud-height H       (default 0: 0.1 R)\n"
      << "  --max-part-height H    (default 0: 0.4 R)\n"
      << "  --end-zone L           (default 0: 0.3 R)\n"
      << "  --max-part-width W     (default 0: 0.8 R)\n"
      << "  --max-soft-rim-rise L  (default 0: 0.4 R)\n"
      << "  --min-hump-plateau F   (default " << h.min_hump_plateau << "; 0: off)\n"
      << "  --mesh-samples N       points sampled on a mesh input (default 100000)\n"
      << "  --help                 this text\n";
}

namespace tools = pcl_decoration_tools;

/** \brief A whole number of any sign (the classes check the range). */
int
integer(const std::string& option, const std::string& value)
{
  const double x = tools::parseNumber(option, value);
  if (x != std::floor(x) || std::abs(x) > 2147483647.)
    throw std::invalid_argument(option + " needs a whole number, not '" + value + "'");
  return static_cast<int>(x);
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
    auto& b = base_parameters;
    auto& h = height_parameters;
    using Value = std::function<void(const std::string&, const std::string&)>;
    const auto real = [](double& target) -> Value {
      return [&target](const std::string& o, const std::string& v) { target = tools::parseNumber(o, v); };
    };
    const auto whole = [](int& target) -> Value {
      return [&target](const std::string& o, const std::string& v) { target = integer(o, v); };
    };
    tools::OptionTable table;
    table.values = {
        {"--base", [&](const std::string&, const std::string& v) { base_out = v; }},
        {"--knot-spacing", real(b.knot_spacing)},
        {"--angular-knots", whole(b.angular_knots)},
        {"--smoothness", real(b.smoothness)},
        {"--upper-cut", real(b.upper_cut)},
        {"--lower-cut", real(b.lower_cut)},
        {"--max-rounds", whole(b.max_rounds)},
        {"--smoothing-k", whole(h.smoothing_neighbours)},
        {"--label-k", whole(h.label_neighbours)},
        {"--smoothing-reach", real(h.smoothing_reach)},
        {"--blob-threshold", real(h.blob_threshold)},
        {"--min-blob-area", real(h.min_blob_area)},
        {"--min-peak", real(h.min_peak)},
        {"--peak-radius", real(h.peak_radius)},
        {"--peak-percentile", real(h.peak_percentile)},
        {"--peak-fraction", real(h.peak_fraction)},
        {"--stray-factor", real(h.stray_factor)},
        {"--height-weight", real(h.height_weight)},
        {"--max-rim-rise", real(h.max_rim_rise)},
        {"--min-rim-slope", real(h.min_rim_slope)},
        {"--proud-height", real(h.proud_height)},
        {"--max-part-height", real(h.max_part_height)},
        {"--end-zone", real(h.end_zone)},
        {"--max-part-width", real(h.max_part_width)},
        {"--max-soft-rim-rise", real(h.max_soft_rim_rise)},
        {"--min-hump-plateau", real(h.min_hump_plateau)},
        {"--mesh-samples",
         [&](const std::string& o, const std::string& v) {
           const int n = integer(o, v);
           if (n < 10)
             throw std::invalid_argument("--mesh-samples must be at least 10");
           mesh_samples = static_cast<std::size_t>(n);
         }},
    };
    if (tools::walkInOut(argc, argv, table, in, out, tools::OptionStyle::DoubleDash))
    {
      printUsage(argv[0], base_parameters, height_parameters);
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
