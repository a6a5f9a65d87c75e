/**
 * \file parameter_options.h
 * \brief The command-line options of the library's parameter structs, from their tables
 *        (pcl_decoration::parameterTable, parameter_table.h): each field's option name, what it
 *        takes, its help line and its range come from the library, so that a parameter has one
 *        option name, one help line, one default and one range in every tool. A tool registers the
 *        tables of the structs it exposes (under a prefix where it nests one, e.g. "--axis-" in
 *        pcl_decoration_segment) and prints their help from them, with the defaults of the struct
 *        itself. The tables refuse text that is no number of the kind, a negative number where the
 *        range has none, and a count below the range; the stages refuse the rest of a range by its
 *        field's name.
 *
 * Header-only, for the example programs only (see tool_support.h).
 *
 * \code
 *   namespace tools = pcl_decoration_tools;
 *   pcl_decoration::BSplineSurfaceParameters base;
 *   tools::OptionTable table;
 *   tools::addOptions(table, "--", base);
 *   ...
 *   tools::printOptions<pcl_decoration::BSplineSurfaceParameters>(std::cout, "--");  // with defaults
 * \endcode
 */

#pragma once

#include "tool_support.h"

#include <pcl_decoration/bspline_surface_fitting.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/height_refinement.h>
#include <pcl_decoration/medial_axis_parameters.h>
#include <pcl_decoration/parameter_table.h>
#include <pcl_decoration/template_decoration_segmentation.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <ostream>
#include <stdexcept>
#include <string>

namespace pcl_decoration_tools
{
namespace detail
{
/** \brief The value of \a field's option from \a text: a choice's value, a whole number for a count
 *  (at least the range's lower bound), a number for a real one (not negative where the range is). */
template <typename P>
double
optionValue(const pcl_decoration::ParameterField<P>& field, const std::string& option, const std::string& text)
{
  using Kind = typename pcl_decoration::ParameterField<P>::Kind;
  const double lower = field.range.lower;
  if (field.kind == Kind::Choice)
  {
    std::string all;
    for (const auto& [word, choice] : field.choices)
    {
      if (word == text)
        return choice;
      all += (all.empty() ? "" : ", ") + word;
    }
    throw std::invalid_argument(option + " must be one of " + all + ", not '" + text + "'");
  }
  if (field.kind == Kind::Count)
    return parseCount(option, text, std::isfinite(lower) ? static_cast<int>(std::max(0., std::ceil(lower))) : 0);
  const double value = parseNumber(option, text);
  if (std::isfinite(lower) && lower >= 0. && value < 0.)
    throw std::invalid_argument(option + " must not be negative, not '" + text + "'");
  return value;
}
}  // namespace detail

/** \brief Registers the fields of P's table (parameterTable<P>) that have an option in \a table as "<prefix><option>",
 *  each setting its field of \a target (which must outlive the walk). */
template <typename P>
void
addOptions(OptionTable& table, const std::string& prefix, P& target)
{
  const pcl_decoration::ParameterTable<P>& fields = pcl_decoration::parameterTable<P>();
  using Kind = typename pcl_decoration::ParameterField<P>::Kind;
  for (const pcl_decoration::ParameterField<P>& field : fields)
  {
    if (field.option.empty())
      continue;
    const std::string name = prefix + field.option;
    if (field.kind == Kind::Switch)
      table.switches[name] = [&target, &field] { field.set(target, field.switch_to ? 1. : 0.); };
    else
      table.values[name] = [&target, &field](const std::string& o, const std::string& text) {
        field.set(target, detail::optionValue(field, o, text));
      };
  }
}

/** \brief The help lines of the fields of P's table that have an option, as "<prefix><option>",
 *  the value, the help and the default (a default-constructed struct's), the help text starting in
 *  column \a column. */
template <typename P>
void
printOptions(std::ostream& out, const std::string& prefix, std::size_t column = 30)
{
  const pcl_decoration::ParameterTable<P>& fields = pcl_decoration::parameterTable<P>();
  const P defaults;
  for (const pcl_decoration::ParameterField<P>& option : fields)
  {
    if (option.option.empty())
      continue;
    std::string head = "  " + prefix + option.option + (option.value.empty() ? "" : " " + option.value);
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
