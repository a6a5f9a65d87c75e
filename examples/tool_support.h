/**
 * \file tool_support.h
 * \brief What the example programs (examples/<name>.cpp) share: strict number parsing of option
 *        values, the option-table walks over argv, loading the input with a one-line error, and
 *        writing the outputs all or nothing (StagedOutputs), a labelled cloud in the format its
 *        path's extension names (.pcd, .ply, .txt / .xyz).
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
 *   const int stop = tools::readCommandLine ([&] { ...; return help_printed; });
 *   if (stop >= 0)                                          // 0 after --help, 2 after a mistake
 *     return stop;
 * \endcode
 */

#pragma once

#include <pcl_decoration/io.h>
#include <pcl_decoration/mesh_labels.h>
#include <pcl_decoration/visualization/labelled_cloud_renderer.h>

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pcl_decoration_tools
{
// ---------------------------------------------------------------------------------------------
// Numbers

/** \brief The whole of \a text as a finite number (std::stod syntax), or nothing ("", "1x", "nan",
 *  "inf" and out-of-range text are nothing). */
inline std::optional<double>
strictNumber(const std::string& text)
{
  std::size_t used = 0;
  double value = 0.;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception&)
  {
    return std::nullopt;
  }
  if (text.empty() || used != text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

/** \brief The whole of \a text as a whole number in [\a min, \a max] ("1e3" is 1000), or nothing. */
inline std::optional<long long>
strictWhole(const std::string& text, long long min, long long max)
{
  const std::optional<double> value = strictNumber(text);
  if (!value || *value != std::floor(*value) || *value < static_cast<double>(min) || *value > static_cast<double>(max))
    return std::nullopt;
  return static_cast<long long>(*value);
}

/** \brief strictNumber, or throw std::invalid_argument "<option> needs a number, not '<text>'". */
inline double
parseNumber(const std::string& option, const std::string& text)
{
  if (const std::optional<double> value = strictNumber(text))
    return *value;
  throw std::invalid_argument(option + " needs a number, not '" + text + "'");
}

/** \brief A whole number in [\a min, \a max], or throw std::invalid_argument: parseNumber's message
 *  for a non-number, else "<option> needs a whole number in [<min>, <max>], not '<text>'". */
inline long long
parseWhole(const std::string& option, const std::string& text, long long min, long long max)
{
  if (const std::optional<long long> value = strictWhole(text, min, max))
    return *value;
  parseNumber(option, text);  // throws its message when the text is no number at all
  throw std::invalid_argument(option + " needs a whole number in [" + std::to_string(min) + ", " + std::to_string(max) +
                              "], not '" + text + "'");
}

/** \brief A count: a whole number in [\a min, 2^31 - 1], or throw std::invalid_argument: parseNumber's
 *  message for a non-number, else "<option> needs a whole number >= <min>, not '<text>'". */
inline int
parseCount(const std::string& option, const std::string& text, int min)
{
  if (const std::optional<long long> value = strictWhole(text, min, 2147483647))
    return static_cast<int>(*value);
  parseNumber(option, text);  // throws its message when the text is no number at all
  throw std::invalid_argument(option + " needs a whole number >= " + std::to_string(min) + ", not '" + text + "'");
}

// ---------------------------------------------------------------------------------------------
// The command line

/** \brief A tool's options: switches (no value) and options that take the next argument. A value
 *  handler gets the option's name (for its messages) and its value, and throws
 *  std::invalid_argument on a bad value. \a unknown_hint ends the message for an unknown option. */
struct OptionTable
{
  std::map<std::string, std::function<void()>> switches;
  std::map<std::string, std::function<void(const std::string& option, const std::string& value)>> values;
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
walkOptions(int argc, char** argv, const OptionTable& table, std::vector<std::string>& positional,
            OptionStyle style = OptionStyle::Dash)
{
  const bool double_dash = style == OptionStyle::DoubleDash;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h")
      return true;
    if (const auto flag = table.switches.find(arg); flag != table.switches.end())
    {
      flag->second();
      continue;
    }
    if (double_dash ? arg.rfind("--", 0) != 0 : arg.empty() || arg[0] != '-')
    {
      positional.push_back(arg);
      continue;
    }
    const auto option = table.values.find(arg);
    const bool known = option != table.values.end();
    if (!known && !double_dash)
      throw std::invalid_argument("unknown option " + arg + table.unknown_hint);
    if (i + 1 >= argc)
      throw std::invalid_argument((double_dash ? "option " : "") + arg + " needs a value");
    const std::string value = argv[++i];
    if (!known)
      throw std::invalid_argument("unknown option " + arg + table.unknown_hint);
    option->second(arg, value);
  }
  return false;
}

/** \brief walkOptions for a tool of two positional arguments (IN and OUT, or as \a names names
 *  them), into \a in and \a out. Throws std::invalid_argument "expected <names> (see --help)"
 *  unless there are exactly two.
 *  \return whether help was asked for (\a in and \a out then untouched). */
inline bool
walkInOut(int argc, char** argv, const OptionTable& table, std::string& in, std::string& out,
          OptionStyle style = OptionStyle::Dash, const std::string& names = "IN and OUT")
{
  std::vector<std::string> positional;
  if (walkOptions(argc, argv, table, positional, style))
    return true;
  if (positional.size() != 2)
    throw std::invalid_argument("expected " + names + " (see --help)");
  in = positional[0];
  out = positional[1];
  return false;
}

/** \brief The start every tool's main() shares: \a parse reads the command line and returns true
 *  when it printed the help and the tool is done; a mistake it throws is printed as one line,
 *  "error: <what()>", on stderr. Returns the exit code to stop with (0 after the help, 2 after a
 *  mistake), or -1 to go on. PCL's own console output is silenced from then on: the tool reports
 *  every failure in one line of its own. */
inline int
readCommandLine(const std::function<bool()>& parse)
{
  try
  {
    if (parse())
      return 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  return -1;
}

// ---------------------------------------------------------------------------------------------
// Files

/** \brief pcl_decoration::loadInputCloud; on failure prints "<error_prefix><why>" as one line on
 *  stderr and returns false. \a mesh_samples and \a seed: the points sampled from a mesh input. */
inline bool
loadInput(const std::string& path, pcl::PointCloud<pcl::PointXYZL>& cloud, pcl_decoration::InputCloudInfo& info,
          const std::string& error_prefix, std::size_t mesh_samples = 100000, std::uint32_t seed = 1)
{
  if (pcl_decoration::loadInputCloud(path, cloud, info, mesh_samples, seed))
    return true;
  std::cerr << error_prefix << info.error << "\n";
  return false;
}

/** \brief Removes the (partial) output file \a path, never a directory (std::remove would take an
 *  empty one: an output path that names a folder must leave the folder alone). */
inline void
removeFile(const std::string& path)
{
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec))
    std::remove(path.c_str());
}

/** \brief Files written all or nothing: each is written to a temporary file beside its path
 *  (stage ()), and only when every one was written are they renamed over their paths (commit ()).
 *  A failure anywhere, or a destruction before commit (), removes the temporary files: an earlier
 *  file at any of the paths is left as it was and no partial file appears under a path (a process
 *  killed mid-write leaves at most a hidden ".NAME.XXXXXX" beside it). A path that is a symbolic
 *  link is written through to the file it names. */
class StagedOutputs
{
public:
  StagedOutputs() = default;
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  ~StagedOutputs() { discard(); }

  /** \brief Removes the staged temporary files (nothing is renamed). */
  void
  discard()
  {
    for (const auto& file : staged_)
      std::remove(file.second.c_str());
    staged_.clear();
  }

  /** \brief Writes the file for \a path by \a write (given the temporary path; false or an
   *  exception is a failure). False when the temporary cannot be made or written. */
  bool
  stage(const std::string& path, const std::function<bool(const std::string&)>& write)
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path target(path);
    if (fs::is_symlink(target, ec))
    {
      target = fs::weakly_canonical(target, ec);
      if (ec)
        return false;
    }
    if (fs::is_directory(target, ec))
      return false;
    const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    std::string pattern = (folder / ("." + target.filename().string() + ".XXXXXX")).string();
    // A file size limit (ulimit -f) then fails the write instead of killing the process, so the
    // temporary is removed like after any other failed write.
    std::signal(SIGXFSZ, SIG_IGN);
    const int fd = ::mkstemp(pattern.data());
    if (fd < 0)
      return false;
    ::close(fd);
    staged_.emplace_back(target.string(), pattern);
    bool ok = false;
    try
    {
      ok = write(pattern);
    }
    catch (const std::exception&)
    {
      ok = false;
    }
    // mkstemp makes the file private (0600): give it the mode a newly created file would have.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return ok && ::chmod(pattern.c_str(), 0666 & ~mask) == 0;
  }

  /** \brief Renames every staged file over its path. False when a rename fails (the files not yet
   *  renamed are removed; those already renamed stay). */
  bool
  commit()
  {
    for (const auto& file : staged_)
      if (std::rename(file.second.c_str(), file.first.c_str()) != 0)
      {
        discard();
        return false;
      }
    staged_.clear();
    return true;
  }

private:
  std::vector<std::pair<std::string, std::string>> staged_;  ///< (path, temporary)
};

