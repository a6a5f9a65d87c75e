/**
 * \file tool_support.h
 * \brief What the example programs (examples/<name>.cpp) share: strict number parsing of option
 *        values, the option-table walks over argv, loading the input with a one-line error, and
 *        saving a PCD without leaving a partial file behind.
 *
 * Header-only, for the example programs only (examples/ is not an include directory of the
 * library; include it as "tool_support.h" from a file next to it). Every parse error is a
 * std::invalid_argument whose what() is the whole message; the tools print it on one line.
 *
 * \code
 *   namespace tools = pcl_decoration_tools;
 *   int sectors = tools::parseCount ("--sectors", "12", 0);               // 12
 *   double h = tools::parseNumber ("--spacing", "0.5");                   // 0.5
 *   // "--sectors needs a whole number >= 0, not '1.5'" / "--spacing needs a number, not 'x'"
 *   pcl::PointCloud<pcl::PointXYZL> cloud;
 *   pcl_decoration::InputCloudInfo info;
 *   if (!tools::loadInput (in, cloud, info, "error: "))    // prints "error: <why>" on stderr
 *     return 1;
 *   if (!tools::savePCD (out, result))                     // binary PCD; no file left on failure
 *     tools::removeFile (other_output);                    // a file, never a folder
 *     ...
 *   const tools::OptionTable table{{{"--signed", [&] { signed_angle = true; }}},
 *                                  {{"--sectors", [&] (const std::string& o, const std::string& v) {
 *                                      sectors = tools::parseCount (o, v, 0); }}}};
 *   std::vector<std::string> positional;
 *   if (tools::walkOptions (argc, argv, table, positional))  // true: --help or -h was given
 *     ...
 * \endcode
 */

#pragma once

#include <pcl_decoration/io.h>

