/**
 * \file io.cpp
 * \brief Loading the tools' inputs: PCD / PLY point clouds and PLY triangle meshes (sampled by area).
 *
 * PCL's readers trust the file header: on an empty or garbage PCD file PCDReader dereferences
 * past its buffers (a crash), and a header announcing 10^9 points makes both readers allocate
 * gigabytes before noticing the body is missing. So each header is parsed and checked here first
 * (keywords, field sizes, point counts against the bytes that follow; in an ASCII body every word
 * must be a number, as PCL reads any other word as 0), and only a sane file is handed to PCL.
 */

#include <pcl_decoration/io.h>

#include "detail/mesh_formats.h"

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

namespace pcl_decoration
{
namespace
{
/** \brief Headers longer than this are not headers. */
constexpr std::size_t kMaxHeaderBytes = 1 << 16;
/** \brief More points than this in a header is taken for garbage. */
constexpr std::uint64_t kMaxPoints = std::uint64_t(1) << 34;

std::string
lowerCase(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

/** \brief The header lines of a text-headed file, up to and including the line starting with
 *  \a last_keyword; \a body_offset is the byte after it. False when there is none in the first
 *  kMaxHeaderBytes or the header holds a NUL byte (binary garbage). */
bool
readHeaderLines(const std::string& path, const std::string& last_keyword, std::vector<std::string>& lines,
                std::uint64_t& body_offset)
{
  std::ifstream file(path, std::ios::binary);
  if (!file)
    return false;
  std::string line;
  std::uint64_t offset = 0;
  while (offset < kMaxHeaderBytes && std::getline(file, line))
  {
    offset += line.size() + 1;
    if (line.find('\0') != std::string::npos)
      return false;
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    lines.push_back(line);
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == last_keyword)
    {
      body_offset = offset;
      return true;
    }
  }
  return false;
}

/** \brief Reads one unsigned integer word, false unless the whole word is a number. */
bool
parseCount(const std::string& word, std::uint64_t& value)
{
  if (word.empty() || word.find_first_not_of("0123456789") != std::string::npos || word.size() > 15)
    return false;
  value = std::stoull(word);
  return true;
}

/** \brief Number of words on the last non-blank line after \a body_offset (PCL's ASCII reader
 *  accepts a last point cut short with a mere warning). */
std::uint64_t
lastLineWordCount(const std::string& path, std::uint64_t body_offset)
{
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  const std::uint64_t end = static_cast<std::uint64_t>(file.tellg());
  const std::uint64_t start = std::max(body_offset, end > kMaxHeaderBytes ? end - kMaxHeaderBytes : 0);
  std::string tail(end - std::min(end, start), '\0');
  file.seekg(static_cast<std::streamoff>(start));
  file.read(&tail[0], static_cast<std::streamsize>(tail.size()));
  const std::size_t last = tail.find_last_not_of(" \t\r\n");
  if (last == std::string::npos)
    return 0;
  const std::size_t newline = tail.find_last_of('\n', last);
  const std::size_t begin = newline == std::string::npos ? 0 : newline + 1;
  std::istringstream words(tail.substr(begin, last + 1 - begin));
  std::uint64_t count = 0;
  for (std::string word; words >> word;)
    ++count;
  return count;
}

/** \brief True when every word after \a body_offset is a number (std::strtod syntax: "nan" and
 *  "inf" too). PCL's ASCII readers turn a word that is no number into 0 without a word of warning;
 *  \a bad gets the first such word. */
bool
asciiBodyIsNumeric(const std::string& path, std::uint64_t body_offset, std::string& bad)
{
  std::ifstream file(path, std::ios::binary);
  file.seekg(static_cast<std::streamoff>(body_offset));
  for (std::string word; file >> word;)
  {
    char* end = nullptr;
    std::strtod(word.c_str(), &end);
    if (word.empty() || end != word.c_str() + word.size())
    {
      bad = word.size() > 20 ? word.substr(0, 20) + "..." : word;
      return false;
    }
  }
  return true;
}

/** \brief The keywords of a PCD header (PCL's PCD v0.7). */
struct PcdHeader
{
  std::vector<std::string> fields, types;
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_width = false, have_points = false;
  std::string data;
};

/** \brief Reads the header \a lines into \a header; false with \a error at a malformed line. */
bool
parsePcdHeader(const std::vector<std::string>& lines, PcdHeader& header, std::string& error)
{
  for (const std::string& line : lines)
  {
    std::istringstream words(line);
    std::string keyword, word;
    words >> keyword;
    if (keyword.empty() || keyword[0] == '#')
      continue;
    std::vector<std::string> values;
    while (words >> word)
      values.push_back(word);
    auto parseCounts = [&values](std::vector<std::uint64_t>& out) {
      for (const std::string& v : values)
      {
        std::uint64_t n = 0;
        if (!parseCount(v, n))
          return false;
        out.push_back(n);
      }
      return true;
    };
    bool ok = true;
    if (keyword == "VERSION" || keyword == "VIEWPOINT")
      continue;
    else if (keyword == "FIELDS" || keyword == "COLUMNS")
      header.fields = values;
    else if (keyword == "SIZE")
      ok = parseCounts(header.sizes);
    else if (keyword == "TYPE")
      header.types = values;
    else if (keyword == "COUNT")
      ok = parseCounts(header.counts);
    else if (keyword == "WIDTH")
      ok = header.have_width = values.size() == 1 && parseCount(values[0], header.width);
    else if (keyword == "HEIGHT")
      ok = values.size() == 1 && parseCount(values[0], header.height);
    else if (keyword == "POINTS")
      ok = header.have_points = values.size() == 1 && parseCount(values[0], header.points);
    else if (keyword == "DATA")
      ok = values.size() == 1 && !(header.data = values[0]).empty();
    else
      ok = false;
    if (!ok)
    {
      error = "malformed PCD header line '" + line + "'";
      return false;
    }
  }
  return true;
}

/** \brief Whether the body of a PCD file (from \a body_offset to \a file_size) holds the points
 *  its header announces, \a point_step bytes or \a values_per_point values each; false with
 *  \a error for a non-numeric ASCII value or an unknown DATA type. */
bool
pcdBodyIsComplete(const std::string& path, std::uint64_t file_size, std::uint64_t body_offset, const PcdHeader& header,
                  std::uint64_t point_step, std::uint64_t values_per_point, bool& complete, std::string& error)
{
  const std::uint64_t body = file_size - std::min(file_size, body_offset);
  const std::uint64_t points = header.points;
  std::string bad_word;
  if (header.data == "ascii" && !asciiBodyIsNumeric(path, body_offset, bad_word))
  {
    error = "malformed PCD file: '" + bad_word + "' is not a number";
    return false;
  }
  if (header.data == "ascii")  // at least one character per value, and a complete last line
    complete = body >= points * values_per_point && lastLineWordCount(path, body_offset) == values_per_point;
  else if (header.data == "binary")
    complete = body >= points * point_step;
  else if (header.data == "binary_compressed")
  {
    std::uint32_t sizes_of_block[2] = {0, 0};
    std::ifstream file(path, std::ios::binary);
    file.seekg(static_cast<std::streamoff>(body_offset));
    complete = body >= 8 && file.read(reinterpret_cast<char*>(sizes_of_block), 8) &&
               body >= 8 + std::uint64_t(sizes_of_block[0]) && sizes_of_block[1] == points * point_step;
  }
  else
  {
    error = "unknown PCD DATA type '" + header.data + "'";
    return false;
  }
  return true;
}

/** \brief Checks a PCD header (format of PCL's PCD v0.7) against the size of the file; \a points
 *  is the number of points it announces. */
bool
checkPcdHeader(const std::string& path, std::uint64_t file_size, std::uint64_t& points, std::string& error)
{
  std::vector<std::string> lines;
  std::uint64_t body_offset = 0;
  if (!readHeaderLines(path, "DATA", lines, body_offset))
  {
    error = "not a PCD file (no PCD header ending in a DATA line)";
    return false;
  }
  PcdHeader header;
  points = 0;
  if (!parsePcdHeader(lines, header, error))
    return false;
  if (header.counts.empty())
    header.counts.assign(header.fields.size(), 1);
  const std::size_t field_count = header.fields.size();
  if (header.fields.empty() || header.sizes.size() != field_count || header.types.size() != field_count ||
      header.counts.size() != field_count || !header.have_width)
  {
    error = "malformed PCD header (FIELDS, SIZE, TYPE, COUNT or WIDTH missing or inconsistent)";
    return false;
  }
  std::uint64_t point_step = 0, values_per_point = 0;
  for (std::size_t f = 0; f < field_count; ++f)
  {
    const std::uint64_t s = header.sizes[f];
    const std::string& type = header.types[f];
    const bool size_ok =
        (type == "F" && (s == 4 || s == 8)) || ((type == "I" || type == "U") && (s == 1 || s == 2 || s == 4 || s == 8));
    if (!size_ok || header.counts[f] == 0 || header.counts[f] > 4096)
    {
      error = "malformed PCD header (field '" + header.fields[f] + "' has an invalid TYPE, SIZE or COUNT)";
      return false;
    }
    point_step += s * header.counts[f];
    values_per_point += header.counts[f];
  }
  if (!header.have_points)
    header.points = header.width * header.height;
  points = header.points;
  if (header.width > kMaxPoints || header.height > kMaxPoints || points != header.width * header.height)
  {
    error = "malformed PCD header (POINTS is not WIDTH x HEIGHT)";
    return false;
  }
  if (points == 0)
  {
    error = "the file has no points";
    return false;
  }
  bool complete = true;
  if (!pcdBodyIsComplete(path, file_size, body_offset, header, point_step, values_per_point, complete, error))
    return false;
  if (!complete)
  {
    error = "truncated PCD file (the header announces " + std::to_string(points) +
            " points, the file is too short for them)";
    return false;
  }
  return true;
}

/** \brief Size in bytes of a PLY scalar type name, 0 when it is not one. */
std::uint64_t
plyTypeSize(const std::string& type)
{
  static const std::map<std::string, std::uint64_t> sizes{{"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},
                                                          {"short", 2}, {"ushort", 2},  {"int16", 2},  {"uint16", 2},
                                                          {"int", 4},   {"uint", 4},    {"int32", 4},  {"uint32", 4},
                                                          {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

/** \brief Checks a PLY header against the size of the file; \a has_faces tells whether it declares
 *  a non-empty face element, \a vertices the number of vertices it announces. */
bool
checkPlyHeader(const std::string& path, std::uint64_t file_size, std::uint64_t& vertices, bool& has_faces,
               std::string& error)
{
  std::vector<std::string> lines;
  std::uint64_t body_offset = 0;
  if (!readHeaderLines(path, "end_header", lines, body_offset) || lines.empty() || lines[0] != "ply")
  {
    error = "not a PLY file (no 'ply' header ending in end_header)";
    return false;
  }
  struct Element
  {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t min_bytes = 0;  ///< per item in binary, lists counted as empty (faces: triangles)
    std::uint64_t properties = 0;
    std::vector<std::string> names;
  };
  std::vector<Element> elements;
  std::string format;
  for (std::size_t l = 1; l < lines.size(); ++l)
  {
    std::istringstream words(lines[l]);
    std::vector<std::string> w;
    std::string word;
    while (words >> word)
      w.push_back(word);
    bool ok = true;
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info" || w[0] == "end_header")
      continue;
    if (w[0] == "format")
    {
      ok = w.size() == 3 && (w[1] == "ascii" || w[1] == "binary_little_endian" || w[1] == "binary_big_endian");
      format = ok ? w[1] : "";
    }
    else if (w[0] == "element")
    {
      Element element;
      ok = w.size() == 3 && parseCount(w[2], element.count) && element.count <= kMaxPoints;
      element.name = ok ? w[1] : "";
      elements.push_back(element);
    }
    else if (w[0] == "property" && !elements.empty())
    {
      Element& element = elements.back();
      if (w.size() == 5 && w[1] == "list")
      {
        ok = plyTypeSize(w[2]) > 0 && plyTypeSize(w[3]) > 0;
        // A face is a polygon: at least 3 vertex indices after the count.
        const bool polygon = element.name == "face" && (w[4] == "vertex_indices" || w[4] == "vertex_index");
        element.min_bytes += plyTypeSize(w[2]) + (polygon ? 3 * plyTypeSize(w[3]) : 0);
      }
      else
      {
        ok = w.size() == 3 && plyTypeSize(w[1]) > 0;
        element.min_bytes += plyTypeSize(w[1]);
      }
      element.names.push_back(w.back());
      ++element.properties;
    }
    else
      ok = false;
    if (!ok)
    {
      error = "malformed PLY header line '" + lines[l] + "'";
      return false;
    }
  }
  const auto vertex =
      std::find_if(elements.begin(), elements.end(), [](const Element& e) { return e.name == "vertex"; });
  if (format.empty() || vertex == elements.end())
  {
    error = "malformed PLY header (no format or no vertex element)";
    return false;
  }
  for (const char* axis : {"x", "y", "z"})
    if (std::find(vertex->names.begin(), vertex->names.end(), axis) == vertex->names.end())
    {
      error = std::string("the PLY vertices have no '") + axis + "' property";
      return false;
    }
  if (vertex->count == 0)
  {
    error = "the file has no points";
    return false;
  }
  std::uint64_t needed = 0;
  for (const Element& e : elements)
    needed += e.count * (format == "ascii" ? e.properties : e.min_bytes);  // ascii: a character per value
  if (file_size - std::min(file_size, body_offset) < needed)
  {
    error = "truncated PLY file (the header announces " + std::to_string(vertex->count) +
            " vertices, the file is too short for them)";
    return false;
  }
  std::string bad_word;
  if (format == "ascii" && !asciiBodyIsNumeric(path, body_offset, bad_word))
  {
    error = "malformed PLY file: '" + bad_word + "' is not a number";
    return false;
  }
  vertices = vertex->count;
  has_faces =
      std::any_of(elements.begin(), elements.end(), [](const Element& e) { return e.name == "face" && e.count > 0; });
  return true;
}

/** \brief Reads field \a field (first element) of point \a index of \a cloud as a double. */
double
fieldValue(const pcl::PCLPointCloud2& cloud, const pcl::PCLPointField& field, std::size_t index)
{
  const std::size_t row = index / cloud.width, column = index % cloud.width;
  const std::uint8_t* at = cloud.data.data() + row * cloud.row_step + column * cloud.point_step + field.offset;
  auto read = [at](auto value) {
    std::memcpy(&value, at, sizeof(value));
    return static_cast<double>(value);
  };
  switch (field.datatype)
  {
  case pcl::PCLPointField::INT8: return read(std::int8_t());
  case pcl::PCLPointField::UINT8: return read(std::uint8_t());
  case pcl::PCLPointField::INT16: return read(std::int16_t());
  case pcl::PCLPointField::UINT16: return read(std::uint16_t());
  case pcl::PCLPointField::INT32: return read(std::int32_t());
  case pcl::PCLPointField::UINT32: return read(std::uint32_t());
  case pcl::PCLPointField::INT64: return read(std::int64_t());
  case pcl::PCLPointField::UINT64: return read(std::uint64_t());
  case pcl::PCLPointField::FLOAT32: return read(float());
  case pcl::PCLPointField::FLOAT64: return read(double());
  default: return std::numeric_limits<double>::quiet_NaN();
  }
}

/** \brief The field named \a name, or nullptr. */
const pcl::PCLPointField*
findField(const pcl::PCLPointCloud2& cloud, const std::string& name)
{
  const int index = pcl::getFieldIndex(cloud, name);
  return index < 0 ? nullptr : &cloud.fields[index];
}

/** \brief True when the binary blob really holds width x height points with fields inside them. */
bool
consistentBlob(const pcl::PCLPointCloud2& cloud)
{
  const std::uint64_t points = std::uint64_t(cloud.width) * cloud.height;
  if (points == 0 || cloud.point_step == 0 ||
      std::uint64_t(cloud.row_step) < std::uint64_t(cloud.width) * cloud.point_step ||
      cloud.data.size() < std::uint64_t(cloud.row_step) * cloud.height)
    return false;
  return std::all_of(cloud.fields.begin(), cloud.fields.end(), [&cloud](const pcl::PCLPointField& f) {
    return f.offset + pcl::getFieldSize(f.datatype) <= cloud.point_step;
  });
}

/** \brief A label read as a number: its whole part when it is a finite number in 1..2^32-1, else 0
 *  (the background). */
std::uint32_t
labelOf(double value)
{
  return std::isfinite(value) && value > 0. && value <= double(std::numeric_limits<std::uint32_t>::max())
             ? static_cast<std::uint32_t>(value)
             : 0u;
}

/** \brief x y z (and the label when present) of a blob into \a cloud, same points, same order. */
bool
blobToLabelledCloud(const pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointXYZL>& cloud, bool& has_label,
                    std::string& error)
{
  const pcl::PCLPointField* x = findField(blob, "x");
  const pcl::PCLPointField* y = findField(blob, "y");
  const pcl::PCLPointField* z = findField(blob, "z");
  // "label" (PCD, PCL's PLY), else "scalar_label" (the tools' PLY, CloudCompare's scalar field "label").
  const pcl::PCLPointField* label = findField(blob, "label");
  if (!label)
    label = findField(blob, "scalar_label");
  if (!x || !y || !z)
  {
    error = "the file has no x, y and z fields";
    return false;
  }
  if (!consistentBlob(blob))
  {
    error = "the file's point data is inconsistent with its header";
    return false;
  }
  has_label = label != nullptr;
  const std::size_t n = std::size_t(blob.width) * blob.height;
  cloud.resize(n);
  cloud.width = blob.width;
  cloud.height = blob.height;
  cloud.is_dense = true;
  for (std::size_t i = 0; i < n; ++i)
  {
    pcl::PointXYZL& p = cloud[i];
    p.x = static_cast<float>(fieldValue(blob, *x, i));
    p.y = static_cast<float>(fieldValue(blob, *y, i));
    p.z = static_cast<float>(fieldValue(blob, *z, i));
    const double l = label ? fieldValue(blob, *label, i) : 0.;
    p.label = labelOf(l);
    cloud.is_dense = cloud.is_dense && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }
  return true;
}

/** \brief Runs a PCL reader silenced (its warnings about the camera element PCL writes into its
 *  own PLY files, its several lines on a malformed body: the caller reports one line instead).
 *  Catches whatever it throws. */
template <typename Reader>
int
quietRead(Reader read, std::string& error)
{
  const pcl::console::VERBOSITY_LEVEL level = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  int result = -1;
  try
  {
    result = read();
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  catch (...)
  {
    error = "unknown exception";
  }
  pcl::console::setVerbosityLevel(level);
  return result;
}

/** \brief A uniform double in [0, 1) from 53 random bits (the same on every platform). */
double
unitUniform(std::mt19937& generator)
{
  const std::uint64_t high = generator() >> 5, low = generator() >> 6;
  return (static_cast<double>(high) * 67108864.0 + static_cast<double>(low)) / 9007199254740992.0;
}
}  // namespace

bool
extractMeshTriangles(const pcl::PolygonMesh& mesh, MeshTriangles& out)
{
  out = MeshTriangles();
  const pcl::PCLPointField* fx = findField(mesh.cloud, "x");
  const pcl::PCLPointField* fy = findField(mesh.cloud, "y");
  const pcl::PCLPointField* fz = findField(mesh.cloud, "z");
  if (!fx || !fy || !fz || !consistentBlob(mesh.cloud))
  {
    PCL_ERROR("[pcl_decoration::extractMeshTriangles] the mesh has no valid x y z vertices.\n");
    return false;
  }
  const std::size_t vertex_count = std::size_t(mesh.cloud.width) * mesh.cloud.height;
  out.vertices.resize(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i)
    out.vertices[i] =
        Eigen::Vector3d(fieldValue(mesh.cloud, *fx, i), fieldValue(mesh.cloud, *fy, i), fieldValue(mesh.cloud, *fz, i));

  // Triangles (polygons as fans) with their areas; degenerate or invalid ones are left out.
  double total_area = 0.;
  for (const pcl::Vertices& polygon : mesh.polygons)
  {
    const auto& v = polygon.vertices;
    const bool valid = v.size() >= 3 && std::all_of(v.begin(), v.end(), [vertex_count](pcl::index_t index) {
                         return index >= 0 && static_cast<std::size_t>(index) < vertex_count;
                       });
    if (!valid)
      continue;
    for (std::size_t k = 1; k + 1 < v.size(); ++k)
    {
      const Eigen::Vector3d& a = out.vertices[v[0]];
      const double area = 0.5 * (out.vertices[v[k]] - a).cross(out.vertices[v[k + 1]] - a).norm();
      if (!(area > 0.) || !std::isfinite(area))
        continue;
      total_area += area;
      out.triangles.emplace_back(v[0], v[k], v[k + 1]);
      out.cumulative_area.push_back(total_area);
    }
  }
  return true;
}

void
sampleMeshTriangles(const MeshTriangles& mesh, std::size_t count, std::uint32_t seed,
                    std::vector<MeshSurfacePoint>& samples)
{
  samples.resize(count);
  std::mt19937 generator(seed);
  const double total_area = mesh.area();
  for (std::size_t i = 0; i < count; ++i)
  {
    const double r = unitUniform(generator) * total_area;
    const std::size_t t = std::min<std::size_t>(
        std::upper_bound(mesh.cumulative_area.begin(), mesh.cumulative_area.end(), r) - mesh.cumulative_area.begin(),
        mesh.triangles.size() - 1);
    // Uniform on the triangle: sqrt of the first variate for the distance from corner a.
    const double s = std::sqrt(unitUniform(generator)), u = unitUniform(generator);
    samples[i].triangle = t;
    samples[i].weights = Eigen::Vector3d(1. - s, s * (1. - u), s * u);
  }
}

bool
sampleMeshSurface(const pcl::PolygonMesh& mesh, std::size_t count, std::uint32_t seed,
                  pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  cloud.clear();
  MeshTriangles triangles;
  if (!extractMeshTriangles(mesh, triangles))
    return false;
  if (triangles.triangles.empty() || count == 0 || count > std::numeric_limits<std::uint32_t>::max())
  {
    PCL_ERROR("[pcl_decoration::sampleMeshSurface] %s.\n", triangles.triangles.empty()
                                                               ? "the mesh has no usable triangle"
                                                               : "the number of points must be in 1..2^32-1");
    return false;
  }

  std::vector<MeshSurfacePoint> samples;
  try
  {
    cloud.resize(count);
    sampleMeshTriangles(triangles, count, seed, samples);
  }
  catch (const std::exception&)  // bad_alloc, length_error
  {
    PCL_ERROR("[pcl_decoration::sampleMeshSurface] cannot allocate %zu points.\n", count);
    cloud.clear();
    return false;
  }
  for (std::size_t i = 0; i < count; ++i)
    cloud[i].getVector3fMap() = meshSurfacePosition(triangles, samples[i]).cast<float>();
  cloud.width = static_cast<std::uint32_t>(count);
  cloud.height = 1;
  cloud.is_dense = true;
  return true;
}

namespace
{
/** \brief The checks every input file passes first: it exists, is a regular, non-empty, readable file. */
bool
checkInputFile(const std::string& path, std::uint64_t& file_size, std::string& error)
{
  std::error_code ec;
  const std::filesystem::path file(path);
  if (!std::filesystem::exists(file, ec))
    error = "no such file";
  else if (!std::filesystem::is_regular_file(file, ec))
    error = "not a regular file";
  else
  {
    file_size = std::filesystem::file_size(file, ec);
    if (ec)
      error = "cannot read the file size: " + ec.message();
    else if (file_size == 0)
      error = "empty file";
    else if (!std::ifstream(path, std::ios::binary))
      error = "cannot open the file";
  }
  return error.empty();
}

/** \brief A PLY file of \a file_size bytes whose header was checked first (see the file's comment). */
bool
readPly(const std::string& path, std::uint64_t file_size, pcl::PolygonMesh& mesh, bool& has_faces, std::string& error)
{
  std::uint64_t vertices = 0;
  if (!checkPlyHeader(path, file_size, vertices, has_faces, error))
    return false;
  pcl::PLYReader reader;
  if (quietRead([&] { return reader.read(path, mesh); }, error) < 0 ||
      std::uint64_t(mesh.cloud.width) * mesh.cloud.height != vertices)
  {
    error = "truncated or malformed PLY file" + (error.empty() ? std::string() : ": " + error);
    return false;
  }
  return true;
}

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
    if (name.empty() || std::find(taken.begin(), taken.end(), lowerCase(name)) != taken.end())
      name = "column_" + std::to_string(column + 1);
    taken.push_back(lowerCase(name));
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

/** \brief A text cloud: one point a line, x y z its first three numbers (separated by spaces, tabs,
 *  commas or semicolons). Empty lines are skipped, and so are comment lines ('#', "//":
 *  CloudCompare's header); a comment line before the first point whose words start with x y z
 *  names the columns ("# x y z label"), and a column named "label" is read as the label. When a
 *  line has more columns than x y z (and the label), \a fields gets them all (textColumns), else it
 *  stays null. A line whose first three fields are not finite numbers is an error naming the line. */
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

/** \brief loadInputCloud without its guard against exceptions (bad_alloc on absurd sizes). */
bool
loadInputCloudUnguarded(const std::string& path, pcl::PointCloud<pcl::PointXYZL>& cloud, InputCloudInfo& info,
                        std::size_t mesh_samples, std::uint32_t seed)
{
  auto fail = [&](const std::string& message) {
    info.error = path + ": " + message;
    cloud.clear();
    return false;
  };

  std::uint64_t file_size = 0;
  std::string error;
  if (!checkInputFile(path, file_size, error))
    return fail(error);

  const std::string extension = lowerCase(std::filesystem::path(path).extension().string());
  if (extension == ".pcd")
  {
    std::uint64_t points = 0;
    if (!checkPcdHeader(path, file_size, points, error))
      return fail(error);
    pcl::PCLPointCloud2 blob;
    pcl::PCDReader reader;
    // PCL's ASCII reader returns what it could read of a truncated file: count the points.
    if (quietRead([&] { return reader.read(path, blob); }, error) < 0 ||
        std::uint64_t(blob.width) * blob.height != points)
      return fail("truncated or malformed PCD file" + (error.empty() ? std::string() : ": " + error));
    if (!blobToLabelledCloud(blob, cloud, info.has_label, error))
      return fail(error);
    info.fields = std::make_shared<const pcl::PCLPointCloud2>(std::move(blob));
    return true;
  }
  if (extension == ".ply" || extension == ".obj" || extension == ".stl")
  {
    bool has_faces = false;
    pcl::PolygonMesh mesh;
    const bool read = extension == ".ply"   ? readPly(path, file_size, mesh, has_faces, error)
                      : extension == ".obj" ? detail::readObjMesh(path, mesh, error)
                                            : detail::readStlMesh(path, file_size, mesh, error);
    if (!read)
      return fail(error);
    if (has_faces || !mesh.polygons.empty())
    {
      if (mesh_samples == 0)
        return fail("a mesh needs a positive number of surface samples");
      pcl::PointCloud<pcl::PointXYZ> samples;
      // Silenced: its PCL_ERROR would be a second line on the tool's stderr (info.error says it).
      if (quietRead([&] { return sampleMeshSurface(mesh, mesh_samples, seed, samples) ? 0 : -1; }, error) < 0)
        return fail("the mesh has no usable triangle");
      pcl::copyPointCloud(samples, cloud);  // labels 0
      info.from_mesh = true;
      info.mesh = std::make_shared<const pcl::PolygonMesh>(std::move(mesh));
      return true;
    }
    if (!blobToLabelledCloud(mesh.cloud, cloud, info.has_label, error))  // a PLY or OBJ of vertices only
      return fail(error);
    if (extension == ".ply")
      info.fields = std::make_shared<const pcl::PCLPointCloud2>(std::move(mesh.cloud));
    return true;
  }
  if (extension == ".txt" || extension == ".xyz" || extension == ".asc")
  {
    if (!readTextCloud(path, cloud, info.has_label, info.fields, error))
      return fail(error);
    return true;
  }
  return fail("unknown file type '" + extension + "' (expected .pcd, .ply, .obj, .stl, .txt, .xyz or .asc)");
}
}  // namespace

std::uint32_t
appendPointField(pcl::PCLPointCloud2& cloud, const std::string& name, std::uint8_t datatype, std::uint32_t& offset)
{
  pcl::PCLPointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = datatype;
  f.count = 1;
  cloud.fields.push_back(f);
  offset += static_cast<std::uint32_t>(pcl::getFieldSize(datatype));
  return f.offset;
}

bool
loadInputCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZL>& cloud, InputCloudInfo& info,
               std::size_t mesh_samples, std::uint32_t seed)
{
  cloud.clear();
  info = InputCloudInfo();
  try
  {
    return loadInputCloudUnguarded(path, cloud, info, mesh_samples, seed);
  }
  catch (const std::exception& e)
  {
    info = InputCloudInfo();
    info.error = path + ": " + e.what();
  }
  cloud.clear();
  return false;
}

bool
loadInputMesh(const std::string& path, pcl::PolygonMesh& mesh, std::string& error)
{
  mesh = pcl::PolygonMesh();
  error.clear();
  try
  {
    std::uint64_t file_size = 0;
    bool has_faces = false;
    const bool readable = checkInputFile(path, file_size, error);
    const std::string extension = lowerCase(std::filesystem::path(path).extension().string());
    if (readable && extension != ".ply" && extension != ".obj" && extension != ".stl")
      error = "a mesh must be a .ply, .obj or .stl file";
    else if (readable && extension == ".ply" && readPly(path, file_size, mesh, has_faces, error) && !has_faces &&
             mesh.polygons.empty())
      error = "the PLY file has no faces (a point cloud, not a mesh)";
    else if (readable && extension == ".obj" && detail::readObjMesh(path, mesh, error) && mesh.polygons.empty())
      error = "the OBJ file has no faces (a point cloud, not a mesh)";
    else if (readable && extension == ".stl")
      detail::readStlMesh(path, file_size, mesh, error);
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  if (error.empty())
    return true;
  error = path + ": " + error;
  mesh = pcl::PolygonMesh();
  return false;
}
}  // namespace pcl_decoration