/** \brief Writes \a cloud as a binary PCD file at \a path (PCL throws on an unopenable path,
 *  returns non-zero on a failed write: both are false). */
template <typename PointT>
bool
writePCD(const std::string& path, const pcl::PointCloud<PointT>& cloud)
{
  return pcl::io::savePCDFileBinary(path, cloud) == 0;
}

/** \brief Writes \a cloud as a binary PCD at \a path, all or nothing (StagedOutputs); prints
 *  nothing. */
template <typename PointT>
bool
savePCD(const std::string& path, const pcl::PointCloud<PointT>& cloud)
{
  StagedOutputs out;
  return out.stage(path, [&](const std::string& file) { return writePCD(file, cloud); }) && out.commit();
}

/** \brief The formats of a labelled cloud, by the extension of its path (any case). */
enum class LabelledFormat
{
  Pcd,   ///< .pcd: binary PCD, fields x y z label
  Ply,   ///< .ply: binary PLY, x y z, red green blue (a colour per part), float scalar_label
  Text,  ///< .txt, .xyz: a header line "# x y z label", then one line per point
  Unknown
};

inline LabelledFormat
labelledFormat(const std::string& path)
{
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".pcd")
    return LabelledFormat::Pcd;
  if (extension == ".ply")
    return LabelledFormat::Ply;
  if (extension == ".txt" || extension == ".xyz")
    return LabelledFormat::Text;
  return LabelledFormat::Unknown;
}

