#pragma once
/**
 * \file mesh_formats.h
 * \brief Readers of the mesh formats PCL has no VTK-free reader for: Wavefront OBJ and STL (binary
 *        and ASCII). Private to the data library (io.cpp): not installed.
 */

#include <pcl/PolygonMesh.h>

#include <cstdint>
#include <string>

namespace pcl_decoration
{
namespace detail
{
/** \brief A Wavefront OBJ file: its "v x y z" vertices (in order) and "f a b c ..." faces (indices
 *  1-based or negative for relative, "a/t/n" forms read as a); other lines ignored. False with
 *  \a error set on a malformed number or index (naming the line). \a mesh.polygons empty: the file
 *  is a cloud of its vertices. */
bool readObjMesh(const std::string& path, pcl::PolygonMesh& mesh, std::string& error);

/** \brief An STL file of \a file_size bytes: binary (80-byte header, a 32-bit triangle count and
 *  50 bytes a triangle, the size exactly that) or ASCII ("solid", then facets of three "vertex x y
 *  z" lines). Each triangle gets its own three vertices, in the file's order (STL shares none).
 *  False with \a error set on a size that does not match, a malformed line or no triangle. */
bool readStlMesh(const std::string& path, std::uint64_t file_size, pcl::PolygonMesh& mesh, std::string& error);
}  // namespace detail
}  // namespace pcl_decoration
