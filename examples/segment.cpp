/**
 * \file segment.cpp
 * \brief pcl_decoration_segment: the end-to-end tool (docs/design.md §4). Separates the decoration of a
 *        scanned limb from its smooth body and labels its parts.
 *
 *   pcl_decoration_synth arm.pcd --preset arm
 *   pcl_decoration_segment arm.pcd arm_labels.pcd --evaluate --render arm_labels.png
 *
 * INPUT: a .pcd, .ply or text point cloud (x y z; a "label" for --evaluate) or a .ply, .obj or
 * .stl mesh (its surface is sampled first, --mesh-points). OUTPUT, in the format its extension
 * names: .pcd (binary, x y z label), .ply (binary, x y z, a colour per part and the label as the
 * float property scalar_label, which CloudCompare shows as the scalar field "label" and
 * open3d.t.io reads), .txt or .xyz (lines "x y z label"); the input's own fields (colours,
 * normals, further text columns) kept beside the label; the same points in the same order as the
 * input, label 0 for background and 1..K for the decoration parts, largest first. For a mesh
 * input a .ply OUTPUT is the mesh itself, every vertex and face labelled and coloured in the
 * input's order (transferLabelsToMesh: the nearest sample's label), its vertices' own properties
 * kept; a .pcd or text OUTPUT holds the labelled samples. Another extension, or an OUTPUT that is the INPUT file, is refused before
 * any work; the files are written all or nothing (an earlier file at a path survives a failure).
 *
 * Methods (--method): "refined", the default (SegmentationMethod::Refined: the template method,
 * then a robust B-spline base surface fitted with its detections masked, then the decoration
 * relabelled by height above that surface; beyond the paper), and "template", the paper's method
 * (SegmentationMethod::Template). Option parsing, loading and saving: tool_support.h.
 *
 * With the refined method's base surface (paper §3.4, §5):
 *   --filled FILE  the completed background as a binary .pcd, x y z label: the background points
 *                  (label 0, input order) and the points BaseSurfaceHoleFilling generated on the
 *                  base surface where decoration was removed and the scan had holes (label 1);
 *   --parts DIR    per part k (k = 1..K, as in OUTPUT): DIR/part_00k.pcd, its closed solid as points
 *                  with normals (DecorationSolid: the part's points on top, the base surface under
 *                  it, the rim), and DIR/part_00k.ply, the solid's watertight triangle mesh; for a
 *                  mesh input also DIR/part_00k_scan.ply, the part's own faces of the scan.
 * Every result is computed before any file is written; on any failure nothing is left behind.
 */

#include "parameter_options.h"
#include "tool_support.h"

#include <pcl_decoration/base_surface_hole_filling.h>
#include <pcl_decoration/chunked_decoration_segmentation.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/decoration_solid.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/mesh_labels.h>
#include <pcl_decoration/polygon_mesh_checks.h>
#include <pcl_decoration/visualization/labelled_cloud_renderer.h>

#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>
#include <pcl/common/time.h>
#include <pcl/console/print.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using pcl_decoration::DecorationSegmentationParameters;

namespace tools = pcl_decoration_tools;

struct Options
{
  std::string in, out, render, filled, parts;
  bool evaluate = false;
  /** stage names on stderr as the run goes: 1 on (--progress), 0 off (-q), -1 when stderr is a terminal */
  int progress = -1;
  std::size_t mesh_points = 100000;
  /** most points of one run; a cloud with more is segmented in slabs (0: always one run) */
  std::size_t chunk_points = 0;
  bool heights = false;  ///< --heights: each point's height above the base surface in OUTPUT
  DecorationSegmentationParameters parameters;
};