/** \brief Throws std::invalid_argument naming \a what when \a path has no labelled format's
 *  extension (checked before any work is done). */
inline void
requireLabelledFormat(const std::string& what, const std::string& path)
{
  if (labelledFormat(path) == LabelledFormat::Unknown)
    throw std::invalid_argument(what + " '" + path + "' has an unknown extension: use .pcd, .ply, .txt or .xyz");
}

/** \brief Whether \a a and \a b are the same existing file (also through links). */
inline bool
sameFile(const std::string& a, const std::string& b)
{
  std::error_code ec;
  return std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec) && std::filesystem::equivalent(a, b, ec);
}

/** \brief Throws std::invalid_argument when \a output names the same file as \a input (also
 *  through a link): writing it would destroy the input. */
inline void
requireOtherFile(const std::string& output, const std::string& input)
{
  if (sameFile(output, input))
    throw std::invalid_argument("'" + output + "' names the same file as '" + input + "': it would be overwritten");
}

/** \brief Whether an input field is written anew rather than carried to an output: an earlier
 *  label ("label", "scalar_label"), padding ("_" or unnamed) and, with \a heights, an earlier
 *  "height". */
inline bool
rewrittenField(const pcl::PCLPointField& f, bool heights)
{
  return f.name == "label" || f.name == "scalar_label" || f.name == "_" || f.name.empty() ||
         (heights && f.name == "height");
}

/** \brief A packed colour (PCL's "rgb" / "rgba", 4 bytes at \a at) as red, green, blue, alpha. */
inline std::array<std::uint8_t, 4>
unpackColour(const std::uint8_t* at)
{
  std::uint32_t packed = 0;
  std::memcpy(&packed, at, 4);
  return {static_cast<std::uint8_t>(packed >> 16), static_cast<std::uint8_t>(packed >> 8),
          static_cast<std::uint8_t>(packed), static_cast<std::uint8_t>(packed >> 24)};
}

/** \brief The input's own fields \a fields (InputCloudInfo::fields) with the labels of \a cloud (the
 *  same points in the same order): every field kept but an earlier label ("label", "scalar_label")
 *  and padding ("_"), then for a PLY a colour per part ("rgb") when the input has none, with
 *  \a heights (not null, one per point) a float "height" (replacing one of that name: each point's
 *  height above its limb's base surface, DecorationSegmentationPipeline::getHeights), and the
 *  label: a uint32 "label" for a PCD, a float "scalar_label" for a PLY (as writeLabelled). */
