/**
 * \file mesh_formats.cpp
 * \brief OBJ and STL readers (detail/mesh_formats.h): plain parsers that never throw on a bad file
 *        and bound every count by the file's size before allocating.
 */

#include "detail/mesh_formats.h"

#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace pcl_decoration
{
namespace detail
{
namespace
{
/** \brief \a word as a finite float; false when it is not one (trailing characters included). */
bool
parseFloat(const std::string& word, float& value)
{
  std::istringstream in(word);
  double v = 0.;
  char rest = 0;
  if (!(in >> v) || in >> rest || !std::isfinite(v) || std::fabs(v) > 3.4e38)
    return false;
  value = static_cast<float>(v);
  return true;
}

/** \brief The vertex index of an OBJ face corner "a", "a/t", "a//n" or "a/t/n" (1-based, or
 *  negative: counted back from the \a vertex_count vertices read so far); -1 when malformed. */
long long
objCorner(const std::string& word, std::size_t vertex_count)
{
  const std::string first = word.substr(0, word.find('/'));
  std::istringstream in(first);
  long long index = 0;
  char rest = 0;
  if (first.empty() || !(in >> index) || in >> rest || index == 0)
    return -1;
  const long long zero_based = index > 0 ? index - 1 : static_cast<long long>(vertex_count) + index;
  return zero_based >= 0 ? zero_based : -1;
}

void
finish(const pcl::PointCloud<pcl::PointXYZ>& vertices, pcl::PolygonMesh& mesh)
{
  pcl::toPCLPointCloud2(vertices, mesh.cloud);
}
}  // namespace

bool
readObjMesh(const std::string& path, pcl::PolygonMesh& mesh, std::string& error)
{
  mesh = pcl::PolygonMesh();
  std::ifstream in(path);
  pcl::PointCloud<pcl::PointXYZ> vertices;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line))
  {
    ++line_number;
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword))
      continue;
    if (keyword == "v")
    {
      std::string x, y, z;
      pcl::PointXYZ p;
      if (!(words >> x >> y >> z) || !parseFloat(x, p.x) || !parseFloat(y, p.y) || !parseFloat(z, p.z))
      {
        error = "line " + std::to_string(line_number) + ": a vertex needs three finite numbers";
        return false;
      }
      vertices.push_back(p);
    }
    else if (keyword == "f")
    {
      pcl::Vertices face;
      std::string corner;
      while (words >> corner)
      {
        const long long index = objCorner(corner, vertices.size());
        if (index < 0 || index > 0x7fffffffLL)
        {
          error = "line " + std::to_string(line_number) + ": bad face corner '" + corner + "'";
          return false;
        }
        face.vertices.push_back(static_cast<pcl::index_t>(index));
      }
      if (face.vertices.size() < 3)
      {
        error = "line " + std::to_string(line_number) + ": a face needs three corners";
        return false;
      }
      mesh.polygons.push_back(face);
    }
  }
  if (vertices.empty())
  {
    error = "no vertex ('v x y z' lines) in the OBJ file";
    return false;
  }
  finish(vertices, mesh);
  return true;
}

bool
readStlMesh(const std::string& path, std::uint64_t file_size, pcl::PolygonMesh& mesh, std::string& error)
{
  mesh = pcl::PolygonMesh();
  std::ifstream in(path, std::ios::binary);
  char header[84] = {};
  pcl::PointCloud<pcl::PointXYZ> vertices;
  const auto addTriangle = [&](const float(&corners)[9]) {
    pcl::Vertices face;
    for (int c = 0; c < 3; ++c)
    {
      face.vertices.push_back(static_cast<pcl::index_t>(vertices.size()));
      vertices.push_back(pcl::PointXYZ(corners[3 * c], corners[3 * c + 1], corners[3 * c + 2]));
    }
    mesh.polygons.push_back(face);
  };
  // Binary when the size is exactly that of its triangle count (an ASCII header may also start
  // with "solid", as some binary writers put there).
  std::uint32_t count = 0;
  if (file_size >= 84 && in.read(header, 84))
  {
    std::memcpy(&count, header + 80, 4);
    if (file_size == 84 + 50 * std::uint64_t(count))
    {
      char record[50];
      for (std::uint32_t t = 0; t < count && in.read(record, 50); ++t)
      {
        float corners[9];
        std::memcpy(corners, record + 12, 36);  // after the normal; little endian, as STL says
        for (const float v : corners)
          if (!std::isfinite(v))
          {
            error = "triangle " + std::to_string(t + 1) + " has a non-finite corner";
            return false;
          }
        addTriangle(corners);
      }
      if (mesh.polygons.size() != count || count == 0)
      {
        error = count == 0 ? "the STL file has no triangle" : "truncated STL file";
        return false;
      }
      finish(vertices, mesh);
      return true;
    }
  }
  // ASCII: "solid", then "vertex x y z" lines, three a facet.
  in.clear();
  in.seekg(0);
  std::string line, keyword;
  std::getline(in, line);
  std::istringstream(line) >> keyword;
  if (keyword != "solid")
  {
    error = "neither a binary STL (its size does not match its triangle count) nor an ASCII one (no 'solid')";
    return false;
  }
  float corners[9];
  int corner = 0;
  std::size_t line_number = 1;
  while (std::getline(in, line))
  {
    ++line_number;
    std::istringstream words(line);
    if (!(words >> keyword) || keyword != "vertex")
      continue;
    std::string x, y, z;
    if (!(words >> x >> y >> z) || !parseFloat(x, corners[3 * corner]) || !parseFloat(y, corners[3 * corner + 1]) ||
        !parseFloat(z, corners[3 * corner + 2]))
    {
      error = "line " + std::to_string(line_number) + ": a vertex needs three finite numbers";
      return false;
    }
    if (++corner == 3)
    {
      addTriangle(corners);
      corner = 0;
    }
  }
  if (mesh.polygons.empty() || corner != 0)
  {
    error = mesh.polygons.empty() ? "the STL file has no triangle" : "truncated STL file (a facet short of corners)";
    return false;
  }
  finish(vertices, mesh);
  return true;
}
}  // namespace detail
}  // namespace pcl_decoration
