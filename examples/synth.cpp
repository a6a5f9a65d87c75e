/**
 * \file synth.cpp
 * \brief pcl_decoration_synth: write a labelled synthetic decorated limb (docs/design.md §5).
 *
 * The project's test data come from pcl_decoration::SyntheticLimb: a bent tube of varying,
 * possibly elliptic section, decorated with bevelled bands (bracelets), branched strands (cords)
 * and rows of beads, scanned with noise, uneven density, a second overlapping pass, holes and
 * stray points. Every point carries its ground-truth label (0 background, k decoration part k),
 * so the output can be fed to any segmentation and scored against itself:
 *
 *   pcl_decoration_synth arm.pcd --preset arm --axis arm_axis.pcd
 *   pcl_decoration_segment arm.pcd arm_labels.pcd ...      # the label field is the ground truth
 *
 * The program is a tutorial of the generator's API in four steps:
 *   1. pick a preset's parameters (SyntheticLimbParameters::preset) and override a few;
 *   2. build the limb (SyntheticLimb; throws std::invalid_argument on nonsense parameters);
 *   3. generate() the labelled cloud, centreline() the true axis with frames and radius;
 *   4. write them, all or nothing: the cloud in the format its extension names (.pcd, .ply with
 *      scalar_label, .txt / .xyz; tool_support.h), the axis as an AxisPoint PCD.
 * With --report it also prints the point count per label and the labelling floor: the error
 * ratio of labelling each noisy point with the label of its nearest true-surface point, the
 * best a segmentation can expect on this cloud.
 *
 * With --graft MESH the body is a real bare limb instead of a tube (pcl_decoration::LimbGraft):
 * the same kinds of decoration are laid around the mesh's own medial axis, away from its ends,
 * and the surface is displaced along its normals; --plain samples the bare limb (every label 0).
 * The floor is printed always (its dense noiseless sample is the graft's only true surface):
 *
 *   pcl_decoration_synth arm_graft.pcd --graft ../shared/data/real/plain/dancinggirl_arm.ply
 */

#include "tool_support.h"

#include <pcl_decoration/io.h>
#include <pcl_decoration/limb_graft.h>
#include <pcl_decoration/synthetic_limb.h>

#include <pcl/console/print.h>

#include <pcl/common/time.h>

#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

namespace
{
namespace tools = pcl_decoration_tools;

void
printHelp(const char* program)
{
  std::cout
      << "Usage: " << program << " OUT.pcd [options]\n"
      << "Write a labelled synthetic decorated limb (x y z label; .pcd, .ply or .txt / .xyz by OUT's extension).\n"
      << "Options:\n"
      << "  --preset NAME     arm | thin_bands | beads | elliptic | plain | fork (default arm)\n"
      << "                    fork: a Y (8 R limb, 5 R branch of radius 0.7 R at 45 degrees, a band on each,\n"
      << "                    a cord and a bead row near the junction); --axis writes the main limb's axis\n"
      << "  --points N        surface points (default: the preset's, 90000)\n"
      << "  --seed S          random seed, unsigned 32-bit (default 1)\n"
      << "  --units U         m | cm | mm (default cm; the limb's radius is 4 cm)\n"
      << "  --noise X         Gaussian noise in limb-radius units (default: the preset's, 0.01)\n"
      << "  --axis AXIS.pcd   also write the true centreline (AxisPoint: x y z, frames, radius)\n"
      << "  --report          print points per label, the bounding box and the labelling floor\n"
      << "  --graft MESH      decorate a bare real limb (a .ply triangle mesh) instead of a tube: two bands\n"
      << "                    (one plain, one open and ornamented), a helical cord and a ring of beads around\n"
      << "                    its own medial axis, at least 1 R from its ends; coordinates in the mesh's units;\n"
      << "                    prints the labelling floor (default 100000 points, noise 0.005 R)\n"
      << "  --plain           with --graft: the bare limb, sampled with noise, every label 0\n"
      << "  --list-presets    print the preset names and exit\n"
      << "  --help            this text\n";
}

/** \brief Writes the labelled cloud (in the format its extension names) and, when \a axis_output is
 *  given, the axis (PCD), all or nothing; throws std::runtime_error naming the file that failed. */
void
writeCloudAndAxis(const std::string& output, const pcl::PointCloud<pcl::PointXYZL>& cloud,
                  const std::string& axis_output, const pcl::PointCloud<pcl_decoration::AxisPoint>& axis)
{
  tools::StagedOutputs out;
  if (!tools::stageLabelled(out, output, cloud))
    throw std::runtime_error("cannot write " + output);
  if (!axis_output.empty() &&
      !out.stage(axis_output, [&](const std::string& file) { return tools::writePCD(file, axis); }))
    throw std::runtime_error("cannot write " + axis_output);
  if (!out.commit())
    throw std::runtime_error("cannot write " + output);
}

/** \brief Points per label, the bounding box. */
void
printLabelCounts(const pcl::PointCloud<pcl::PointXYZL>& cloud, const pcl_decoration::SyntheticLimb* limb)
{
  std::map<std::uint32_t, std::size_t> counts;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const pcl::PointXYZL& p : cloud)
  {
    ++counts[p.label];
    lo = lo.cwiseMin(p.getVector3fMap());
    hi = hi.cwiseMax(p.getVector3fMap());
  }
  for (const auto& [label, count] : counts)
    std::cout << "label " << label << ": " << count << " points, fraction " << double(count) / cloud.size()
              << (limb && label > 0 ? ", analytic " + std::to_string(limb->labelArea(label) / limb->totalArea()) : "")
              << "\n";
  std::cout << "bounding box: [" << lo.transpose() << "] - [" << hi.transpose() << "]\n";
}