inline pcl::PCLPointCloud2
labelledFields(const pcl::PCLPointCloud2& fields, const pcl::PointCloud<pcl::PointXYZL>& cloud, LabelledFormat format,
               const std::vector<float>* heights = nullptr)
{
  const bool ply = format == LabelledFormat::Ply;
  bool coloured = false;
  pcl::PCLPointCloud2 out;
  out.width = fields.width;
  out.height = fields.height;
  out.is_dense = fields.is_dense;
  std::vector<std::pair<const pcl::PCLPointField*, std::uint32_t>> kept;  // (input field, its size)
  std::uint32_t offset = 0;
  for (const pcl::PCLPointField& f : fields.fields)
  {
    if (rewrittenField(f, heights != nullptr))
      continue;
    coloured = coloured || f.name == "rgb" || f.name == "rgba" || f.name == "red";
    const std::uint32_t size = f.count * static_cast<std::uint32_t>(pcl::getFieldSize(f.datatype));
    kept.emplace_back(&f, size);
    out.fields.push_back(f);
    out.fields.back().offset = offset;
    // PCL keeps a packed "rgb" in a float field, and its PLY writer reads it so: an integer one
    // (as some PCD writers give it) is the same four bytes.
    if (f.name == "rgb" && f.count == 1 && pcl::getFieldSize(f.datatype) == 4)
      out.fields.back().datatype = pcl::PCLPointField::FLOAT32;
    offset += size;
  }
  const auto addField = [&](const std::string& name, std::uint8_t datatype) {
    return pcl_decoration::appendPointField(out, name, datatype, offset);
  };
  const std::uint32_t colour_at = ply && !coloured ? addField("rgb", pcl::PCLPointField::FLOAT32) : 0;
  const std::uint32_t height_at = heights ? addField("height", pcl::PCLPointField::FLOAT32) : 0;
  const std::uint32_t label_at =
      addField(ply ? "scalar_label" : "label", ply ? pcl::PCLPointField::FLOAT32 : pcl::PCLPointField::UINT32);
  out.point_step = offset;
  out.row_step = out.point_step * out.width;
  out.data.resize(std::size_t(out.row_step) * out.height);
  for (std::size_t i = 0; i < cloud.size(); ++i)
  {
    const std::uint8_t* from = fields.data.data() + i * fields.point_step;
    std::uint8_t* to = out.data.data() + i * out.point_step;
    for (std::size_t k = 0; k < kept.size(); ++k)
      std::memcpy(to + out.fields[k].offset, from + kept[k].first->offset, kept[k].second);
    if (ply && !coloured)
    {
      const auto c = pcl_decoration::visualization::labelColour(cloud[i].label);
      const std::uint32_t packed = std::uint32_t(c[0]) << 16 | std::uint32_t(c[1]) << 8 | std::uint32_t(c[2]);
      std::memcpy(to + colour_at, &packed, 4);  // PCL's rgb: the packed bytes in a float field
    }
    if (heights)
      std::memcpy(to + height_at, &(*heights)[i], 4);
    if (ply)
    {
      const float label = static_cast<float>(cloud[i].label);
      std::memcpy(to + label_at, &label, 4);
    }
    else
      std::memcpy(to + label_at, &cloud[i].label, 4);
  }
  return out;
}

/** \brief Whether \a fields hold more than float x y z (and a label, and padding): only then has
 *  the output more to carry than x y z label. */
inline bool
moreThanXyz(const pcl::PCLPointCloud2& fields)
{
  for (const pcl::PCLPointField& f : fields.fields)
  {
    const bool xyz =
        (f.name == "x" || f.name == "y" || f.name == "z") && f.datatype == pcl::PCLPointField::FLOAT32 && f.count == 1;
    if (!xyz && !rewrittenField(f, false))
      return true;
  }
  return false;
}

/** \brief Appends to \a line the value of field \a f at \a at: an integer as such, a float or double
 *  in the shortest form that reads back to the same value. */
