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
/** \brief The position in the search's cloud of the sample nearest \a q (-1 for a non-finite \a q):
 *  an exact kd-tree search, which stays fast for a vertex far from every sample (a stray vertex of
 *  no face). */
int
nearestSample(const pcl::KdTreeFLANN<pcl::PointXYZ>& search, const Eigen::Vector3d& q, pcl::Indices& index,
              std::vector<float>& distance)
{
  pcl::PointXYZ p;
  p.getVector3fMap() = q.cast<float>();
  if (!p.getVector3fMap().allFinite() || search.nearestKSearch(p, 1, index, distance) < 1)
    return -1;
  return index.front();
}
}  // namespace

bool
transferLabelsToMesh(const pcl::PolygonMesh& mesh, const pcl::PointCloud<pcl::PointXYZL>& samples, MeshLabels& labels)
{
  labels = MeshLabels();
  MeshTriangles triangles;
  if (!extractMeshTriangles(mesh, triangles))
    return false;
  std::vector<int> sample_index;  // of each finite sample in samples
  pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
  for (std::size_t k = 0; k < samples.size(); ++k)
  {
    const pcl::PointXYZL& p = samples[k];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
    {
      points->push_back(pcl::PointXYZ(p.x, p.y, p.z));
      sample_index.push_back(static_cast<int>(k));
    }
  }
  if (sample_index.empty())
    return false;
  pcl::KdTreeFLANN<pcl::PointXYZ> search;
  search.setInputCloud(points);

  pcl::Indices index;
  std::vector<float> distance;
  const auto finite = [](const Eigen::Vector3d& v) { return v.allFinite(); };
  const auto nearest = [&](const Eigen::Vector3d& q) {
    const int found = nearestSample(search, q, index, distance);
    return found < 0 ? -1 : sample_index[static_cast<std::size_t>(found)];
  };
  labels.vertices.resize(triangles.vertices.size(), 0u);
  labels.vertex_samples.resize(triangles.vertices.size(), -1);
  for (std::size_t i = 0; i < triangles.vertices.size(); ++i)
    if (finite(triangles.vertices[i]))
    {
      labels.vertex_samples[i] = nearest(triangles.vertices[i]);
      if (labels.vertex_samples[i] >= 0)
        labels.vertices[i] = samples[static_cast<std::size_t>(labels.vertex_samples[i])].label;
    }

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
    const int sample = corners > 0 ? nearest(centroid / static_cast<double>(corners)) : -1;
    if (sample >= 0)
      labels.faces[f] = samples[static_cast<std::size_t>(sample)].label;
  }
  return true;
}
}  // namespace pcl_decoration
