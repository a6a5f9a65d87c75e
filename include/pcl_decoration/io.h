#pragma once
/**
 * \file io.h
 * \brief Reading the inputs of the tools: PCD, PLY or text point clouds, and PLY, OBJ or STL meshes whose
 *        surface is sampled to a point cloud (area-weighted), as a scanner would have produced.
 */

#include <pcl/PCLPointCloud2.h>
#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief The usable triangles of a mesh: its vertices, its polygons as fans of triangles
 *  (degenerate ones, and polygons with an out-of-range vertex, left out) and their running area. */
struct MeshTriangles
{
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<double> cumulative_area;  ///< area of triangles 0..t, for each t
  double
  area() const
  {
    return cumulative_area.empty() ? 0. : cumulative_area.back();
  }
};

/** \brief A point of a mesh's surface: its triangle and barycentric weights (summing to 1). */
struct MeshSurfacePoint
{
  std::size_t triangle = 0;
  Eigen::Vector3d weights = Eigen::Vector3d::Zero();
};

/** \brief The usable triangles of \a mesh. Returns false (PCL_ERROR) when its vertices have no
 *  valid x y z; \a triangles may then be empty without an error (check it). */
bool extractMeshTriangles(const pcl::PolygonMesh& mesh, MeshTriangles& triangles);

/** \brief \a count points uniformly by area on \a mesh (at least one triangle), deterministic for a
 *  \a seed: the same points as sampleMeshSurface. Throws std::bad_alloc when \a count cannot be held. */
void sampleMeshTriangles(const MeshTriangles& mesh, std::size_t count, std::uint32_t seed,
                         std::vector<MeshSurfacePoint>& samples);

/** \brief Position of a surface point of \a mesh. */
inline Eigen::Vector3d
meshSurfacePosition(const MeshTriangles& mesh, const MeshSurfacePoint& sample)
{
  const Eigen::Vector3i& t = mesh.triangles[sample.triangle];
  return sample.weights[0] * mesh.vertices[t[0]] + sample.weights[1] * mesh.vertices[t[1]] +
         sample.weights[2] * mesh.vertices[t[2]];
}

/** \brief Load a .ply, .obj or .stl mesh (STL: binary or ASCII). Never throws: on a missing, empty, truncated or garbage file,
 *  or one without faces, returns false with \a error set to one line naming the file and the problem. */
bool loadInputMesh(const std::string& path, pcl::PolygonMesh& mesh, std::string& error);

/** \brief Sample \a count points uniformly by area on the triangles of \a mesh (deterministic for
 *  a \a seed; degenerate triangles get no points). Returns false on a mesh with no usable triangle. */
bool sampleMeshSurface(const pcl::PolygonMesh& mesh, std::size_t count, std::uint32_t seed,
                       pcl::PointCloud<pcl::PointXYZ>& cloud);

/** \brief Appends to \a cloud's fields one named \a name of a single element of \a datatype at
 *  \a offset, and moves \a offset past it (the caller sets point_step from it at the end).
 *  Returns the new field's offset. */
std::uint32_t appendPointField(pcl::PCLPointCloud2& cloud, const std::string& name, std::uint8_t datatype,
                               std::uint32_t& offset);

/** \brief What loadInputCloud read. */
struct InputCloudInfo
{
  bool from_mesh = false;  ///< a mesh (PLY with faces, OBJ, STL): the cloud is sampled from its surface
  bool has_label = false;  ///< the file has a "label" (or PLY "scalar_label") field (else every label is 0)
  std::string error;       ///< one line naming the problem when loading failed
  /** the mesh itself when from_mesh (its vertices and faces, in the file's order), else null:
   *  the samples' labels go back onto it with transferLabelsToMesh (mesh_labels.h) */
  std::shared_ptr<const pcl::PolygonMesh> mesh;
  /** the file's own point fields (rgb, normals, intensity, ...: every point, in order) for a PCD or
   *  PLY point cloud, and for a text cloud with columns past x y z (float x y z, then each further
   *  column a double named by the header, "column_K" where it names none), else null: the tools
   *  write them back beside the label */
  std::shared_ptr<const pcl::PCLPointCloud2> fields;
};

/** \brief Load a .pcd or .ply point cloud (x y z; a "label" field when present goes to
 *  each point's label), a text cloud (.txt, .xyz, .asc: lines "x y z [more columns]", a column
 *  named "label" in a "# x y z ..." header read as the label, the other columns kept in
 *  info.fields), or a .ply, .obj or .stl mesh, whose
 *  surface is then sampled to \a mesh_samples points.
 *  Never throws: on a missing, empty, truncated or garbage file, or one with no points, returns
 *  false with info.error set, and leaves \a cloud empty. */
bool loadInputCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZL>& cloud, InputCloudInfo& info,
                    std::size_t mesh_samples = 100000, std::uint32_t seed = 1);
}  // namespace pcl_decoration