inline void
appendFieldValue(std::string& line, const pcl::PCLPointField& f, const std::uint8_t* at)
{
  char text[64];  // to_chars: NaN as "nan" or "-nan", which strtod reads back
  const auto put = [&](auto value) {
    std::memcpy(&value, at, sizeof(value));
    line.append(text, std::to_chars(text, text + sizeof(text), value).ptr);
  };
  switch (f.datatype)
  {
  case pcl::PCLPointField::INT8: put(std::int8_t()); break;
  case pcl::PCLPointField::UINT8: put(std::uint8_t()); break;
  case pcl::PCLPointField::INT16: put(std::int16_t()); break;
  case pcl::PCLPointField::UINT16: put(std::uint16_t()); break;
  case pcl::PCLPointField::INT32: put(std::int32_t()); break;
  case pcl::PCLPointField::UINT32: put(std::uint32_t()); break;
  case pcl::PCLPointField::INT64: put(std::int64_t()); break;
  case pcl::PCLPointField::UINT64: put(std::uint64_t()); break;
  case pcl::PCLPointField::FLOAT32: put(float()); break;
  case pcl::PCLPointField::FLOAT64: put(double()); break;
  default: line += "nan";
  }
}

/** \brief Writes \a cloud at \a path as text with the input's own fields \a fields: a header
 *  "# x y z ... label [height]" naming the columns, then a line per point. The fields are those
 *  labelledFields keeps, in their order, then the label and, with \a heights, the height; a field of several elements is a column each (name_0,
 *  name_1, ...), a packed colour ("rgb", "rgba") the columns red green blue (alpha) in 0-255. */
inline bool
writeTextWithFields(const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud,
                    const pcl::PCLPointCloud2& fields, const std::vector<float>* heights = nullptr)
{
  const pcl::PCLPointCloud2 blob = labelledFields(fields, cloud, LabelledFormat::Pcd, heights);
  std::vector<pcl::PCLPointField> columns;  // the label, then the height last, as writeLabelled
  for (const pcl::PCLPointField& f : blob.fields)
    if (!(heights && f.name == "height"))
      columns.push_back(f);
  if (heights)
    columns.push_back(blob.fields[static_cast<std::size_t>(pcl::getFieldIndex(blob, "height"))]);
  std::string header = "#";
  for (const pcl::PCLPointField& f : columns)
    if (f.name == "rgb" || f.name == "rgba")
      header += f.name == "rgb" ? " red green blue" : " red green blue alpha";
    else if (f.count > 1)
      for (std::uint32_t c = 0; c < f.count; ++c)
        header += " " + f.name + "_" + std::to_string(c);
    else
      header += " " + f.name;
  header += '\n';
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file)
    return false;
  bool ok = std::fputs(header.c_str(), file) >= 0;
  std::string line;
  for (std::size_t i = 0; ok && i < cloud.size(); ++i)
  {
    line.clear();
    const std::uint8_t* point = blob.data.data() + i * blob.point_step;
    for (const pcl::PCLPointField& f : columns)
    {
      const std::uint8_t* at = point + f.offset;
      if (f.name == "rgb" || f.name == "rgba")
      {
        const auto colour = unpackColour(at);
        for (std::size_t c = 0; c < (f.name == "rgba" ? 4u : 3u); ++c)
          line += std::to_string(colour[c]) + " ";
        continue;
      }
      const std::size_t size = pcl::getFieldSize(f.datatype);
      for (std::uint32_t c = 0; c < f.count; ++c)
      {
        appendFieldValue(line, f, at + c * size);
        line += ' ';
      }
    }
    line.back() = '\n';
    ok = std::fwrite(line.data(), 1, line.size(), file) == line.size();
  }
  ok = std::fflush(file) == 0 && ok;
  return std::fclose(file) == 0 && ok;
}

/** \brief Writes \a cloud at \a path as a binary PCD or PLY with the input's own fields \a fields
 *  and the \a heights (when not null) beside the label (labelledFields). */
inline bool
writeLabelledWithFields(const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud,
                        const pcl::PCLPointCloud2& fields, LabelledFormat format,
                        const std::vector<float>* heights = nullptr)
{
  const pcl::PCLPointCloud2 blob = labelledFields(fields, cloud, format, heights);
  if (format == LabelledFormat::Pcd)
    return pcl::PCDWriter().writeBinary(path, blob) == 0;
  return pcl::PLYWriter().writeBinary(path, blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), false) == 0;
}

/** \brief Writes \a cloud at \a path in the labelled format \a format (not Unknown). The PLY
 *  label is a float property named scalar_label: CloudCompare shows it as the scalar field
 *  "label", Open3D (open3d.t.io) reads it as "scalar_label"; the colour is for MeshLab. */
