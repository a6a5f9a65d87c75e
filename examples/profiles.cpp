/**
 * \file profiles.cpp
 * \brief pcl_decoration_profiles: the rectangular surface classification and the differentiation
 *        graphs of a limb (paper §3.1-3.2, Figs. 2, 6, 11 (d)).
 *
 *   pcl_decoration_synth arm.pcd --preset arm --axis arm_axis.pcd
 *   pcl_decoration_profiles arm.pcd arm_profiles.pcd --png arm          # axis estimated
 *   pcl_decoration_profiles arm.pcd arm_profiles.pcd --axis arm_axis.pcd --ring 40 --strip 3 --png arm
 *
 * The program is a tutorial of three stages:
 *   1. the medial axis: MedialAxisEstimation, or an axis read from a PCD of AxisPoint (--axis);
 *   2. RectangularSurfaceClassification: every point's ring i, sector j, and its expanded
 *      coordinates (l, d) in its ring's u-profile and its strip's v-profile;
 *   3. DifferentiationGraphFeature: the tangent-variation angle alpha (Eq. 1) of every point in
 *      both profiles.
 * OUT gets one entry per input point, in input order: x y z ring sector u_l u_d v_l v_d alpha_u
 * alpha_v (binary PCD). With --png, PREFIX_ring<I>.png and PREFIX_strip<J>.png show the expanded
 * points of ring I and strip J over their differentiation graph (needs an X display: run under
 * xvfb-run -a where there is none).
 */

#include "tool_support.h"

#include <pcl_decoration/differentiation_graph_feature.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/point_types.h>
#include <pcl_decoration/rectangular_surface_classification.h>
#include <pcl_decoration/visualization/curve_plot.h>

#include <pcl/common/io.h>
#include <pcl/common/time.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

