/**
 * \file text_cloud.cpp
 * \brief Text point clouds (.txt, .xyz, .asc): x y z and any further columns, one point a line.
 */

#include <pcl_decoration/io.h>

#include "detail/cloud_formats.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace pcl_decoration
{
namespace
{
/** \brief The columns of a text cloud past x y z (the label's left out) as fields beside float
 *  x y z: FLOAT64, named as the "# x y z ..." header names them ("column_K" for the K-th column
 *  where it has no name, or one already taken), NaN where a line is shorter than the longest.
 *  \a extras holds each line's values past its third, \a counts how many a line has. */
pcl::PCLPointCloud2
textColumns(const pcl::PointCloud<pcl::PointXYZL>& cloud, const std::vector<std::string>& names, long label_column,
            const std::vector<double>& extras, const std::vector<std::uint32_t>& counts)
{
  const std::size_t widest = *std::max_element(counts.begin(), counts.end());
  pcl::PCLPointCloud2 blob;
  blob.width = static_cast<std::uint32_t>(cloud.size());
  blob.height = 1;
  blob.is_dense = cloud.is_dense;
  std::vector<long> column_field(widest, -1);  // the offset of each extra column's field, -1 the label
  std::vector<std::string> taken = {"x", "y", "z", "label", "scalar_label", "_"};
  std::uint32_t offset = 0;
  for (const char* axis : {"x", "y", "z"})
    appendPointField(blob, axis, pcl::PCLPointField::FLOAT32, offset);
  for (std::size_t c = 0; c < widest; ++c)
  {
    const std::size_t column = c + 3;
    if (static_cast<long>(column) == label_column)
      continue;
    std::string name = column < names.size() ? names[column] : std::string();
    if (name.empty() || std::find(taken.begin(), taken.end(), detail::lowerCase(name)) != taken.end())
      name = "column_" + std::to_string(column + 1);
    taken.push_back(detail::lowerCase(name));
    column_field[c] = appendPointField(blob, name, pcl::PCLPointField::FLOAT64, offset);
  }
  blob.point_step = offset;
  blob.row_step = blob.point_step * blob.width;
  blob.data.resize(std::size_t(blob.row_step));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::size_t next = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i)
  {
    std::uint8_t* to = blob.data.data() + i * blob.point_step;
    std::memcpy(to, cloud[i].data, 12);
    for (std::size_t c = 0; c < widest; ++c)
      if (column_field[c] >= 0)
        std::memcpy(to + column_field[c], c < counts[i] ? &extras[next + c] : &nan, 8);
    next += counts[i];
  }
  return blob;
}
}  // namespace

namespace detail
{
bool
readTextCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZL>& cloud, bool& has_label,
              std::shared_ptr<const pcl::PCLPointCloud2>& fields, std::string& error)
{
  std::ifstream in(path);
  std::string line;
  std::size_t line_number = 0;
  long label_column = -1;
  std::vector<std::string> names;
  std::vector<double> values, extras;
  std::vector<std::uint32_t> counts;  // kept from the first line with a column past the third
  bool columns = false;
  const auto split = [](const std::string& text) {
    std::vector<std::string> words;
    std::string word;
    for (const char c : text + " ")
      if (c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r')
      {
        if (!word.empty())
          words.push_back(word);
        word.clear();
      }
      else
        word += c;
    return words;
  };
  while (std::getline(in, line))
  {
    ++line_number;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos)
      continue;
    if (line[first] == '#' || line.compare(first, 2, "//") == 0)
    {
      const std::size_t start = line.find_first_not_of("#/ \t", first);
      const std::vector<std::string> header = split(start == std::string::npos ? "" : line.substr(start));
      if (cloud.empty() && header.size() >= 3 && lowerCase(header[0]) == "x" && lowerCase(header[1]) == "y" &&
          lowerCase(header[2]) == "z")
      {
        names = header;
        label_column = -1;
        for (std::size_t k = 3; k < names.size(); ++k)
          if (lowerCase(names[k]) == "label")
            label_column = static_cast<long>(k);
      }
      continue;
    }
    const std::vector<std::string> words = split(line);
    values.clear();
    for (const std::string& word : words)
    {
      char* end = nullptr;
      const double value = std::strtod(word.c_str(), &end);
      values.push_back(end != word.c_str() && *end == '\0' ? value : std::numeric_limits<double>::quiet_NaN());
    }
    if (values.size() < 3 || !std::isfinite(values[0]) || !std::isfinite(values[1]) || !std::isfinite(values[2]))
    {
      error = "line " + std::to_string(line_number) + " does not start with three numbers x y z";
      return false;
    }
    pcl::PointXYZL p;
    p.x = static_cast<float>(values[0]);
    p.y = static_cast<float>(values[1]);
    p.z = static_cast<float>(values[2]);
    const double l =
        label_column >= 0 && static_cast<std::size_t>(label_column) < values.size() ? values[label_column] : 0.;
    p.label = labelOf(l);
    if (!columns && values.size() > 3 && !(values.size() == 4 && label_column == 3))
    {
      columns = true;
      counts.assign(cloud.size(), 0);  // the lines before had none
    }
    if (columns)
    {
      counts.push_back(static_cast<std::uint32_t>(values.size() - 3));
      extras.insert(extras.end(), values.begin() + 3, values.end());
    }
    cloud.push_back(p);
  }
  if (cloud.empty())
  {
    error = "no points";
    return false;
  }
  has_label = label_column >= 0;
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  if (columns)
    fields = std::make_shared<const pcl::PCLPointCloud2>(textColumns(cloud, names, label_column, extras, counts));
  return true;
}
}  // namespace detail
}  // namespace pcl_decoration