inline bool
writeLabelled(const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud, LabelledFormat format,
              const std::vector<float>* heights = nullptr)
{
  if (format == LabelledFormat::Pcd)
    return writePCD(path, cloud);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file)
    return false;
  bool ok = true;
  if (format == LabelledFormat::Ply)
  {
    ok = std::fprintf(file,
                      "ply\nformat binary_little_endian 1.0\ncomment pcl_decoration: scalar_label 0 body, k > 0 "
                      "decoration part k\nelement vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
                      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float scalar_label\n"
                      "end_header\n",
                      cloud.size()) > 0;
    std::vector<unsigned char> record(19);
    for (std::size_t i = 0; ok && i < cloud.size(); ++i)
    {
      const auto& q = cloud[i];
      const float values[3] = {q.x, q.y, q.z};
      const float label = static_cast<float>(q.label);
      const auto colour = pcl_decoration::visualization::labelColour(q.label);  // as the renders draw it
      std::memcpy(record.data(), values, 12);  // x86 and ARM Linux: little endian, as the header says
      std::memcpy(record.data() + 12, colour.data(), 3);
      std::memcpy(record.data() + 15, &label, 4);
      ok = std::fwrite(record.data(), 1, record.size(), file) == record.size();
    }
  }
  else
  {
    ok = std::fputs(heights ? "# x y z label height\n" : "# x y z label\n", file) >= 0;
    for (std::size_t i = 0; ok && i < cloud.size(); ++i)
      ok = std::fprintf(file, "%.9g %.9g %.9g %u", cloud[i].x, cloud[i].y, cloud[i].z, cloud[i].label) > 0 &&
           (!heights || std::fprintf(file, " %.9g", (*heights)[i]) > 0) && std::fputc('\n', file) != EOF;
  }
  ok = std::fflush(file) == 0 && ok;
  return std::fclose(file) == 0 && ok;
}

/** \brief A mesh's vertices and polygons with a label each (the input mesh labelled, or the faces
 *  of one part), as writeLabelledMesh writes them, with the vertices' own properties (colours,
 *  normals, ...) and, optionally, their heights. */
struct LabelledMesh
{
  std::vector<Eigen::Vector3f> vertices;
  std::vector<pcl::Vertices> polygons;
  pcl_decoration::MeshLabels labels;
  /** the mesh's vertex properties past x y z, one row per vertex (a PolygonMesh's cloud; empty
   *  when it has none) */
  pcl::PCLPointCloud2 properties;
  std::vector<float> heights;  ///< per vertex (the height of its sample, NaN where none), or empty
};

/** \brief Whether a vertex property of a mesh's cloud is carried to the output: not x y z (written
 *  from the vertices), nor an earlier label, padding, or (with \a heights) an earlier height. */
inline bool
carriedProperty(const pcl::PCLPointField& f, bool heights)
{
  return !(f.name == "x" || f.name == "y" || f.name == "z" || rewrittenField(f, heights));
}

/** \brief \a mesh with \a labels (transferLabelsToMesh), its vertices and polygons in its order,
 *  its vertex properties, and with \a sample_heights (not null: one per sample) each vertex's
 *  height taken from its sample (MeshLabels::vertex_samples). */
inline LabelledMesh
labelledMesh(const pcl::PolygonMesh& mesh, pcl_decoration::MeshLabels labels,
             const std::vector<float>* sample_heights = nullptr)
{
  pcl_decoration::MeshTriangles triangles;
  pcl_decoration::extractMeshTriangles(mesh, triangles);
  LabelledMesh out;
  out.vertices.reserve(triangles.vertices.size());
  for (const Eigen::Vector3d& v : triangles.vertices)
    out.vertices.push_back(v.cast<float>());
  out.polygons = mesh.polygons;
  if (std::size_t(mesh.cloud.width) * mesh.cloud.height == out.vertices.size() &&
      mesh.cloud.row_step == mesh.cloud.width * mesh.cloud.point_step)
    out.properties = mesh.cloud;
  if (sample_heights)
  {
    out.heights.assign(out.vertices.size(), std::numeric_limits<float>::quiet_NaN());
    for (std::size_t i = 0; i < out.vertices.size() && i < labels.vertex_samples.size(); ++i)
      if (labels.vertex_samples[i] >= 0)
        out.heights[i] = (*sample_heights)[static_cast<std::size_t>(labels.vertex_samples[i])];
  }
  out.labels = std::move(labels);
  return out;
}

/** \brief The polygons of \a mesh labelled \a label and the vertices they use (in their order),
 *  re-indexed, with their properties and heights: one part's own piece of the scan. */