/** \brief --graft: the bare mesh, decorated (or --plain), sampled, written; the floor printed. */
int
writeGraft(const std::string& output, const std::string& axis_output, const std::string& mesh_path,
           const pcl_decoration::LimbGraftParameters& parameters, bool report)
{
  try
  {
    pcl::PolygonMesh mesh;
    std::string error;
    if (!pcl_decoration::loadInputMesh(mesh_path, mesh, error))
      throw std::runtime_error(error);
    // The axis estimation's own PCL_ERROR would be a second line: the exception says it all.
    const pcl::console::VERBOSITY_LEVEL verbosity = pcl::console::getVerbosityLevel();
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    pcl::StopWatch watch;
    std::unique_ptr<pcl_decoration::LimbGraft> graft;
    try
    {
      graft = std::make_unique<pcl_decoration::LimbGraft>(mesh, parameters);
    }
    catch (const std::exception& e)
    {
      pcl::console::setVerbosityLevel(verbosity);
      throw std::runtime_error(mesh_path + ": " + e.what());
    }
    pcl::console::setVerbosityLevel(verbosity);
    pcl::PointCloud<pcl::PointXYZL> cloud;
    graft->generate(cloud);
    const double generate_seconds = watch.getTimeSeconds();
    watch.reset();
    const double floor = graft->labellingFloor(cloud);
    const double floor_seconds = watch.getTimeSeconds();

    writeCloudAndAxis(output, cloud, axis_output, graft->axis());
    const Eigen::Vector2d span = graft->decoratedSpan();
    std::cout << "wrote " << cloud.size() << " points (" << graft->partCount() << " decoration parts grafted on "
              << mesh_path << ", mean radius R " << graft->meanRadius() << ", decorated span " << span.x() << " - "
              << span.y() << " along the axis) to " << output << " in " << generate_seconds << " s\n";
    if (report)
      printLabelCounts(cloud, nullptr);
    std::cout << "labelling floor (U_N + O_N) / N = " << floor << " (" << floor_seconds << " s)\n";
  }
  catch (const std::exception& e)
  {
    std::cerr << "pcl_decoration_synth: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}

bool
endsWith(const std::string& s, const std::string& tail)
{
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
}  // namespace

int
main(int argc, char** argv)
{
  std::string output, axis_output, preset = "arm", units;
  bool report = false, plain = false;
  pcl_decoration::SyntheticLimbParameters parameters;
  pcl_decoration::LimbGraftParameters graft;
  std::string graft_mesh;
  try
  {
    // 1. Parameters: a preset, then the command line's overrides.
    std::map<std::string, std::string> values;
    for (int i = 1; i < argc; ++i)
    {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h")
      {
        printHelp(argv[0]);
        return 0;
      }
      if (arg == "--list-presets")
      {
        for (const std::string& name : pcl_decoration::SyntheticLimbParameters::presetNames())
          std::cout << name << "\n";
        return 0;
      }
      if (arg == "--report")
        report = true;
      else if (arg == "--plain")
        plain = true;
      else if (arg == "--preset" || arg == "--points" || arg == "--seed" || arg == "--units" || arg == "--noise" ||
               arg == "--axis" || arg == "--graft")
      {
        if (i + 1 >= argc)
          throw std::invalid_argument(arg + " needs a value");
        values[arg] = argv[++i];
      }
      else if (arg.size() > 1 && arg[0] == '-')
        throw std::invalid_argument("unknown option " + arg + " (see --help)");
      else if (output.empty())
        output = arg;
      else
        throw std::invalid_argument("more than one output file: " + arg);
    }
    if (output.empty())
      throw std::invalid_argument("no output file given (see --help)");
    tools::requireLabelledFormat("the output file", output);
    if (values.count("--graft"))
    {
      graft_mesh = values["--graft"];
      for (const char* option : {"--preset", "--units"})
        if (values.count(option))
          throw std::invalid_argument(std::string(option) +
                                      " does not go with --graft (the mesh is the limb, in its own units)");
      graft = plain ? pcl_decoration::LimbGraftParameters::plain() : pcl_decoration::LimbGraftParameters::standard();
    }
    else if (plain)
      throw std::invalid_argument("--plain needs --graft MESH (a plain synthetic tube: --preset plain)");
    if (values.count("--preset"))
      preset = values["--preset"];
    parameters = pcl_decoration::SyntheticLimbParameters::preset(preset);
    if (values.count("--points"))
      parameters.point_count = graft.point_count = tools::parseWhole("--points", values["--points"], 1, 100000000ull);
    if (values.count("--seed"))
      parameters.seed = graft.seed =
          static_cast<std::uint32_t>(tools::parseWhole("--seed", values["--seed"], 0, 4294967295ull));
    if (values.count("--units"))
      parameters.units = values["--units"];
    if (values.count("--noise"))
    {
      parameters.noise = graft.noise = tools::parseNumber("--noise", values["--noise"]);
      if (parameters.noise < 0.)
        throw std::invalid_argument("--noise must not be negative");
    }
    if (values.count("--axis"))
    {
      axis_output = values["--axis"];
      if (!endsWith(axis_output, ".pcd"))
        throw std::invalid_argument("the axis file must end in .pcd: " + axis_output);
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "pcl_decoration_synth: " << e.what() << std::endl;
    return 1;
  }

  if (!graft_mesh.empty())
    return writeGraft(output, axis_output, graft_mesh, graft, report);

  try
  {
    // 2. The limb (validates the parameters).
    const pcl_decoration::SyntheticLimb limb(parameters);

    // 3. The labelled cloud and the true centreline.
    pcl::StopWatch watch;
    pcl::PointCloud<pcl::PointXYZL> cloud;
    limb.generate(cloud);
    const double generate_seconds = watch.getTimeSeconds();
    pcl::PointCloud<pcl_decoration::AxisPoint> axis;
    limb.centreline(axis);

    // 4. The files, all or nothing.
    writeCloudAndAxis(output, cloud, axis_output, axis);
    std::cout << "wrote " << cloud.size() << " points (" << limb.partCount() << " decoration parts, preset " << preset
              << ", units " << parameters.units << ") to " << output << " in " << generate_seconds << " s\n";

    if (report)
    {
      printLabelCounts(cloud, &limb);
      watch.reset();
      const double floor = limb.labellingFloor(cloud);
      std::cout << "labelling floor (U_N + O_N) / N = " << floor << " (" << watch.getTimeSeconds() << " s)\n";
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "pcl_decoration_synth: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