void
printHelp(const char* program)
{
  std::cout << "Usage: " << program << " INPUT OUTPUT [options]\n"
            << "Separate the decoration of a scanned limb from its body (paper §3, docs/design.md §4).\n"
            << "INPUT: .pcd/.ply/.txt/.xyz point cloud or .ply/.obj/.stl mesh. OUTPUT by its extension: .pcd\n"
            << "(x y z label), .ply (x y z, colour, scalar_label: CloudCompare, MeshLab, Open3D), .txt/.xyz\n"
            << "(x y z label lines), the input's own fields (colours, normals, columns) kept; input order;\n"
            << "label 0 background, 1..K decoration parts, largest first. A mesh INPUT with a .ply OUTPUT gives\n"
            << "the mesh back, each vertex and face labelled and coloured. Lengths 0 = derived from the\n"
            << "cloud (h = median point spacing, R = limb radius), so defaults work in m, cm and mm.\n"
            << "General:\n"
            << "  --evaluate                  compare with the input's label field, print one JSON line\n"
            << "  --render PNG                picture of the result (needs X: run under xvfb-run -a)\n"
            << "  --mesh-points N             points sampled from a mesh input (default 100000)\n"
            << "  --chunk-points N            a cloud of more than N finite points (N >= 1000) is segmented in\n"
            << "                              slabs across the limb, each run at most N points and 1 R wider than\n"
            << "                              its slab on each side, the seams merged (ChunkedDecorationSegmentation;\n"
            << "                              no --filled or --parts then); 8000000 keeps a run near 2 GB (default\n"
            << "                              0: one run)\n"
            << "  --heights                   OUTPUT also holds each point's height above its limb's base surface\n"
            << "                              (--method refined; a float field \"height\" in .pcd and .ply, a last\n"
            << "                              column in .txt/.xyz; NaN where a point has none; on a mesh OUTPUT\n"
            << "                              each vertex's, from the sample its label comes from)\n"
            << "  --progress, -q              each stage's name and the time on stderr as it starts (default: when\n"
            << "                              stderr is a terminal), or none (-q, --quiet)\n"
            << "  --filled FILE               the completed background (--method refined): binary .pcd, x y z\n"
            << "                              label, label 0 the background points (input order), 1 the points\n"
            << "                              generated on the base surface where decoration was removed or the\n"
            << "                              scan had holes\n"
            << "  --parts DIR                 per part k (--method refined): DIR/part_00k.pcd, its closed solid\n"
            << "                              as points with normals (part on top, base surface under it, the\n"
            << "                              rim), and DIR/part_00k.ply, the solid's watertight triangle mesh\n"
            << "                              (DIR is created); for a mesh INPUT also DIR/part_00k_scan.ply, the\n"
            << "                              part's own faces\n"
            << "  --help                      this text\n"
            << "Pipeline (DecorationSegmentationPipeline: classification, graphs, modification, parts):\n";
  tools::printOptions<pcl_decoration::DecorationSegmentationParameters>(std::cout, "--");
  std::cout << "Medial axis (MedialAxisEstimation):\n";
  tools::printOptions<pcl_decoration::MedialAxisParameters>(std::cout, "--axis-");
  std::cout << "Template segmentation (TemplateDecorationSegmentation):\n";
  tools::printOptions<pcl_decoration::TemplateSegmentationParameters>(std::cout, "--");
  std::cout << "Base surface (BSplineSurfaceFitting; --method refined):\n";
  tools::printOptions<pcl_decoration::BSplineSurfaceParameters>(std::cout, "--");
  std::cout << "Height refinement (HeightRefinement; --method refined):\n";
  tools::printOptions<pcl_decoration::HeightRefinementParameters>(std::cout, "--");
}

Options
parseOptions(int argc, char** argv, bool& help)
{
  Options options;
  auto& p = options.parameters;
  tools::OptionTable table;
  table.switches = {{"--evaluate", [&] { options.evaluate = true; }},
                    {"--progress", [&] { options.progress = 1; }},
                    {"--heights", [&] { options.heights = true; }},
                    {"-q", [&] { options.progress = 0; }},
                    {"--quiet", [&] { options.progress = 0; }}};
  table.values = {{"--render", [&](const std::string&, const std::string& v) { options.render = v; }},
                  {"--filled", [&](const std::string&, const std::string& v) { options.filled = v; }},
                  {"--parts", [&](const std::string&, const std::string& v) { options.parts = v; }},
                  {"--mesh-points", [&](const std::string& arg,
                                        const std::string& v) { options.mesh_points = tools::parseCount(arg, v, 1); }},
                  {"--chunk-points", [&](const std::string& arg, const std::string& v) {
                     options.chunk_points = static_cast<std::size_t>(tools::parseCount(arg, v, 0));
                     if (options.chunk_points > 0 && options.chunk_points < 1000)
                       throw std::invalid_argument(arg + " must be 0 or at least 1000, not '" + v + "'");
                   }}};
  tools::addOptions(table, "--", p);
  tools::addOptions(table, "--axis-", p.axis);
  tools::addOptions(table, "--", p.segmentation);
  tools::addOptions(table, "--", p.base_surface);
  tools::addOptions(table, "--", p.refinement);
  std::vector<std::string> positional;
  help = tools::walkOptions(argc, argv, table, positional);
  if (help)
    return options;
  if (positional.size() != 2)
    throw std::invalid_argument("expected INPUT and OUTPUT (see --help)");
  options.in = positional[0];
  options.out = positional[1];
  tools::requireLabelledFormat("OUTPUT", options.out);
  tools::requireOtherFile(options.out, options.in);
  if (!options.filled.empty())
  {
    tools::requireLabelledFormat("--filled", options.filled);
    tools::requireOtherFile(options.filled, options.in);
    if (options.filled == options.out || tools::sameFile(options.filled, options.out))
      throw std::invalid_argument("--filled and OUTPUT name the same file '" + options.out + "'");
  }
  if ((!options.filled.empty() || !options.parts.empty() || options.heights) &&
      p.method != pcl_decoration::SegmentationMethod::Refined)
    throw std::invalid_argument("--filled, --parts and --heights need the base surface of --method refined");
  return options;
}

