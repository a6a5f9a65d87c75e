#pragma once
/**
 * \file io.h
 * \brief Reading the inputs of the tools: PCD or PLY point clouds, and PLY triangle meshes whose
 *        surface is sampled to a point cloud (area-weighted), as a scanner would have produced.
 */

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <string>

namespace pcl_decoration
{
/** \brief Sample \a count points uniformly by area on the triangles of \a mesh (deterministic for
 *  a \a seed; degenerate triangles get no points). Returns false on a mesh with no usable triangle. */
bool sampleMeshSurface(const pcl::PolygonMesh& mesh, std::size_t count, std::uint32_t seed,
                       pcl::PointCloud<pcl::PointXYZ>& cloud);

/** \brief What loadInputCloud read. */
struct InputCloudInfo
{
  bool from_mesh = false;       ///< a PLY with faces: the cloud is sampled from its surface
  bool has_label = false;       ///< the file has a "label" field (else every label is 0)
  std::string error;            ///< one line naming the problem when loading failed
};

/** \brief Load a .pcd or .ply point cloud (x y z; a "label" field when present goes to
 *  each point's label), or a .ply triangle mesh, whose surface is then sampled to \a mesh_samples points.
 *  Never throws: on a missing, empty, truncated or garbage file, or one with no points, returns
 *  false with info.error set, and leaves \a cloud empty. */
bool loadInputCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZL>& cloud, InputCloudInfo& info,
                    std::size_t mesh_samples = 100000, std::uint32_t seed = 1);
}  // namespace pcl_decoration
