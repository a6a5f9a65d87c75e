/**
 * \file parameter_options.h
 * \brief The command-line options of the library's parameter structs: one table per struct, each
 *        field's option name, what it takes, its help line and how its text sets the field. A tool
 *        registers the tables of the structs it exposes (under a prefix where it nests one, e.g.
 *        "--axis-" in pcl_decoration_segment) and prints their help from them, with the defaults
 *        of the struct itself, so that a parameter has one option name, one help line and one
 *        default in every tool. The ranges stay the library's (the stages refuse a value out of
 *        range by its field's name); the tables refuse only text that is no number of the kind.
 *
 * Header-only, for the example programs only (see tool_support.h).
 *
 * \code
 *   namespace tools = pcl_decoration_tools;
 *   pcl_decoration::BSplineSurfaceParameters base;
 *   tools::OptionTable table;
 *   tools::addOptions(table, tools::baseSurfaceOptions(), "--", base);
 *   ...
 *   tools::printOptions(std::cout, tools::baseSurfaceOptions(), "--");  // each with its default
 * \endcode
 */

#pragma once

#include "tool_support.h"

#include <pcl_decoration/bspline_surface_fitting.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/height_refinement.h>
#include <pcl_decoration/medial_axis_parameters.h>
#include <pcl_decoration/template_decoration_segmentation.h>