/** \brief One part's solid. */
struct Solid
{
  pcl::PointCloud<pcl::PointNormal> points;
  pcl::PolygonMesh mesh;
};

/** \brief The completed background: background points (label 0), then the ones generated on each
 *  limb's base surface (label 1, DecorationSegmentationPipeline::fillHoles). False, with a one-line
 *  error on stderr, when the filling fails. */
bool
fillBackground(pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ>& pipeline,
               pcl::PointCloud<pcl::PointXYZL>& filled)
{
  pcl::PointCloud<pcl::PointNormal> generated;
  pipeline.fillHoles(generated);
  if (!pipeline.getErrorMessage().empty())
  {
    std::cerr << "error: hole filling: " << pipeline.getErrorMessage() << "\n";
    return false;
  }
  const pcl::IndicesPtr background = pipeline.getBackground();
  filled = pcl_decoration::completedBackground(*pipeline.getInputCloud(), *background, generated);
  std::printf("filled: %zu background points, %zu generated on the base surface\n", background->size(),
              generated.size());
  return true;
}

/** \brief The solid of every part, on its limb's base surface (DecorationSegmentationPipeline::
 *  computeSolid). False, with a one-line error on stderr, when one fails. */
bool
partSolids(pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ>& pipeline, std::vector<Solid>& solids)
{
  const std::vector<pcl::PointIndices>& parts = pipeline.getParts();
  solids.assign(parts.size(), Solid());
  for (std::size_t p = 0; p < parts.size(); ++p)
  {
    pipeline.computeSolid(p, solids[p].points, solids[p].mesh);
    if (!pipeline.getErrorMessage().empty())
    {
      std::cerr << "error: solid: " << pipeline.getErrorMessage() << "\n";
      return false;
    }
    const pcl_decoration::MeshTopology topology = pcl_decoration::checkClosedSurface(solids[p].mesh);
    std::printf("part %zu: %zu points; solid %zu points, %zu triangles, %s, volume %.6g\n", p + 1,
                parts[p].indices.size(), solids[p].points.size(), solids[p].mesh.polygons.size(),
                topology.closed() ? "closed" : "NOT closed", pcl_decoration::meshVolume(solids[p].mesh));
  }
  return true;
}

/** \brief Writes the files (OUTPUT and --filled in the formats their extensions name, --parts;
 *  OUTPUT with the input cloud's own \a fields beside the label and, when not null, the \a heights; a
 *  mesh input's \a mesh labelled),
 *  all or nothing: on a failure no file is renamed over an earlier one, the parts folder goes when
 *  it was made here, and the file is named in one line on stderr. */