inline LabelledMesh
meshPart(const LabelledMesh& mesh, std::uint32_t label)
{
  LabelledMesh part;
  const bool properties = !mesh.properties.data.empty();
  if (properties)
  {
    part.properties = mesh.properties;
    part.properties.data.clear();
  }
  std::vector<int> index(mesh.vertices.size(), -1);
  for (std::size_t f = 0; f < mesh.polygons.size(); ++f)
  {
    if (mesh.labels.faces[f] != label)
      continue;
    pcl::Vertices polygon;
    for (const pcl::index_t v : mesh.polygons[f].vertices)
    {
      if (v < 0 || static_cast<std::size_t>(v) >= mesh.vertices.size())
        continue;
      if (index[v] < 0)
      {
        index[v] = static_cast<int>(part.vertices.size());
        part.vertices.push_back(mesh.vertices[v]);
        part.labels.vertices.push_back(mesh.labels.vertices[v]);
        if (!mesh.heights.empty())
          part.heights.push_back(mesh.heights[v]);
        if (properties)
        {
          const auto* row = mesh.properties.data.data() + std::size_t(v) * mesh.properties.point_step;
          part.properties.data.insert(part.properties.data.end(), row, row + mesh.properties.point_step);
        }
      }
      polygon.vertices.push_back(index[v]);
    }
    part.polygons.push_back(polygon);
    part.labels.faces.push_back(label);
  }
  if (properties)
  {
    part.properties.width = static_cast<std::uint32_t>(part.vertices.size());
    part.properties.height = 1;
    part.properties.row_step = part.properties.width * part.properties.point_step;
  }
  return part;
}

/** \brief The PLY type of a PCL field type ("" for none). */
inline const char*
plyType(std::uint8_t datatype)
{
  switch (datatype)
  {
  case pcl::PCLPointField::INT8: return "char";
  case pcl::PCLPointField::UINT8: return "uchar";
  case pcl::PCLPointField::INT16: return "short";
  case pcl::PCLPointField::UINT16: return "ushort";
  case pcl::PCLPointField::INT32: return "int";
  case pcl::PCLPointField::UINT32: return "uint";
  case pcl::PCLPointField::FLOAT32: return "float";
  case pcl::PCLPointField::FLOAT64: return "double";
  default: return "";
  }
}

/** \brief Writes \a mesh as a binary PLY at \a path: each vertex x y z, its own properties (PLY
 *  names: normals nx ny nz, a packed colour red green blue [alpha]; a property of several elements
 *  one per element, name_0, name_1, ...), a colour per part when it has none of its own, the
 *  height when \a mesh has heights, and the float scalar_label (as writeLabelled); each face its
 *  vertex indices, the part's colour and scalar_label; vertices and faces in the mesh's order.
 *  MeshLab shows the vertex and face colours, CloudCompare the vertex scalar_label as the scalar
 *  field "label". */