#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pcl_decoration_tools
{
// ---------------------------------------------------------------------------------------------
// Numbers

/** \brief The whole of \a text as a finite number (std::stod syntax), or nothing ("", "1x", "nan",
 *  "inf" and out-of-range text are nothing). */
inline std::optional<double>
strictNumber (const std::string& text)
{
  std::size_t used = 0;
  double value = 0.;
  try
  {
    value = std::stod (text, &used);
  }
  catch (const std::exception&)
  {
    return std::nullopt;
  }
  if (text.empty () || used != text.size () || !std::isfinite (value))
    return std::nullopt;
  return value;
}

/** \brief The whole of \a text as a whole number in [\a min, \a max] ("1e3" is 1000), or nothing. */
inline std::optional<long long>
strictWhole (const std::string& text, long long min, long long max)
{
  const std::optional<double> value = strictNumber (text);
  if (!value || *value != std::floor (*value) || *value < static_cast<double> (min) ||
      *value > static_cast<double> (max))
    return std::nullopt;
  return static_cast<long long> (*value);
}

/** \brief strictNumber, or throw std::invalid_argument "<option> needs a number, not '<text>'". */
inline double
parseNumber (const std::string& option, const std::string& text)
{
  if (const std::optional<double> value = strictNumber (text))
    return *value;
  throw std::invalid_argument (option + " needs a number, not '" + text + "'");
}

/** \brief A whole number in [\a min, \a max], or throw std::invalid_argument: parseNumber's message
 *  for a non-number, else "<option> needs a whole number in [<min>, <max>], not '<text>'". */
inline long long
parseWhole (const std::string& option, const std::string& text, long long min, long long max)
{
  if (const std::optional<long long> value = strictWhole (text, min, max))
    return *value;
  parseNumber (option, text);  // throws its message when the text is no number at all
  throw std::invalid_argument (option + " needs a whole number in [" + std::to_string (min) + ", " +
                               std::to_string (max) + "], not '" + text + "'");
}

/** \brief A count: a whole number in [\a min, 2^31 - 1], or throw std::invalid_argument: parseNumber's
 *  message for a non-number, else "<option> needs a whole number >= <min>, not '<text>'". */
inline int
parseCount (const std::string& option, const std::string& text, int min)
{
  if (const std::optional<long long> value = strictWhole (text, min, 2147483647))
    return static_cast<int> (*value);
  parseNumber (option, text);  // throws its message when the text is no number at all
  throw std::invalid_argument (option + " needs a whole number >= " + std::to_string (min) + ", not '" + text + "'");
}

// ---------------------------------------------------------------------------------------------
// The command line

/** \brief A tool's options: switches (no value) and options that take the next argument. A value
 *  handler gets the option's name (for its messages) and its value, and throws
 *  std::invalid_argument on a bad value. \a unknown_hint ends the message for an unknown option. */
struct OptionTable
{
  std::map<std::string, std::function<void ()>> switches;
  std::map<std::string, std::function<void (const std::string& option, const std::string& value)>> values;
  std::string unknown_hint = " (see --help)";
};

/** \brief Which arguments are options, and when an option's value is taken. */
enum class OptionStyle
{
  /** Every argument that starts with '-' is an option; an unknown one is refused at once
   *  (pcl_decoration_profiles, pcl_decoration_segment). */
  Dash,
  /** Only an argument that starts with "--" is an option ("-5" is positional), and one that is
   *  not a switch takes the next argument before it is looked up (pcl_decoration_medial_axis). */
  DoubleDash
};

/** \brief Walks argv[1], ..., argv[argc - 1] in order. "--help" or "-h" ends the walk: returns true
 *  (the caller prints its help). A switch of \a table is applied; an argument that is no option
 *  (see \a style) is appended to \a positional; an option of table.values is applied to the next
 *  argument. Throws std::invalid_argument "unknown option <X><unknown_hint>" for another option,
 *  "<X> needs a value" (OptionStyle::DoubleDash: "option <X> needs a value", also for an unknown
 *  <X>) when there is no next argument; a handler's exception passes through.
 *  \return whether help was asked for. */
inline bool
walkOptions (int argc, char** argv, const OptionTable& table, std::vector<std::string>& positional,
             OptionStyle style = OptionStyle::Dash)
{
  const bool double_dash = style == OptionStyle::DoubleDash;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h")
      return true;
    if (const auto flag = table.switches.find (arg); flag != table.switches.end ())
    {
      flag->second ();
      continue;
    }
    if (double_dash ? arg.rfind ("--", 0) != 0 : arg.empty () || arg[0] != '-')
    {
      positional.push_back (arg);
      continue;
    }
    const auto option = table.values.find (arg);
    const bool known = option != table.values.end ();
    if (!known && !double_dash)
      throw std::invalid_argument ("unknown option " + arg + table.unknown_hint);
    if (i + 1 >= argc)
      throw std::invalid_argument ((double_dash ? "option " : "") + arg + " needs a value");
    const std::string value = argv[++i];
    if (!known)
      throw std::invalid_argument ("unknown option " + arg + table.unknown_hint);
    option->second (arg, value);
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Files

/** \brief pcl_decoration::loadInputCloud; on failure prints "<error_prefix><why>" as one line on
 *  stderr and returns false. \a mesh_samples and \a seed: the points sampled from a mesh input. */
inline bool
loadInput (const std::string& path, pcl::PointCloud<pcl::PointXYZL>& cloud, pcl_decoration::InputCloudInfo& info,
           const std::string& error_prefix, std::size_t mesh_samples = 100000, std::uint32_t seed = 1)
{
  if (pcl_decoration::loadInputCloud (path, cloud, info, mesh_samples, seed))
    return true;
  std::cerr << error_prefix << info.error << "\n";
  return false;
}

/** \brief Removes the (partial) output file \a path, never a directory (std::remove would take an
 *  empty one: an output path that names a folder must leave the folder alone). */
inline void
removeFile (const std::string& path)
{
  std::error_code ec;
  if (!std::filesystem::is_directory (path, ec))
    std::remove (path.c_str ());
}

/** \brief Writes \a cloud as a binary PCD. On failure (PCL throws on an unopenable path, returns
 *  non-zero on a failed write) removes whatever was written and returns false; prints nothing. */
template <typename PointT>
bool
savePCD (const std::string& path, const pcl::PointCloud<PointT>& cloud)
{
  bool ok = false;
  try
  {
    ok = pcl::io::savePCDFileBinary (path, cloud) == 0;
  }
  catch (const std::exception&)
  {
    ok = false;
  }
  if (!ok)
    removeFile (path);
  return ok;
}
}  // namespace pcl_decoration_tools