bool
writeOutputs(const Options& options, const pcl::PointCloud<pcl::PointXYZL>& output, const pcl::PCLPointCloud2* fields,
             const std::vector<float>* heights, const tools::LabelledMesh* mesh,
             const pcl::PointCloud<pcl::PointXYZL>& filled, const std::vector<Solid>& solids)
{
  tools::StagedOutputs out;
  std::string failed;
  bool made_folder = false;
  const bool mesh_out = mesh && tools::labelledFormat(options.out) == tools::LabelledFormat::Ply;
  if (mesh_out &&
      !out.stage(options.out, [&](const std::string& file) { return tools::writeLabelledMesh(file, *mesh); }))
    failed = options.out;
  else if (!mesh_out && !tools::stageLabelled(out, options.out, output, fields, heights))
    failed = options.out;
  else if (!options.filled.empty() && !tools::stageLabelled(out, options.filled, filled))
    failed = options.filled;
  else if (!options.parts.empty())
  {
    std::error_code ec;
    if (!std::filesystem::is_directory(options.parts, ec))
    {
      made_folder = std::filesystem::create_directories(options.parts, ec);
      if (!made_folder)
        failed = options.parts;
    }
    for (std::size_t p = 0; p < solids.size() && failed.empty(); ++p)
    {
      char name[32];
      std::snprintf(name, sizeof(name), "part_%03zu", p + 1);
      const std::string base = (std::filesystem::path(options.parts) / name).string();
      if (!out.stage(base + ".pcd", [&](const std::string& file) { return tools::writePCD(file, solids[p].points); }))
        failed = base + ".pcd";
      else if (!out.stage(base + ".ply", [&](const std::string& file) {
                 return pcl::io::savePLYFileBinary(file, solids[p].mesh) == 0;
               }))
        failed = base + ".ply";
      else if (mesh && !out.stage(base + "_scan.ply", [&](const std::string& file) {
                 return tools::writeLabelledMesh(file, tools::meshPart(*mesh, static_cast<std::uint32_t>(p + 1)));
               }))
        failed = base + "_scan.ply";
    }
  }
  if (failed.empty() && !out.commit())
    failed = options.out;
  if (failed.empty())
    return true;
  out.discard();
  std::error_code ec;
  if (made_folder)
    std::filesystem::remove(options.parts, ec);
  std::cerr << "error: cannot write '" << failed << "'\n";
  return false;
}
}  // namespace