#include <cstddef>
#include <functional>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pcl_decoration_tools
{
/** \brief One option of a field of the parameter struct \a P. */
template <typename P>
struct FieldOption
{
  std::string name;     ///< the option without "--" and without the tool's prefix, e.g. "knot-spacing"
  std::string value;    ///< the value's placeholder in the help ("D"); empty for a switch
  std::string help;     ///< what it does; lines after the first ('\n') are indented under it
  std::string derived;  ///< what a default of 0 becomes ("0.75 R"); empty: no default shown
  /** Sets the field from the option's text (empty for a switch); throws std::invalid_argument. */
  std::function<void(P&, const std::string& option, const std::string& text)> set;
  /** The field's value as the help shows it (the default, on a default-constructed struct). */
  std::function<std::string(const P&)> shown;
};

template <typename P>
using FieldOptions = std::vector<FieldOption<P>>;

namespace detail
{
template <typename T>
std::string
asText(const T& value)
{
  std::ostringstream text;
  text << value;
  return text.str();
}

/** \brief A number of the field's type from \a text: a whole number of at least \a min for an
 *  integer field, a number (not below 0 where \a non_negative) for a real one. */
template <typename T>
T
fieldValue(const std::string& option, const std::string& text, bool non_negative, long long min)
{
  if constexpr (std::is_integral_v<T>)
    return static_cast<T>(parseCount(option, text, static_cast<int>(min)));
  else
  {
    const double value = parseNumber(option, text);
    if (non_negative && value < 0.)
      throw std::invalid_argument(option + " must not be negative, not '" + text + "'");
    return static_cast<T>(value);
  }
}
}  // namespace detail

/** \brief A number field: a length or a share not below 0 (\a min 0 for a count), shown with its
 *  default, or with "0: <derived>" where the cloud decides it. */
template <typename P, typename T>
FieldOption<P>
numberOption(std::string name, std::string value, T P::*field, std::string help, std::string derived = "",
             long long min = 0, bool non_negative = true)
{
  FieldOption<P> option{std::move(name), std::move(value), std::move(help), std::move(derived), {}, {}};
  option.set = [field, non_negative, min](P& p, const std::string& o, const std::string& text) {
    p.*field = detail::fieldValue<T>(o, text, non_negative, min);
  };
  option.shown = [field](const P& p) { return detail::asText(p.*field); };
  return option;
}

/** \brief A number field of any sign. */
template <typename P, typename T>
FieldOption<P>
signedOption(std::string name, std::string value, T P::*field, std::string help)
{
  return numberOption<P, T>(std::move(name), std::move(value), field, std::move(help), "", 0, false);
}

/** \brief A switch that sets a bool field to \a to (its default being the other value). */
template <typename P>
FieldOption<P>
switchOption(std::string name, bool P::*field, bool to, std::string help)
{
  FieldOption<P> option{std::move(name), "", std::move(help), "", {}, {}};
  option.set = [field, to](P& p, const std::string&, const std::string&) { p.*field = to; };
  return option;
}

/** \brief A field of an enumeration, one name per value (the help lists them). */
template <typename P, typename E>
FieldOption<P>
choiceOption(std::string name, std::string value, E P::*field, std::vector<std::pair<std::string, E>> names,
             std::string help)
{
  FieldOption<P> option{std::move(name), std::move(value), std::move(help), "", {}, {}};
  option.set = [field, names](P& p, const std::string& o, const std::string& text) {
    std::string all;
    for (const auto& [word, choice] : names)
    {
      if (word == text)
      {
        p.*field = choice;
        return;
      }
      all += (all.empty() ? "" : ", ") + word;
    }
    throw std::invalid_argument(o + " must be one of " + all + ", not '" + text + "'");
  };
  option.shown = [field, names](const P& p) {
    for (const auto& [word, choice] : names)
      if (choice == p.*field)
        return word;
    return std::string();
  };
  return option;
}

/** \brief MedialAxisParameters (MedialAxisEstimation, the skeleton and the centring). */
inline const FieldOptions<pcl_decoration::MedialAxisParameters>&
medialAxisOptions()
{
  using P = pcl_decoration::MedialAxisParameters;
  using M = pcl_decoration::MedialAxisMethod;
  static const FieldOptions<P> options{
      choiceOption<P, M>("method", "M", &P::method,
                         {{"centred", M::Centred}, {"l1", M::L1Skeleton}, {"pca", M::PcaCentred}},
                         "l1: the paper's L1 skeleton; centred: the skeleton, then cross-section\n"
                         "centring; pca: centring from the principal axis"),
      numberOption("step", "S", &P::step, "arc length between axis samples", "0.1 R"),
      numberOption("frame-neighbours", "K", &P::frame_neighbours, "normals averaged for N_i", "", 1),
      numberOption("working-points", "N", &P::working_point_count, "voxel-evened copy for the skeleton", "", 10),
      numberOption("min-elongation", "E", &P::min_elongation, "smallest ratio of the two largest PCA eigenvalues"),
      numberOption("samples", "N", &P::sample_count, "skeleton samples", "", 2),
      numberOption("repulsion", "MU", &P::repulsion, "skeleton repulsion, in [0, 0.5)"),
      numberOption("h0", "H", &P::initial_neighbourhood, "skeleton initial neighbourhood", "2 d_bb / cbrt |Q|"),
      numberOption("growth", "G", &P::neighbourhood_growth, "h growth per stage, a fraction of h0"),
      numberOption("linearity", "S", &P::linearity, "sigma of a sample on a curve"),
      numberOption("linear-fraction", "F", &P::linear_fraction, "fraction of linear samples that stops the skeleton"),
      numberOption("max-stages", "N", &P::max_stages, "skeleton stages at most", "", 1),
      numberOption("max-iterations", "N", &P::max_iterations, "skeleton iterations per stage at most", "", 1),
      numberOption("tolerance", "T", &P::convergence_tolerance, "a stage ends when no sample moves T h0"),
      numberOption("twig-length", "L", &P::twig_length, "skeleton twigs pruned at forks", "2 R"),
      numberOption("centring-passes", "N", &P::centring_passes, "cross-section centring passes"),
      numberOption("slab", "T", &P::slab_thickness, "centring slab thickness",
                   "0.5 R, a short limb's length / 8;\nat least the axis length * 100 / N"),
      numberOption("bandwidth", "B", &P::smoothing_bandwidth, "smoothing of the centres along the axis", "R"),
      numberOption("end-percentile", "P", &P::end_percentile, "percentile of the projection the free ends reach"),
      numberOption("trim", "T", &P::trim_threshold, "circle-fit trimming, robust deviations"),
      switchOption("no-angular-weighting", &P::angular_weighting, false,
                   "fit the sections without inverse angular density weights"),
      numberOption("fork-margin", "L", &P::fork_margin, "length next to a fork left unrefined", "2 R")};
  return options;
}

/** \brief TemplateSegmentationParameters (the paper's template method, §3.3). */
inline const FieldOptions<pcl_decoration::TemplateSegmentationParameters>&
templateOptions()
{
  using P = pcl_decoration::TemplateSegmentationParameters;
  using R = pcl_decoration::CandidateRule;
  static const FieldOptions<P> options{
      signedOption("threshold", "T", &P::threshold, "smallest similarity mu_k of a start or an end"),
      choiceOption<P, R>("rule", "R", &P::rule, {{"foot-top", R::FootAndTop}, {"literal", R::EveryAreaEdge}},
                         "foot-top: a concave foot next to a convex top; literal: both edges\n"
                         "of every concave area"),
      switchOption("extend-to-minimum", &P::extend_to_minimum, true,
                   "extend start and end to the nearest E_min (paper §3.4; default off)"),
      numberOption("level", "L", &P::level, "smallest bend |alpha| in radians", "from the noise"),
      numberOption("level-sigmas", "K", &P::level_sigmas, "default level = K robust deviations of alpha"),
      numberOption("min-level", "L", &P::min_level, "default level at least L radians"),
      numberOption("min-step", "D", &P::min_step, "smallest level difference across an edge", "1.5 h"),
      numberOption("ramp-half-width", "A", &P::ramp_half_width, "standard form a", "2 h"),
      numberOption("window-half-width", "B", &P::window_half_width, "standard form b", "a + 2 r"),
      numberOption("step-height", "D", &P::step_height, "standard form d_l", "4 h"),
      numberOption("half-samples", "N", &P::half_samples, "template samples 2N+1", "", 1),
      numberOption("edge-width", "W", &P::edge_width, "largest foot-to-top distance", "2 r"),
      numberOption("max-region-length", "L", &P::max_region_length, "longest region along a profile", "R"),
      switchOption("no-rings", &P::use_rings, false, "no detection in the u-direction (rings)"),
      switchOption("no-strips", &P::use_strips, false, "no detection in the v-direction (strips)"),
      numberOption("template-peak-fraction", "F", &P::peak_fraction,
                   "beyond the paper: keep a detected point at F of its local peak\nheight (0: off, the plain union)"),
      numberOption("template-peak-smoothing", "W", &P::peak_smoothing, "window of a region's peak height", "6 h"),
      numberOption("template-peak-radius", "D", &P::peak_radius, "radius for the other direction's peaks", "r")};
  return options;
}

/** \brief BSplineSurfaceParameters (the base surface fit). */
inline const FieldOptions<pcl_decoration::BSplineSurfaceParameters>&
baseSurfaceOptions()
{
  using P = pcl_decoration::BSplineSurfaceParameters;
  static const FieldOptions<P> options{
      numberOption("knot-spacing", "D", &P::knot_spacing, "knot spacing along the axis", "0.75 R"),
      numberOption("angular-knots", "N", &P::angular_knots, "knot intervals around the limb", "", 3),
      numberOption("smoothness", "L", &P::smoothness, "second-difference penalty, relative"),
      numberOption("upper-cut", "K", &P::upper_cut, "residuals above +K sigma trimmed"),
      numberOption("lower-cut", "K", &P::lower_cut, "residuals below -K sigma trimmed"),
      numberOption("max-rounds", "N", &P::max_rounds, "trimmed reweighting rounds at most", "", 1)};
  return options;
}

/** \brief HeightRefinementParameters (the height refinement and its body filter). */
inline const FieldOptions<pcl_decoration::HeightRefinementParameters>&
refinementOptions()
{
  using P = pcl_decoration::HeightRefinementParameters;
  static const FieldOptions<P> options{
      numberOption("smoothing-neighbours", "K", &P::smoothing_neighbours, "k_s, neighbours averaged for blobs", "", 1),
      numberOption("label-neighbours", "K", &P::label_neighbours, "k_l, neighbours averaged for the label", "", 1),
      numberOption(
          "smoothing-reach", "D", &P::smoothing_reach,
          "smallest reach of the k_s neighbours; a denser cloud's blobs are\nfound on a sample that reaches it",
          "0.05 R"),
      numberOption("blob-threshold", "D", &P::blob_threshold, "smoothed height of blob points",
                   "max(4 sigma / sqrt k_s, 0.012 R)"),
      numberOption("min-blob-area", "A", &P::min_blob_area, "smallest blob area", "0.01 R^2"),
      numberOption("min-peak", "D", &P::min_peak, "smallest blob peak", "max(3 sigma, 0.02 R)"),
      numberOption("peak-radius", "D", &P::peak_radius, "reach of the local peak", "0.3 R"),
      numberOption("peak-percentile", "P", &P::peak_percentile, "percentile that is a peak"),
      numberOption("peak-fraction", "F", &P::peak_fraction, "decoration above F of the local peak"),
      numberOption("stray-factor", "F", &P::stray_factor, "strays: k_l-th neighbour beyond F x median"),
      numberOption("height-weight", "W", &P::height_weight,
                   "weight of the height in the neighbour search, in [0, 1];\n1: the 3D nearest",
                   "min(1, a / (2 sigma)), a the point spacing"),
      switchOption("no-body-filter", &P::body_filter, false,
                   "keep every part (default: parts of smooth anatomy, a hand, a foot,\n"
                   "a crease or a limb's end are dropped; see HeightRefinementParameters)"),
      numberOption("max-rim-rise", "L", &P::max_rim_rise, "a part whose rim climbs over more than L is body", "0.45 R"),
      numberOption(
          "min-rim-slope", "S", &P::min_rim_slope,
          "a low part's rim must be steeper than S (a third of it for a part\nstanding --proud-height or more)"),
      numberOption("proud-height", "H", &P::proud_height, "a part this high needs a third of --min-rim-slope", "0.1 R"),
      numberOption("max-part-height", "H", &P::max_part_height, "a part standing higher is R-sized anatomy", "0.4 R"),
      numberOption("end-zone", "L", &P::end_zone, "a part at either end of the limb within L is the end", "0.3 R"),
      numberOption("max-part-width", "W", &P::max_part_width, "a part's regions wider than W are body", "0.8 R"),
      numberOption("max-soft-rim-rise", "L", &P::max_soft_rim_rise,
                   "a part whose rim is flatter than --min-rim-slope and climbs\nover more than L is body", "0.4 R"),
      numberOption("min-hump-plateau", "F", &P::min_hump_plateau,
                   "a hump higher than 0.6 --max-part-height whose median height is\nunder F of its top is body "
                   "(a foot's ball; 0: off)")};
  return options;
}

/** \brief The pipeline's own fields of DecorationSegmentationParameters (its nested structs have
 *  the tables above). */
inline const FieldOptions<pcl_decoration::DecorationSegmentationParameters>&
pipelineOptions()
{
  using P = pcl_decoration::DecorationSegmentationParameters;
  using S = pcl_decoration::SegmentationMethod;
  static const FieldOptions<P> options{
      choiceOption<P, S>("method", "NAME", &P::method, {{"refined", S::Refined}, {"template", S::Template}},
                         "refined: template, base surface, height refinement (beyond the\n"
                         "paper); template: the paper's method"),
      numberOption("sectors", "M", &P::sector_count, "radial lines m", "strips about 4 h wide"),
      numberOption("spacing", "H", &P::point_spacing, "median point spacing h", "estimated"),
      numberOption("graph-radius", "R", &P::graph_radius, "neighbour radius of the graph", "12 h"),
      numberOption("template-sample", "N", &P::template_sample,
                   "refined: the template stages see at most N points, a uniform\nsample (0: all)"),
      switchOption("no-modification", &P::modification, false, "skip the two SOR passes of §3.4 (template method)"),
      numberOption("sor-k", "K", &P::sor_mean_k, "SOR neighbours", "", 1),
      numberOption("sor-stddev", "S", &P::sor_stddev, "SOR standard deviation multiplier"),
      numberOption("cluster-tolerance", "D", &P::cluster_tolerance, "clustering distance", "3 h; refined 4 h"),
      numberOption("piece-gap", "D", &P::piece_gap, "parts closer than D are one piece", "0.25 R"),
      numberOption("min-cluster-size", "N", &P::min_cluster_size, "smallest part in points", "", 1),
      numberOption("part-height-fraction", "F", &P::part_height_fraction,
                   "beyond the paper: a part keeps the points whose regions reach F\nof its peak height (0: off; "
                   "refined: not used)"),
      switchOption("refined-modification", &P::refined_modification, true,
                   "run the SOR passes of §3.4 after the refinement too (default off:\nmeasured, they cost accuracy "
                   "there)")};
  return options;
}

/** \brief Registers \a options in \a table as "<prefix><name>", each setting its field of
 *  \a target (which must outlive the walk). */
template <typename P>
void
addOptions(OptionTable& table, const FieldOptions<P>& options, const std::string& prefix, P& target)
{
  for (const FieldOption<P>& option : options)
  {
    const std::string name = prefix + option.name;
    if (option.value.empty())
      table.switches[name] = [&target, &option, name] { option.set(target, name, ""); };
    else
      table.values[name] = [&target, &option](const std::string& o, const std::string& text) {
        option.set(target, o, text);
      };
  }
}

/** \brief The help lines of \a options as "<prefix><name>", the value, the help and the default
 *  (a default-constructed struct's), the help text starting in column \a column. */
template <typename P>
void
printOptions(std::ostream& out, const FieldOptions<P>& options, const std::string& prefix, std::size_t column = 30)
{
  const P defaults;
  for (const FieldOption<P>& option : options)
  {
    std::string head = "  " + prefix + option.name + (option.value.empty() ? "" : " " + option.value);
    head += std::string(head.size() + 1 < column ? column - head.size() : 1, ' ');
    std::string text = option.help;
    if (!option.derived.empty())
      text += " (default 0: " + option.derived + ")";
    else if (option.shown)
      text += " (default " + option.shown(defaults) + ")";
    const std::string indent(column, ' ');
    std::size_t at = 0;
    for (std::size_t line = 0;; ++line)
    {
      const std::size_t end = text.find('\n', at);
      out << (line == 0 ? head : indent) << text.substr(at, end == std::string::npos ? end : end - at) << "\n";
      if (end == std::string::npos)
        break;
      at = end + 1;
    }
  }
}
}  // namespace pcl_decoration_tools
