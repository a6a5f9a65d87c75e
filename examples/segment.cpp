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
using tools::parseCount;
using tools::parseNumber;

double
parseNonNegative(const std::string& option, const std::string& text)
{
  const double value = parseNumber(option, text);
  if (value < 0.)
    throw std::invalid_argument(option + " must not be negative, not '" + text + "'");
  return value;
}

/** \brief The segmentation methods. */
pcl_decoration::SegmentationMethod
parseMethod(const std::string& text)
{
  if (text == "refined")
    return pcl_decoration::SegmentationMethod::Refined;
  if (text == "template")
    return pcl_decoration::SegmentationMethod::Template;
  throw std::invalid_argument("--method must be 'refined' or 'template', not '" + text + "'");
}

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
  const DecorationSegmentationParameters d;
  const auto& t = d.segmentation;
  const auto& b = d.base_surface;
  const auto& r = d.refinement;
  std::cout
      << "Usage: " << program << " INPUT OUTPUT [options]\n"
      << "Separate the decoration of a scanned limb from its body (paper §3, docs/design.md §4).\n"
      << "INPUT: .pcd/.ply/.txt/.xyz point cloud or .ply/.obj/.stl mesh. OUTPUT by its extension: .pcd\n"
      << "(x y z label), .ply (x y z, colour, scalar_label: CloudCompare, MeshLab, Open3D), .txt/.xyz\n"
      << "(x y z label lines), the input's own fields (colours, normals, columns) kept; input order;\n"
      << "label 0 background, 1..K decoration parts, largest first. A mesh INPUT with a .ply OUTPUT gives\n"
      << "the mesh back, each vertex and face labelled and coloured. Lengths 0 = derived from the\n"
      << "cloud (h = median point spacing, R = limb radius), so defaults work in m, cm and mm.\n"
      << "General:\n"
      << "  --method NAME           refined (template, base surface, height refinement; beyond the\n"
      << "                          paper) | template (the paper's method) (default refined)\n"
      << "  --evaluate              compare with the input's label field, print one JSON line\n"
      << "  --render PNG            picture of the result (needs X: run under xvfb-run -a)\n"
      << "  --mesh-points N         points sampled from a mesh input (default 100000)\n"
      << "  --chunk-points N        a cloud of more than N finite points (N >= 1000) is segmented in slabs\n"
      << "                          across the limb, each run at most N points and 1 R wider than its slab on\n"
      << "                          each side, the seams merged (ChunkedDecorationSegmentation; no --filled or\n"
      << "                          --parts then); 8000000 keeps a run near 2 GB (default 0: one run)\n"
      << "  --heights               OUTPUT also holds each point's height above its limb's base surface\n"
      << "                          (--method refined; a float field \"height\" in .pcd and .ply, a last\n"
      << "                          column in .txt/.xyz; NaN where a point has none; on a mesh OUTPUT\n"
      << "                          each vertex's, from the sample its label comes from)\n"
      << "  --progress, -q          each stage's name and the time on stderr as it starts (default: when\n"
      << "                          stderr is a terminal), or none (-q, --quiet)\n"
      << "  --filled FILE           the completed background (--method refined): binary .pcd, x y z label,\n"
      << "                          label 0 the background points (input order), 1 the points generated on\n"
      << "                          the base surface where decoration was removed or the scan had holes\n"
      << "  --parts DIR             per part k (--method refined): DIR/part_00k.pcd, its closed solid as\n"
      << "                          points with normals (part on top, base surface under it, the rim), and\n"
      << "                          DIR/part_00k.ply, the solid's watertight triangle mesh (DIR is created);\n"
      << "                          for a mesh INPUT also DIR/part_00k_scan.ply, the part's own faces\n"
      << "Medial axis (MedialAxisEstimation):\n"
      << "  --axis-method M         centred | l1 | pca (default centred)\n"
      << "  --axis-step S           arc length between axis samples (default 0: 0.1 R)\n"
      << "  --axis-frame-neighbours K   normals averaged for N_i (default " << d.axis.frame_neighbours << ")\n"
      << "  --axis-working-points N     voxel-evened copy for the skeleton (default " << d.axis.working_point_count
      << ")\n"
      << "  --axis-min-elongation E     smallest PCA eigenvalue ratio (default " << d.axis.min_elongation << ")\n"
      << "  --axis-samples N            skeleton samples (default " << d.axis.sample_count << ")\n"
      << "  --axis-repulsion MU         skeleton repulsion (default " << d.axis.repulsion << ")\n"
      << "  --axis-h0 H                 skeleton initial neighbourhood (default 0: 2 d_bb / cbrt|Q|)\n"
      << "  --axis-growth G             h growth per stage, fraction of h0 (default " << d.axis.neighbourhood_growth
      << ")\n"
      << "  --axis-linearity S          skeleton sigma threshold (default " << d.axis.linearity << ")\n"
      << "  --axis-linear-fraction F    fraction of linear samples that stops it (default " << d.axis.linear_fraction
      << ")\n"
      << "  --axis-max-stages N         skeleton stages (default " << d.axis.max_stages << ")\n"
      << "  --axis-max-iterations N     skeleton iterations per stage (default " << d.axis.max_iterations << ")\n"
      << "  --axis-twig-length L        twigs pruned at forks (default 0: 2 R)\n"
      << "  --axis-centring-passes N    cross-section centring passes (default " << d.axis.centring_passes << ")\n"
      << "  --axis-slab T               centring slab thickness (default 0: 0.5 R, a short\n"
         "                              limb's length / 8; at least axis length * 100 / N)\n"
      << "  --axis-bandwidth B          centring smoothing bandwidth (default 0: R)\n"
      << "  --axis-end-percentile P     percentile the free ends reach (default " << d.axis.end_percentile << ")\n"
      << "  --axis-trim T               centring trim, robust deviations (default " << d.axis.trim_threshold << ")\n"
      << "  --axis-no-angular-weighting centring without inverse angular density weights\n"
      << "  --axis-fork-margin L        length next to a fork left unrefined (default 0: 2 R)\n"
      << "Rectangular surfaces and differentiation graph:\n"
      << "  --sectors M             radial lines m (default 0: strips about 4 h wide)\n"
      << "  --spacing H             median point spacing h (default 0: estimated)\n"
      << "  --graph-radius R        neighbour radius of the graph (default 0: 12 h)\n"
      << "  --template-sample N     refined: the template stages see at most N points, a uniform\n"
      << "                          sample (default " << d.template_sample << "; 0: all)\n"
      << "Template segmentation (TemplateDecorationSegmentation):\n"
      << "  --threshold T           smallest similarity mu_k of a start/end (default " << t.threshold << ")\n"
      << "  --rule R                foot-top | literal (default foot-top: a concave foot next to a\n"
      << "                          convex top; literal: both edges of every concave area)\n"
      << "  --extend-to-minimum     extend start and end to the nearest E_min (paper §3.4; default off)\n"
      << "  --level L               smallest bend |alpha| in radians (default 0: from the noise)\n"
      << "  --level-sigmas K        default level = K robust deviations of alpha (default " << t.level_sigmas << ")\n"
      << "  --min-level L           default level at least L radians (default " << t.min_level << ")\n"
      << "  --min-step D            smallest level difference across an edge (default 0: 1.5 h)\n"
      << "  --ramp-half-width A     standard form a (default 0: 2 h)\n"
      << "  --window-half-width B   standard form b (default 0: a + 2 r)\n"
      << "  --step-height D         standard form d_l (default 0: 4 h)\n"
      << "  --half-samples N        template samples 2N+1 (default " << t.half_samples << ")\n"
      << "  --edge-width W          largest foot-to-top distance (default 0: 2 r)\n"
      << "  --max-region-length L   longest region along a profile (default 0: R)\n"
      << "  --no-rings              no detection in the u-direction (rings)\n"
      << "  --no-strips             no detection in the v-direction (strips)\n"
      << "  --template-peak-fraction F   beyond the paper: keep a detected point at F of its local\n"
      << "                          peak height (default " << t.peak_fraction << "; 0: off, the plain union)\n"
      << "  --template-peak-smoothing W  window of a region's peak height (default 0: 6 h)\n"
      << "  --template-peak-radius D     radius for the other direction's peaks (default 0: r)\n"
      << "Modification and parts (pcl::StatisticalOutlierRemoval, EuclideanClusterExtraction's clusters):\n"
      << "  --no-modification       skip the two SOR passes of §3.4 (template method)\n"
      << "  --sor-k K               SOR neighbours (default " << d.sor_mean_k << ")\n"
      << "  --sor-stddev S          SOR standard deviation multiplier (default " << d.sor_stddev << ")\n"
      << "  --cluster-tolerance D   clustering distance (default 0: 3 h; refined 4 h)\n"
      << "  --piece-gap D           parts closer than D are one piece (default 0: 0.25 R)\n"
      << "  --min-cluster-size N    smallest part in points (default " << d.min_cluster_size << ")\n"
      << "  --part-height-fraction F  beyond the paper: a part keeps the points whose regions reach F\n"
      << "                          of its peak height (default " << d.part_height_fraction << "; 0: off)\n"
      << "  (refined: the SOR passes are off and --part-height-fraction is not used, see below)\n"
      << "Base surface (BSplineSurfaceFitting; --method refined):\n"
      << "  --knot-spacing D        knot spacing along the axis (default 0: 0.75 R)\n"
      << "  --angular-knots N       knot intervals around the limb (default " << b.angular_knots << ")\n"
      << "  --smoothness L          second-difference penalty, relative (default " << b.smoothness << ")\n"
      << "  --upper-cut K           residuals above +K sigma trimmed (default " << b.upper_cut << ")\n"
      << "  --lower-cut K           residuals below -K sigma trimmed (default " << b.lower_cut << ")\n"
      << "  --max-rounds N          trimmed reweighting rounds at most (default " << b.max_rounds << ")\n"
      << "Height refinement (HeightRefinement; --method refined):\n"
      << "  --smoothing-neighbours K  k_s, neighbours averaged for blobs (default " << r.smoothing_neighbours << ")\n"
      << "  --label-neighbours K    k_l, neighbours averaged for the label (default " << r.label_neighbours << ")\n"
      << "  --smoothing-reach D     smallest reach of the k_s neighbours; a denser cloud's blobs are\n"
      << "                          found on a sample that reaches it (default 0: 0.05 R)\n"
      << "  --blob-threshold D      smoothed height of blob points (default 0: max(4 sigma / sqrt k_s, 0.012 R))\n"
      << "  --min-blob-area A       smallest blob area (default 0: 0.01 R^2)\n"
      << "  --min-peak D            smallest blob peak (default 0: max(3 sigma, 0.02 R))\n"
      << "  --peak-radius D         reach of the local peak (default 0: 0.3 R)\n"
      << "  --peak-percentile P     percentile that is a peak (default " << r.peak_percentile << ")\n"
      << "  --peak-fraction F       decoration above F of the local peak (default " << r.peak_fraction << ")\n"
      << "  --stray-factor F        strays: k_l-th neighbour beyond F x median (default " << r.stray_factor << ")\n"
      << "  --height-weight W       weight of the height in the neighbour search, in [0, 1] (default 0:\n"
      << "                          min(1, a / (2 sigma)), a the point spacing; 1: the 3D nearest)\n"
      << "  --max-rim-rise L        a part whose rim climbs over more than L is body (default 0: 0.45 R)\n"
      << "  --min-rim-slope S       a low part's rim must be steeper than S (default " << r.min_rim_slope << ";\n"
      << "                          a third of it for a part standing --proud-height or more)\n"
      << "  --proud-height H        (default 0: 0.1 R)\n"
      << "  --max-part-height H     a part standing higher is R-sized anatomy (default 0: 0.4 R)\n"
      << "  --end-zone L            a part at either end of the limb within L is the end (default 0: 0.3 R)\n"
      << "  --max-part-width W      a part's regions wider than W are body (default 0: 0.8 R)\n"
      << "  --max-soft-rim-rise L   a part whose rim is flatter than --min-rim-slope and climbs over more\n"
      << "                          than L is body (default 0: 0.4 R)\n"
      << "  --min-hump-plateau F    a hump higher than 0.6 --max-part-height whose median height is under\n"
      << "                          F of its top is body (a foot's ball; default " << r.min_hump_plateau
      << "; 0: off)\n"
      << "  --no-body-filter        keep every part (default: parts of smooth anatomy, a hand, a foot,\n"
      << "                          a crease or a limb's end are dropped; see HeightRefinementParameters)\n"
      << "  --refined-modification  run the SOR passes of §3.4 after the refinement too (default off:\n"
      << "                          measured, they cost accuracy there)\n"
      << "  --help                  this text\n";
}