inline bool
writeLabelledMesh(const std::string& path, const LabelledMesh& mesh)
{
  const bool heights = !mesh.heights.empty();
  std::vector<const pcl::PCLPointField*> carried;
  bool coloured = false;
  std::string vertex_header;
  for (const pcl::PCLPointField& f : mesh.properties.fields)
  {
    const std::size_t size = pcl::getFieldSize(f.datatype);
    if (!carriedProperty(f, heights) || *plyType(f.datatype) == '\0' ||
        f.offset + size * f.count > mesh.properties.point_step)
      continue;
    carried.push_back(&f);
    if ((f.name == "rgb" || f.name == "rgba") && size == 4 && f.count == 1)
    {
      coloured = true;
      vertex_header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
      if (f.name == "rgba")
        vertex_header += "property uchar alpha\n";
      continue;
    }
    const std::string name = f.name == "normal_x"   ? "nx"
                             : f.name == "normal_y" ? "ny"
                             : f.name == "normal_z" ? "nz"
                                                    : f.name;
    for (std::uint32_t c = 0; c < f.count; ++c)
      vertex_header += std::string("property ") + plyType(f.datatype) + " " + name +
                       (f.count > 1 ? "_" + std::to_string(c) : std::string()) + "\n";
  }
  if (!coloured)
    vertex_header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (heights)
    vertex_header += "property float height\n";
  vertex_header += "property float scalar_label\n";
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file)
    return false;
  std::size_t widest = 0;
  for (const pcl::Vertices& polygon : mesh.polygons)
    widest = std::max(widest, polygon.vertices.size());
  const bool wide = widest > 255;  // more corners than a uchar counts
  bool ok = std::fprintf(file,
                         "ply\nformat binary_little_endian 1.0\ncomment pcl_decoration: scalar_label 0 body, "
                         "k > 0 decoration part k\nelement vertex %zu\nproperty float x\nproperty float y\n"
                         "property float z\n%selement face %zu\nproperty list %s int vertex_indices\n"
                         "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                         "property float scalar_label\nend_header\n",
                         mesh.vertices.size(), vertex_header.c_str(), mesh.polygons.size(), wide ? "int" : "uchar") > 0;
  std::vector<unsigned char> record;
  const auto put = [&record](const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    record.insert(record.end(), bytes, bytes + size);  // x86 and ARM Linux: little endian
  };
  const auto putLabel = [&put](std::uint32_t label, bool colour) {
    if (colour)
      put(pcl_decoration::visualization::labelColour(label).data(), 3);
    const float value = static_cast<float>(label);
    put(&value, 4);
  };
  for (std::size_t i = 0; ok && i < mesh.vertices.size(); ++i)
  {
    record.clear();
    put(mesh.vertices[i].data(), 12);
    const std::uint8_t* row = mesh.properties.data.data() + i * mesh.properties.point_step;
    for (const pcl::PCLPointField* f : carried)
      if ((f->name == "rgb" || f->name == "rgba") && f->count == 1 && pcl::getFieldSize(f->datatype) == 4)
        put(unpackColour(row + f->offset).data(), f->name == "rgba" ? 4 : 3);
      else
        put(row + f->offset, pcl::getFieldSize(f->datatype) * f->count);
    if (!coloured)
      put(pcl_decoration::visualization::labelColour(mesh.labels.vertices[i]).data(), 3);
    if (heights)
      put(&mesh.heights[i], 4);
    putLabel(mesh.labels.vertices[i], false);
    ok = std::fwrite(record.data(), 1, record.size(), file) == record.size();
  }
  for (std::size_t f = 0; ok && f < mesh.polygons.size(); ++f)
  {
    record.clear();
    const auto& corners = mesh.polygons[f].vertices;
    if (wide)
    {
      const std::int32_t count = static_cast<std::int32_t>(corners.size());
      put(&count, 4);
    }
    else
    {
      const unsigned char count = static_cast<unsigned char>(corners.size());
      put(&count, 1);
    }
    for (const pcl::index_t v : corners)
    {
      const std::int32_t index = static_cast<std::int32_t>(v);
      put(&index, 4);
    }
    putLabel(mesh.labels.faces[f], true);
    ok = std::fwrite(record.data(), 1, record.size(), file) == record.size();
  }
  ok = std::fflush(file) == 0 && ok;
  return std::fclose(file) == 0 && ok;
}

/** \brief Stages \a cloud for \a path in the format its extension names (labelledFormat); with the
 *  input's own fields \a fields (not null, the same points) beside the label in a PCD or PLY, and
 *  with \a heights (not null, one per point) a float field "height" there (labelledFields; on
 *  \a cloud's x y z when the input has no fields of its own), in a text format a last column. */
inline bool
stageLabelled(StagedOutputs& out, const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud,
              const pcl::PCLPointCloud2* fields = nullptr, const std::vector<float>* heights = nullptr)
{
  const LabelledFormat format = labelledFormat(path);
  const bool text = format == LabelledFormat::Text;
  const bool own = fields && std::size_t(fields->width) * fields->height == cloud.size();
  pcl::PCLPointCloud2 xyz;
  if (heights && !text && !own)
  {
    pcl::PointCloud<pcl::PointXYZ> points;
    pcl::copyPointCloud(cloud, points);
    pcl::toPCLPointCloud2(points, xyz);
  }
  const pcl::PCLPointCloud2* kept = own ? fields : &xyz;
  const bool more = own && moreThanXyz(*fields);
  const bool with_fields = !text && (heights || more);
  return format != LabelledFormat::Unknown && out.stage(path, [&](const std::string& file) {
    if (text && more)
      return writeTextWithFields(file, cloud, *fields, heights);
    return with_fields ? writeLabelledWithFields(file, cloud, *kept, format, heights)
                       : writeLabelled(file, cloud, format, text ? heights : nullptr);
  });
}

/** \brief Writes \a cloud at \a path in the format its extension names, all or nothing. */
inline bool
saveLabelled(const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud)
{
  StagedOutputs out;
  return stageLabelled(out, path, cloud) && out.commit();
}
}  // namespace pcl_decoration_tools
