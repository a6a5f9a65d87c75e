/**
 * \file medial_axis.cpp
 * \brief pcl_decoration_medial_axis: the medial axis of a limb (paper §3.1, docs/design.md §2).
 *
 *   pcl_decoration_medial_axis IN OUT [--ply POLY.ply] [--method l1|centred|pca] [options]
 *
 * IN is a .pcd or .ply point cloud, or a .ply, .obj or .stl mesh (its surface is sampled first). OUT
 * gets the ordered samples c_i of the principal branch as a binary PCD of AxisPoint: x y z, the
 * frame (tangent, normal, binormal), the local radius and the arc length. --ply also writes every
 * branch as a polyline PLY (vertices x y z radius, edges) for viewers. On bad input the program
 * prints one line naming the problem, exits non-zero and writes nothing.
 *
 * The program is a tutorial of one stage, MedialAxisEstimation: the L1-medial skeleton of a
 * voxel-evened copy of the cloud (L1MedialSkeleton), refined by cross-section centring over all
 * points (CrossSectionCentring), resampled at equal arc length with frames that never flip.
 */

#include "parameter_options.h"
#include "tool_support.h"

#include <pcl_decoration/io.h>
#include <pcl_decoration/medial_axis_estimation.h>

#include <pcl/common/io.h>
#include <pcl/console/print.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

namespace
{
namespace tools = pcl_decoration_tools;

void
printUsage(const char* program)
{
  std::cout << "usage: " << program << " IN OUT [options]\n"
            << "  IN   .pcd or .ply point cloud, or .ply/.obj/.stl mesh (surface sampled)\n"
            << "  OUT  .pcd of the ordered axis samples (x y z tangent normal binormal radius arc_length)\n"
            << "options (lengths in the cloud's units; 0 = derived from the cloud):\n"
            << "  --ply FILE                  also write every branch as a polyline PLY\n"
            << "  --mesh-samples N            points sampled on a mesh IN (default 100000)\n"
            << "  --seed N                    seed of the mesh sampling (default 1)\n"
            << "  --help                      this text\n"
            << "the axis (MedialAxisEstimation; pcl_decoration_segment takes each as --axis-...):\n";
  tools::printOptions<pcl_decoration::MedialAxisParameters>(std::cout, "--");
}

/** \brief Every branch as one polyline PLY: vertices (x y z radius) and the edges between them. */
bool
writePolylinePly(const std::string& path, const std::vector<pcl::PointCloud<pcl_decoration::AxisPoint>>& branches)
{
  std::size_t vertices = 0, edges = 0;
  for (const auto& branch : branches)
  {
    vertices += branch.size();
    edges += branch.empty() ? 0 : branch.size() - 1;
  }
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\ncomment pcl_decoration medial axis, one polyline per branch\n"
      << "element vertex " << vertices << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property float radius\nelement edge " << edges << "\nproperty int vertex1\nproperty int vertex2\n"
      << "end_header\n";
  for (const auto& branch : branches)
    for (const auto& c : branch)
      out << c.x << ' ' << c.y << ' ' << c.z << ' ' << c.radius << '\n';
  std::size_t first = 0;
  for (const auto& branch : branches)
  {
    for (std::size_t i = 1; i < branch.size(); ++i)
      out << first + i - 1 << ' ' << first + i << '\n';
    first += branch.size();
  }
  out.close();
  return static_cast<bool>(out);
}
}  // namespace

int
main(int argc, char** argv)
{
  pcl_decoration::MedialAxisParameters parameters;
  std::string in, out, ply;
  std::size_t mesh_samples = 100000;
  std::uint32_t seed = 1;
  const int stop = tools::readCommandLine([&] {
    tools::OptionTable table;
    table.values = {{"--ply", [&](const std::string&, const std::string& value) { ply = value; }},
                    {"--mesh-samples",
                     [&](const std::string& option, const std::string& value) {
                       mesh_samples = static_cast<std::size_t>(tools::parseCount(option, value, 10));
                     }},
                    {"--seed", [&](const std::string& option, const std::string& value) {
                       seed = static_cast<std::uint32_t>(tools::parseWhole(option, value, 0, 4294967295LL));
                     }}};
    tools::addOptions(table, "--", parameters);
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
  if (!tools::loadInput(in, *labelled, info, "error: ", mesh_samples, seed))
    return 1;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(*labelled, *cloud);

  // 2. The axis.
  pcl_decoration::MedialAxisEstimation<pcl::PointXYZ> mae;
  mae.setInputCloud(cloud);
  mae.setParameters(parameters);
  pcl::PointCloud<pcl_decoration::AxisPoint> axis;
  mae.compute(axis);
  if (axis.empty())
  {
    std::cerr << "error: no medial axis in '" << in << "': " << mae.getErrorMessage() << "\n";
    return 1;
  }

  // 3. The outputs.
  if (!tools::savePCD(out, axis))
  {
    std::cerr << "error: cannot write '" << out << "'\n";
    return 1;
  }
  if (!ply.empty() && !writePolylinePly(ply, mae.getBranches()))
  {
    std::cerr << "error: cannot write '" << ply << "'\n";
    tools::removeFile(out);
    tools::removeFile(ply);
    return 1;
  }
  const pcl_decoration::MedialAxisStatistics& s = mae.getStatistics();
  std::printf(
      "%s: %zu points%s -> %zu axis samples, length %.4g, radius %.4g (min %.4g, max %.4g), %zu branch(es)\n",
      in.c_str(), s.points, info.from_mesh ? " (sampled mesh)" : "", axis.size(), axis.back().arc_length, s.radius,
      [&] {
        float r = axis[0].radius;
        for (const auto& c : axis)
          r = std::min(r, c.radius);
        return r;
      }(),
      [&] {
        float r = 0.f;
        for (const auto& c : axis)
          r = std::max(r, c.radius);
        return r;
      }(),
      mae.getBranches().size());
  std::printf("skeleton: %zu working points, %zu samples, %d stages, %d iterations, %.3f s%s; centring: %d passes, "
              "%.3f s; total %.3f s\n",
              s.working_points, s.samples, s.stages, s.iterations, s.skeleton_seconds,
              s.short_limb     ? " (short limb: no skeleton, the normals' axis)"
              : s.pca_fallback ? " (failed: PCA start)"
              : s.limbs > 1    ? " (forked: its limbs from the level sets)"
                               : "",
              s.centring_passes, s.centring_seconds, s.total_seconds);
  return 0;
}
