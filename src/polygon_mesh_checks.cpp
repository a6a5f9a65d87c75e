#include <pcl_decoration/polygon_mesh_checks.h>

#include <pcl/conversions.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

namespace pcl_decoration
{
namespace
{
/** \brief The vertex positions of \a mesh, false when it has no x y z. */
bool
positions(const pcl::PolygonMesh& mesh, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  const auto has = [&](const char* name) {
    return std::any_of(mesh.cloud.fields.begin(), mesh.cloud.fields.end(),
                       [&](const pcl::PCLPointField& f) { return f.name == name; });
  };
  if (!has("x") || !has("y") || !has("z"))
    return false;
  pcl::fromPCLPointCloud2(mesh.cloud, cloud);
  return true;
}

/** \brief Sum of \a term over the fan triangles of every polygon (vertices relative to the first
 *  vertex of the mesh, for accuracy far from the origin); NaN on a bad index. */
template <typename Term>
double
sumOverTriangles(const pcl::PolygonMesh& mesh, const Term& term)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (!positions(mesh, cloud))
    return std::numeric_limits<double>::quiet_NaN();
  if (cloud.empty())
    return 0.;
  const Eigen::Vector3d origin = cloud[0].getVector3fMap().cast<double>();
  const auto at = [&](pcl::index_t v) { return Eigen::Vector3d(cloud[v].getVector3fMap().cast<double>() - origin); };
  double sum = 0.;
  for (const auto& polygon : mesh.polygons)
  {
    for (const auto v : polygon.vertices)
      if (v < 0 || static_cast<std::size_t>(v) >= cloud.size())
        return std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 1; k + 1 < polygon.vertices.size(); ++k)
      sum += term(at(polygon.vertices[0]), at(polygon.vertices[k]), at(polygon.vertices[k + 1]));
  }
  return sum;
}
}  // namespace

std::string
MeshTopology::summary() const
{
  std::ostringstream line;
  line << vertices << " vertices, " << faces << " faces, " << edges << " edges; degenerate faces " << degenerate_faces
       << ", boundary edges " << boundary_edges << ", non-manifold edges " << non_manifold_edges
       << ", inconsistent edges " << inconsistent_edges << ", non-manifold vertices " << non_manifold_vertices
       << (closed() ? " (closed)" : " (not closed)");
  return line.str();
}

MeshTopology
checkClosedSurface(const pcl::PolygonMesh& mesh)
{
  MeshTopology t;
  t.vertices = static_cast<std::size_t>(mesh.cloud.width) * mesh.cloud.height;
  t.faces = mesh.polygons.size();
  // Directed edges (from, to) -> how many faces use them; and per vertex its faces' (previous, next).
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> fans(t.vertices);
  for (const auto& polygon : mesh.polygons)
  {
    std::vector<std::uint32_t> v;
    bool bad_index = false;
    for (const auto index : polygon.vertices)
    {
      bad_index = bad_index || index < 0 || static_cast<std::size_t>(index) >= t.vertices;
      v.push_back(static_cast<std::uint32_t>(index));
    }
    std::vector<std::uint32_t> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    if (v.size() < 3 || bad_index || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    {
      ++t.degenerate_faces;
      continue;
    }
    for (std::size_t k = 0; k < v.size(); ++k)
    {
      const std::uint32_t a = v[k], b = v[(k + 1) % v.size()], before = v[(k + v.size() - 1) % v.size()];
      ++directed[{a, b}];
      fans[a].emplace_back(before, b);
    }
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> undirected;
  for (const auto& [edge, count] : directed)
  {
    auto& u = undirected[{std::min(edge.first, edge.second), std::max(edge.first, edge.second)}];
    (edge.first < edge.second ? u.first : u.second) += count;
  }
  t.edges = undirected.size();
  for (const auto& [edge, count] : undirected)
  {
    const int total = count.first + count.second;
    if (total == 1)
      ++t.boundary_edges;
    else if (total > 2)
      ++t.non_manifold_edges;
    else if (count.first != 1)
      ++t.inconsistent_edges;
  }
  // A vertex is manifold when its faces, each linked to the one that shares its outgoing edge
  // (that face's incoming edge), form a single cycle.
  for (const auto& fan : fans)
  {
    if (fan.empty())
      continue;
    std::map<std::uint32_t, std::size_t> by_previous;
    bool ambiguous = false;
    for (std::size_t f = 0; f < fan.size(); ++f)
      ambiguous = !by_previous.emplace(fan[f].first, f).second || ambiguous;
    std::size_t visited = 0, f = 0;
    std::vector<char> seen(fan.size(), 0);
    while (!ambiguous && !seen[f])
    {
      seen[f] = 1;
      ++visited;
      const auto next = by_previous.find(fan[f].second);
      if (next == by_previous.end())
        break;
      f = next->second;
    }
    if (ambiguous || visited != fan.size() || f != 0)
      ++t.non_manifold_vertices;
  }
  return t;
}

double
meshVolume(const pcl::PolygonMesh& mesh)
{
  return sumOverTriangles(mesh, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   const Eigen::Vector3d& c) { return a.dot(b.cross(c)); }) /
         6.;
}

double
meshArea(const pcl::PolygonMesh& mesh)
{
  return sumOverTriangles(mesh, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    return 0.5 * (b - a).cross(c - a).norm();
  });
}
}  // namespace pcl_decoration
