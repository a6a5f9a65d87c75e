/**
 * \file mesh_labels.cpp
 * \brief transferLabelsToMesh (mesh_labels.h): nearest labelled sample of each vertex and face.
 */

#include <pcl_decoration/io.h>
#include <pcl_decoration/mesh_labels.h>

#include <pcl/kdtree/kdtree_flann.h>

#include <cmath>
#include <vector>

namespace pcl_decoration
{
namespace
{
/** \brief The label of the sample nearest \a q (finite): an exact kd-tree search, which stays
 *  fast for a vertex far from every sample (a stray vertex of no face). */
std::uint32_t
nearestLabel(const pcl::KdTreeFLANN<pcl::PointXYZ>& search, const std::vector<std::uint32_t>& sample_labels,
             const Eigen::Vector3d& q, pcl::Indices& index, std::vector<float>& distance)
{
  pcl::PointXYZ p;
  p.getVector3fMap() = q.cast<float>();
  if (!p.getVector3fMap().allFinite() || search.nearestKSearch(p, 1, index, distance) < 1)
    return 0u;
  return sample_labels[index.front()];
}
}  // namespace

bool
transferLabelsToMesh(const pcl::PolygonMesh& mesh, const pcl::PointCloud<pcl::PointXYZL>& samples, MeshLabels& labels)
{
  labels = MeshLabels();
  MeshTriangles triangles;
  if (!extractMeshTriangles(mesh, triangles))
    return false;
  std::vector<std::uint32_t> sample_labels;
  pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
  for (const pcl::PointXYZL& p : samples)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
    {
      points->push_back(pcl::PointXYZ(p.x, p.y, p.z));
      sample_labels.push_back(p.label);
    }
  if (sample_labels.empty())
    return false;
  pcl::KdTreeFLANN<pcl::PointXYZ> search;
  search.setInputCloud(points);

  pcl::Indices index;
  std::vector<float> distance;
  const auto finite = [](const Eigen::Vector3d& v) { return v.allFinite(); };
  labels.vertices.resize(triangles.vertices.size(), 0u);
  for (std::size_t i = 0; i < triangles.vertices.size(); ++i)
    if (finite(triangles.vertices[i]))
      labels.vertices[i] = nearestLabel(search, sample_labels, triangles.vertices[i], index, distance);

  labels.faces.resize(mesh.polygons.size(), 0u);
  for (std::size_t f = 0; f < mesh.polygons.size(); ++f)
  {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    std::size_t corners = 0;
    for (const pcl::index_t v : mesh.polygons[f].vertices)
      if (v >= 0 && static_cast<std::size_t>(v) < triangles.vertices.size() && finite(triangles.vertices[v]))
      {
        centroid += triangles.vertices[v];
        ++corners;
      }
    if (corners > 0)
      labels.faces[f] = nearestLabel(search, sample_labels, centroid / static_cast<double>(corners), index, distance);
  }
  return true;
}
}  // namespace pcl_decoration
