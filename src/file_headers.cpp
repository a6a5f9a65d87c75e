/**
 * \file file_headers.cpp
 * \brief The headers of PCD and PLY files, checked before PCL reads them.
 *
 * PCL's readers trust the file header: on an empty or garbage PCD file PCDReader dereferences
 * past its buffers (a crash), and a header announcing 10^9 points makes both readers allocate
 * gigabytes before noticing the body is missing. So each header is parsed and checked here first
 * (keywords, field sizes, point counts against the bytes that follow; in an ASCII body every word
 * must be a number, as PCL reads any other word as 0), and only a sane file is handed to PCL.
 */

#include "detail/cloud_formats.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace pcl_decoration
{
namespace
{
/** \brief Headers longer than this are not headers. */
constexpr std::size_t kMaxHeaderBytes = 1 << 16;
/** \brief More points than this in a header is taken for garbage. */
constexpr std::uint64_t kMaxPoints = std::uint64_t(1) << 34;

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
}  // namespace

namespace detail
{
std::string
lowerCase(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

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

namespace
{
/** \brief An element of a PLY header: its name, count and properties. */
struct PlyElement
{
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t min_bytes = 0;  ///< per item in binary, lists counted as empty (faces: triangles)
  std::uint64_t properties = 0;
  std::vector<std::string> names;
};

/** \brief The elements and the format of the PLY header \a lines (after "ply"); false and \a
 *  error on a malformed line. */
bool
parsePlyHeader(const std::vector<std::string>& lines, std::vector<PlyElement>& elements, std::string& format,
               std::string& error)
{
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
      PlyElement element;
      ok = w.size() == 3 && parseCount(w[2], element.count) && element.count <= kMaxPoints;
      element.name = ok ? w[1] : "";
      elements.push_back(element);
    }
    else if (w[0] == "property" && !elements.empty())
    {
      PlyElement& element = elements.back();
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
  return true;
}
}  // namespace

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
  std::vector<PlyElement> elements;
  std::string format;
  if (!parsePlyHeader(lines, elements, format, error))
    return false;
  const auto vertex =
      std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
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
  for (const PlyElement& e : elements)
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
  has_faces = std::any_of(elements.begin(), elements.end(),
                          [](const PlyElement& e) { return e.name == "face" && e.count > 0; });
  return true;
}
}  // namespace detail
}  // namespace pcl_decoration