namespace pcl_decoration_example
{
/** \brief One output entry: the point with its classification and its angles. */
struct EIGEN_ALIGN16 ProfilePoint
{
  PCL_ADD_POINT4D;
  std::int32_t ring;
  std::int32_t sector;
  float u_l, u_d, v_l, v_d;
  float alpha_u, alpha_v;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
}  // namespace pcl_decoration_example

// clang-format off
POINT_CLOUD_REGISTER_POINT_STRUCT(pcl_decoration_example::ProfilePoint,
  (float, x, x)(float, y, y)(float, z, z)(std::int32_t, ring, ring)(std::int32_t, sector, sector)
  (float, u_l, u_l)(float, u_d, u_d)(float, v_l, v_l)(float, v_d, v_d)
  (float, alpha_u, alpha_u)(float, alpha_v, alpha_v))
// clang-format on

namespace
{
namespace tools = pcl_decoration_tools;

void
printHelp(const char* program)
{
  std::cout << "Usage: " << program << " IN OUT.pcd [options]\n"
            << "Classify a limb's points into rings and strips around its medial axis and compute\n"
            << "their differentiation graphs (paper §3.1-3.2). IN: .pcd/.ply cloud or .ply/.obj/.stl mesh.\n"
            << "OUT: binary PCD, x y z ring sector u_l u_d v_l v_d alpha_u alpha_v, input order.\n"
            << "Options:\n"
            << "  --axis AXIS.pcd   read the axis (AxisPoint PCD, e.g. pcl_decoration_synth --axis)\n"
            << "                    instead of estimating it with MedialAxisEstimation\n"
            << "  --sectors M       radial lines m (default 0: a strip about 4 point spacings wide)\n"
            << "  --spacing H       median point spacing h (default 0: estimated from the cloud)\n"
            << "  --radius R        neighbour radius in the (l, d) plane (default 0: 12 h)\n"
            << "  --signed          signed angles (+ concave, - convex) instead of the paper's [0, pi]\n"
            << "  --png PREFIX      write PREFIX_ring<I>.png and PREFIX_strip<J>.png (X display needed)\n"
            << "  --ring I          ring plotted (default: the middle ring)\n"
            << "  --strip J         strip plotted (default 0)\n"
            << "  --mesh-points N   points sampled from a mesh input (default 100000)\n"
            << "  --help            this text\n";
}

struct Options
{
  std::string in, out, axis, png;
  int sectors = 0;
  double spacing = 0., radius = 0.;
  bool signed_angle = false;
  long ring = -1, strip = 0;
  std::size_t mesh_points = 100000;
};

/** \brief A PNG of a profile's expanded points over its differentiation graph (Figs. 6, 11 (d)). */
bool
plotGraph(const pcl_decoration::DifferentiationGraph& graph, const std::string& what, const std::string& path)
{
  pcl_decoration::visualization::CurveSeries points{"expanded points", {}, {}, {{31, 119, 180}}, true};
  pcl_decoration::visualization::CurveSeries alpha{"alpha", {}, {}, {{214, 39, 40}}, false};
  for (std::size_t k = 0; k < graph.size(); ++k)
  {
    points.x.push_back(graph.l[k]);
    points.y.push_back(graph.d[k]);
    if (std::isfinite(graph.alpha[k]))
    {
      alpha.x.push_back(graph.l[k]);
      alpha.y.push_back(graph.alpha[k]);
    }
  }
  const std::vector<pcl_decoration::visualization::PlotPanel> panels{
      {"Expanded points, " + what, "l", "d", {points}},
      {"Differentiation graph, " + what + " (Eq. 1)", "l", "alpha (rad)", {alpha}}};
  return pcl_decoration::visualization::savePlot(panels, path, 1200, 800);
}
}  // namespace

int
main(int argc, char** argv)
{
  Options options;
  const int stop = tools::readCommandLine([&] {
    using Value = const std::string&;
    const tools::OptionTable table{
        {{"--signed", [&] { options.signed_angle = true; }}},
        {{"--axis", [&](Value, Value v) { options.axis = v; }},
         {"--png", [&](Value, Value v) { options.png = v; }},
         {"--sectors", [&](Value o, Value v) { options.sectors = tools::parseCount(o, v, 0); }},
         {"--spacing", [&](Value o, Value v) { options.spacing = tools::parseNumber(o, v); }},
         {"--radius", [&](Value o, Value v) { options.radius = tools::parseNumber(o, v); }},
         {"--ring", [&](Value o, Value v) { options.ring = tools::parseCount(o, v, 0); }},
         {"--strip", [&](Value o, Value v) { options.strip = tools::parseCount(o, v, 0); }},
         {"--mesh-points",
          [&](Value o, Value v) { options.mesh_points = static_cast<std::size_t>(tools::parseCount(o, v, 1)); }}},
        ""};
    if (tools::walkInOut(argc, argv, table, options.in, options.out))
    {
      printHelp(argv[0]);
      return true;
    }
    if (options.spacing < 0. || options.radius < 0.)
      throw std::invalid_argument("--spacing and --radius must not be negative");
    return false;
  });
  if (stop >= 0)
    return stop;

  // Input: any cloud (or mesh), reduced to x y z.
  pcl::PointCloud<pcl::PointXYZL> labelled;
  pcl_decoration::InputCloudInfo info;
  if (!tools::loadInput(options.in, labelled, info, "error: ", options.mesh_points))
    return 1;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(labelled, *cloud);

  // 1. The medial axis.
  pcl::StopWatch watch;
  pcl::PointCloud<pcl_decoration::AxisPoint>::Ptr axis(new pcl::PointCloud<pcl_decoration::AxisPoint>);
  if (!options.axis.empty())
  {
    pcl::PCDReader reader;
    if (reader.read(options.axis, *axis) != 0 || axis->size() < 2)
    {
      std::cerr << "error: cannot read an axis of at least two AxisPoint samples from '" << options.axis << "'\n";
      return 1;
    }
  }
  else
  {
    pcl_decoration::MedialAxisEstimation<pcl::PointXYZ> mae;
    mae.setInputCloud(cloud);
    mae.compute(*axis);
    if (axis->size() < 2)
    {
      std::cerr << "error: no usable medial axis: " << mae.getErrorMessage() << "\n";
      return 1;
    }
  }
  const double axis_seconds = watch.getTimeSeconds();

  // 2. Rings, sectors and the expanded (l, d) coordinates.
  watch.reset();
  pcl_decoration::RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  rsc.setInputCloud(cloud);
  rsc.setAxis(axis);
  rsc.setSectorCount(options.sectors);
  rsc.setPointSpacing(options.spacing);
  pcl::PointCloud<pcl_decoration::RectangularSurfacePoint> surface;
  rsc.compute(surface);
  if (surface.size() != cloud->size())
  {
    std::cerr << "error: the points cannot be classified around the axis (empty cloud or bad axis)\n";
    return 1;
  }
  const double classification_seconds = watch.getTimeSeconds();

  // 3. The differentiation graphs.
  watch.reset();
  pcl_decoration::DifferentiationGraphFeature<pcl::PointXYZ, pcl_decoration::TangentVariation> dg;
  dg.setInputCloud(cloud);
  dg.setProfiles(rsc.getProfiles());
  dg.setRadiusSearch(options.radius);
  dg.setSignedAngle(options.signed_angle);
  pcl::PointCloud<pcl_decoration::TangentVariation> alpha;
  dg.compute(alpha);
  if (alpha.size() != cloud->size())
  {
    std::cerr << "error: the differentiation graph could not be computed (no point spacing)\n";
    return 1;
  }
  const double graph_seconds = watch.getTimeSeconds();

  const long ring = options.ring >= 0 ? options.ring : static_cast<long>(rsc.getRingCount() / 2);
  if (!options.png.empty() &&
      (ring >= static_cast<long>(rsc.getRingCount()) || options.strip >= static_cast<long>(rsc.getStripCount())))
  {
    std::cerr << "error: --ring must be below " << rsc.getRingCount() << " and --strip below " << rsc.getStripCount()
              << "\n";
    return 2;
  }

  // Plots first: a failure leaves no output file.
  if (!options.png.empty())
  {
    const std::string ring_png = options.png + "_ring" + std::to_string(ring) + ".png";
    const std::string strip_png = options.png + "_strip" + std::to_string(options.strip) + ".png";
    const bool ok =
        plotGraph(dg.getRingGraph(ring), "u-profile of ring " + std::to_string(ring), ring_png) &&
        plotGraph(dg.getStripGraph(options.strip), "v-profile of strip " + std::to_string(options.strip), strip_png);
    if (!ok)
    {
      std::cerr << "error: cannot write the plots " << ring_png << ", " << strip_png << " (X display?)\n";
      return 1;
    }
    std::printf("plots: %s %s\n", ring_png.c_str(), strip_png.c_str());
  }
  // Output: the same points in the same order with their profile coordinates and angles.
  pcl::PointCloud<pcl_decoration_example::ProfilePoint> out;
  out.resize(cloud->size());
  out.width = static_cast<std::uint32_t>(cloud->size());
  out.height = 1;
  out.is_dense = false;
  for (std::size_t k = 0; k < cloud->size(); ++k)
  {
    auto& o = out[k];
    o.getVector3fMap() = (*cloud)[k].getVector3fMap();
    o.ring = surface[k].ring;
    o.sector = surface[k].sector;
    o.u_l = surface[k].u_l;
    o.u_d = surface[k].u_d;
    o.v_l = surface[k].v_l;
    o.v_d = surface[k].v_d;
    o.alpha_u = alpha[k].alpha_u;
    o.alpha_v = alpha[k].alpha_v;
  }
  if (!tools::savePCD(options.out, out))
  {
    std::cerr << "error: cannot write '" << options.out << "'\n";
    return 1;
  }

  std::printf("points %zu (unassigned %zu), axis samples %zu, rings %zu, strips %zu, spacing h %.4g, radius %.4g\n",
              cloud->size(), rsc.getUnassignedIndices().size(), axis->size(), rsc.getRingCount(), rsc.getStripCount(),
              rsc.getProfiles()->point_spacing, dg.getUsedRadius());
  std::printf("time: axis %.3f s (%s), classification %.3f s, differentiation graph %.3f s\n", axis_seconds,
              options.axis.empty() ? "estimated" : "read", classification_seconds, graph_seconds);

  return 0;
}