int
main(int argc, char** argv)
{
  Options options;
  const int stop = tools::readCommandLine([&] {
    bool help = false;
    options = parseOptions(argc, argv, help);
    if (help)
    {
      printHelp(argv[0]);
      return true;
    }
    return false;
  });
  if (stop >= 0)
    return stop;

  pcl::PointCloud<pcl::PointXYZL> input;
  pcl_decoration::InputCloudInfo info;
  if (!tools::loadInput(options.in, input, info, "error: ", options.mesh_points))
    return 1;
  if (options.evaluate && !info.has_label)
  {
    std::cerr << "error: --evaluate needs a label field in '" << options.in << "'\n";
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(input, *cloud);

  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(cloud);
  pipeline.setParameters(options.parameters);
  const pcl::StopWatch clock;
  const bool progress = options.progress == 1 || (options.progress < 0 && ::isatty(STDERR_FILENO));
  const auto report = [&clock, progress](const std::string& stage) {
    if (progress)
      std::fprintf(stderr, "[%7.2f s] %s\n", clock.getTimeSeconds(), stage.c_str());
  };
  pipeline.setProgressCallback(report);
  std::vector<pcl::PointIndices> parts;
  // Slabs only when the cloud exceeds --chunk-points (ChunkedDecorationSegmentation runs a cloud
  // that fits as the pipeline would, but the pipeline's own results are printed below).
  const std::size_t finite = static_cast<std::size_t>(
      std::count_if(cloud->begin(), cloud->end(), [](const pcl::PointXYZ& q) { return pcl::isFinite(q); }));
  const bool in_slabs = options.chunk_points > 0 && finite > options.chunk_points;
  pcl_decoration::ChunkedDecorationSegmentation<pcl::PointXYZ> chunked;
  if (in_slabs)
  {
    if (!options.filled.empty() || !options.parts.empty() || options.heights)
    {
      std::cerr << "error: --filled, --parts and --heights need one run: the cloud's " << finite
                << " finite points exceed --chunk-points " << options.chunk_points << "\n";
      return 1;
    }
    chunked.setInputCloud(cloud);
    chunked.setPipelineParameters(options.parameters);
    pcl_decoration::ChunkParameters chunking;
    chunking.max_chunk_points = options.chunk_points;
    chunked.setParameters(chunking);
    chunked.setProgressCallback(report);
    chunked.segment(parts);
  }
  else
    pipeline.segment(parts);
  const std::string& error = in_slabs ? chunked.getErrorMessage() : pipeline.getErrorMessage();
  if (!error.empty())
  {
    std::cerr << "error: " << error << "\n";
    return 1;
  }
  const std::vector<std::uint32_t> labels = pcl_decoration::partLabels(parts, cloud->size());

  pcl::PointCloud<pcl::PointXYZL> output;
  pcl::copyPointCloud(*cloud, output);
  for (std::size_t k = 0; k < output.size(); ++k)
    output[k].label = labels[k];

  // The filled background and the solids (--method refined), before any file is written.
  pcl::PointCloud<pcl::PointXYZL> filled;
  std::vector<Solid> solids;
  if (!options.filled.empty())
  {
    report("hole filling");
    if (!fillBackground(pipeline, filled))
      return 1;
  }
  if (!options.parts.empty())
  {
    report("solids");
    if (!partSolids(pipeline, solids))
      return 1;
  }

  // The picture first: a failure leaves no output file.
  if (!options.render.empty() && !pcl_decoration::visualization::renderLabelledCloud(output, options.render))
  {
    std::cerr << "error: cannot render '" << options.render << "' (no X display? run under xvfb-run -a)\n";
    return 1;
  }
  // --heights: every point's height (NaN where it has none, also were the pipeline to give none).
  std::vector<float> heights;
  if (options.heights)
  {
    heights = pipeline.getHeights();
    if (heights.size() != output.size())
      heights.assign(output.size(), std::numeric_limits<float>::quiet_NaN());
  }
  // A mesh input: its own vertices and faces labelled (OUTPUT .ply, and each part's faces in --parts).
  std::optional<tools::LabelledMesh> mesh;
  if (info.mesh)
  {
    pcl_decoration::MeshLabels mesh_labels;
    if (!pcl_decoration::transferLabelsToMesh(*info.mesh, output, mesh_labels))
    {
      std::cerr << "error: cannot carry the labels to the mesh of '" << options.in << "'\n";
      return 1;
    }
    mesh = tools::labelledMesh(*info.mesh, std::move(mesh_labels), options.heights ? &heights : nullptr);
  }
  report("writing " + options.out);
  if (!writeOutputs(options, output, info.fields.get(), options.heights ? &heights : nullptr, mesh ? &*mesh : nullptr,
                    filled, solids))
    return 1;

  std::size_t decoration = 0;
  for (const auto& part : parts)
    decoration += part.indices.size();
  if (in_slabs)
  {
    const Eigen::Vector3d& d = chunked.getDirection();
    std::printf("points %zu%s, decoration %zu in %zu parts; %zu slabs across (%.3f, %.3f, %.3f), overlap %.4g "
                "(%.3g R, R %.4g)\n",
                cloud->size(), info.from_mesh ? " (sampled from the mesh)" : "", decoration, parts.size(),
                chunked.getChunks().size(), d.x(), d.y(), d.z(), chunked.getParameters().overlap * chunked.getRadius(),
                chunked.getParameters().overlap, chunked.getRadius());
    double total = 0.;
    for (std::size_t c = 0; c < chunked.getChunks().size(); ++c)
    {
      const pcl_decoration::SegmentationChunk& chunk = chunked.getChunks()[c];
      std::printf("slab %zu: %zu points of its own, %zu in the run, %zu parts, %.3f s\n", c + 1, chunk.own_points,
                  chunk.run_points, chunk.part_count, chunk.seconds);
      total += chunk.seconds;
    }
    std::printf("time: runs %.3f s\n", total);
  }
  else
  {
    const auto& tds = pipeline.getTemplateSegmentation().getScale();
    std::printf("points %zu%s, decoration %zu in %zu parts; h %.4g, graph radius %.4g, levels %.3f (rings) %.3f "
                "(strips), axis samples %zu\n",
                cloud->size(), info.from_mesh ? " (sampled from the mesh)" : "", decoration, parts.size(),
                pipeline.getPointSpacing(), tds.radius, tds.ring_level, tds.strip_level, pipeline.getAxis().size());
    const auto& t = pipeline.getTimings();
    std::printf("time: axis %.3f s, classification %.3f s, graph %.3f s, template %.3f s, base surface %.3f s, "
                "refinement %.3f s, SOR %.3f s, clusters %.3f s, total %.3f s\n",
                t.axis, t.classification, t.graph, t.segmentation, t.base_surface, t.refinement, t.modification,
                t.clustering, t.total);
  }
  if (mesh)
  {
    const auto decorated = [](const std::vector<std::uint32_t>& labels) {
      return std::count_if(labels.begin(), labels.end(), [](std::uint32_t l) { return l != 0; });
    };
    std::printf("mesh: %zu vertices (%td decoration), %zu faces (%td decoration)%s\n", mesh->vertices.size(),
                decorated(mesh->labels.vertices), mesh->polygons.size(), decorated(mesh->labels.faces),
                tools::labelledFormat(options.out) == tools::LabelledFormat::Ply ? ", written as OUTPUT"
                                                                                 : "; OUTPUT holds the samples");
  }
  if (options.evaluate)
  {
    std::vector<std::uint32_t> truth(input.size());
    for (std::size_t k = 0; k < input.size(); ++k)
      truth[k] = input[k].label;
    std::printf("%s\n", pcl_decoration::evaluateLabels(truth, labels).toJson().c_str());
  }
  return 0;
}