Options
parseOptions(int argc, char** argv, bool& help)
{
  Options options;
  auto& p = options.parameters;
  auto& t = p.segmentation;
  auto& b = p.base_surface;
  auto& r = p.refinement;
  using Value = std::function<void(const std::string&, const std::string&)>;
  const auto real = [](float& target) -> Value {
    return
        [&target](const std::string& o, const std::string& v) { target = static_cast<float>(parseNonNegative(o, v)); };
  };
  const auto length = [](double& target) -> Value {
    return [&target](const std::string& o, const std::string& v) { target = parseNonNegative(o, v); };
  };
  const auto whole = [](int& target, int min) -> Value {
    return [&target, min](const std::string& o, const std::string& v) { target = parseCount(o, v, min); };
  };
  tools::OptionTable table;
  table.switches = {{"--evaluate", [&] { options.evaluate = true; }},
                    {"--progress", [&] { options.progress = 1; }},
                    {"--heights", [&] { options.heights = true; }},
                    {"-q", [&] { options.progress = 0; }},
                    {"--quiet", [&] { options.progress = 0; }},
                    {"--extend-to-minimum", [&] { t.extend_to_minimum = true; }},
                    {"--no-rings", [&] { t.use_rings = false; }},
                    {"--no-strips", [&] { t.use_strips = false; }},
                    {"--no-modification", [&] { p.modification = false; }},
                    {"--axis-no-angular-weighting", [&] { p.axis.angular_weighting = false; }},
                    {"--refined-modification", [&] { p.refined_modification = true; }},
                    {"--no-body-filter", [&] { p.refinement.body_filter = false; }}};
  table.values = {
        {"--method", [&](const std::string&, const std::string& v) { p.method = parseMethod(v); }},
        {"--render", [&](const std::string&, const std::string& v) { options.render = v; }},
        {"--filled", [&](const std::string&, const std::string& v) { options.filled = v; }},
        {"--parts", [&](const std::string&, const std::string& v) { options.parts = v; }},
        {"--mesh-points", [&](const std::string& arg, const std::string& v) { options.mesh_points = parseCount(arg, v, 1); }},
        {"--chunk-points",
         [&](const std::string& arg, const std::string& v) {
           options.chunk_points = static_cast<std::size_t>(parseCount(arg, v, 0));
           if (options.chunk_points > 0 && options.chunk_points < 1000)
             throw std::invalid_argument(arg + " must be 0 or at least 1000, not '" + v + "'");
         }},
        {"--axis-method",
         [&](const std::string& arg, const std::string& v) {
           if (v == "centred")
             p.axis.method = pcl_decoration::MedialAxisMethod::Centred;
           else if (v == "l1")
             p.axis.method = pcl_decoration::MedialAxisMethod::L1Skeleton;
           else if (v == "pca")
             p.axis.method = pcl_decoration::MedialAxisMethod::PcaCentred;
           else
             throw std::invalid_argument("--axis-method must be centred, l1 or pca, not '" + v + "'");
         }},
        {"--axis-step", [&](const std::string& arg, const std::string& v) { p.axis.step = static_cast<float>(parseNonNegative(arg, v)); }},
        {"--axis-frame-neighbours", whole(p.axis.frame_neighbours, 1)},
        {"--axis-working-points", whole(p.axis.working_point_count, 10)},
        {"--axis-min-elongation", real(p.axis.min_elongation)},
        {"--axis-samples", whole(p.axis.sample_count, 2)},
        {"--axis-repulsion", real(p.axis.repulsion)},
        {"--axis-h0", real(p.axis.initial_neighbourhood)},
        {"--axis-growth", real(p.axis.neighbourhood_growth)},
        {"--axis-linearity", real(p.axis.linearity)},
        {"--axis-linear-fraction", real(p.axis.linear_fraction)},
        {"--axis-max-stages", whole(p.axis.max_stages, 1)},
        {"--axis-max-iterations", whole(p.axis.max_iterations, 1)},
        {"--axis-twig-length", real(p.axis.twig_length)},
        {"--axis-centring-passes", whole(p.axis.centring_passes, 0)},
        {"--axis-slab", real(p.axis.slab_thickness)},
        {"--axis-bandwidth", real(p.axis.smoothing_bandwidth)},
        {"--axis-end-percentile", real(p.axis.end_percentile)},
        {"--axis-trim", real(p.axis.trim_threshold)},
        {"--axis-fork-margin", real(p.axis.fork_margin)},
        {"--part-height-fraction",
         [&](const std::string& arg, const std::string& v) {
           p.part_height_fraction = parseNonNegative(arg, v);
           if (!(p.part_height_fraction < 1.))
             throw std::invalid_argument("--part-height-fraction must be below 1");
         }},
        {"--sectors", [&](const std::string& arg, const std::string& v) { p.sector_count = parseCount(arg, v, 0); }},
        {"--spacing", [&](const std::string& arg, const std::string& v) { p.point_spacing = parseNonNegative(arg, v); }},
        {"--graph-radius", [&](const std::string& arg, const std::string& v) { p.graph_radius = parseNonNegative(arg, v); }},
        {"--template-sample", [&](const std::string& arg, const std::string& v) { p.template_sample = static_cast<std::size_t>(parseCount(arg, v, 0)); }},
        {"--threshold", [&](const std::string& arg, const std::string& v) { t.threshold = parseNumber(arg, v); }},
        {"--rule",
         [&](const std::string& arg, const std::string& v) {
           if (v == "foot-top")
             t.rule = pcl_decoration::CandidateRule::FootAndTop;
           else if (v == "literal")
             t.rule = pcl_decoration::CandidateRule::EveryAreaEdge;
           else
             throw std::invalid_argument("--rule must be foot-top or literal, not '" + v + "'");
         }},
        {"--level", [&](const std::string& arg, const std::string& v) { t.level = parseNonNegative(arg, v); }},
        {"--template-peak-fraction", [&](const std::string& arg, const std::string& v) {
           t.peak_fraction = parseNonNegative(arg, v);
           if (!(t.peak_fraction <= 1.))
             throw std::invalid_argument("--template-peak-fraction must not exceed 1");
         }},
        {"--template-peak-smoothing", length(t.peak_smoothing)},
        {"--template-peak-radius", length(t.peak_radius)},
        {"--level-sigmas", [&](const std::string& arg, const std::string& v) { t.level_sigmas = parseNonNegative(arg, v); }},
        {"--min-level", [&](const std::string& arg, const std::string& v) { t.min_level = parseNonNegative(arg, v); }},
        {"--min-step", [&](const std::string& arg, const std::string& v) { t.min_step = parseNonNegative(arg, v); }},
        {"--ramp-half-width", [&](const std::string& arg, const std::string& v) { t.ramp_half_width = parseNonNegative(arg, v); }},
        {"--window-half-width", [&](const std::string& arg, const std::string& v) { t.window_half_width = parseNonNegative(arg, v); }},
        {"--step-height", [&](const std::string& arg, const std::string& v) { t.step_height = parseNonNegative(arg, v); }},
        {"--half-samples", [&](const std::string& arg, const std::string& v) { t.half_samples = parseCount(arg, v, 1); }},
        {"--edge-width", [&](const std::string& arg, const std::string& v) { t.edge_width = parseNonNegative(arg, v); }},
        {"--max-region-length", [&](const std::string& arg, const std::string& v) { t.max_region_length = parseNonNegative(arg, v); }},
        {"--sor-k", [&](const std::string& arg, const std::string& v) { p.sor_mean_k = parseCount(arg, v, 1); }},
        {"--sor-stddev",
         [&](const std::string& arg, const std::string& v) {
           p.sor_stddev = parseNumber(arg, v);
           if (!(p.sor_stddev > 0.))
             throw std::invalid_argument("--sor-stddev must be positive");
         }},
        {"--cluster-tolerance", [&](const std::string& arg, const std::string& v) { p.cluster_tolerance = parseNonNegative(arg, v); }},
        {"--piece-gap", [&](const std::string& arg, const std::string& v) { p.piece_gap = parseNonNegative(arg, v); }},
        {"--min-cluster-size", [&](const std::string& arg, const std::string& v) { p.min_cluster_size = parseCount(arg, v, 1); }},
        {"--knot-spacing", length(b.knot_spacing)},
        {"--angular-knots", whole(b.angular_knots, 3)},
        {"--smoothness", length(b.smoothness)},
        {"--upper-cut", length(b.upper_cut)},
        {"--lower-cut", length(b.lower_cut)},
        {"--max-rounds", whole(b.max_rounds, 1)},
        {"--smoothing-neighbours", whole(r.smoothing_neighbours, 1)},
        {"--label-neighbours", whole(r.label_neighbours, 1)},
        {"--smoothing-reach", length(r.smoothing_reach)},
        {"--blob-threshold", length(r.blob_threshold)},
        {"--min-blob-area", length(r.min_blob_area)},
        {"--min-peak", length(r.min_peak)},
        {"--peak-radius", length(r.peak_radius)},
        {"--peak-percentile", length(r.peak_percentile)},
        {"--peak-fraction", length(r.peak_fraction)},
        {"--stray-factor", length(r.stray_factor)},
        {"--height-weight", length(r.height_weight)},
        {"--max-rim-rise", length(r.max_rim_rise)},
        {"--min-rim-slope", length(r.min_rim_slope)},
        {"--proud-height", length(r.proud_height)},
        {"--max-part-height", length(r.max_part_height)},
        {"--end-zone", length(r.end_zone)},
        {"--max-part-width", length(r.max_part_width)},
        {"--max-soft-rim-rise", length(r.max_soft_rim_rise)},
        {"--min-hump-plateau", length(r.min_hump_plateau)}};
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
