#pragma once
/**
 * \file polygon_mesh_checks.h
 * \brief Checks of a closed solid given as a pcl::PolygonMesh: is it closed, manifold and
 *        consistently oriented, and what volume does it enclose (divergence theorem).
 */

#include <pcl/PolygonMesh.h>

#include <cstddef>
#include <string>

namespace pcl_decoration
{
/** \brief What checkClosedSurface found in a mesh. */
struct MeshTopology
{
  std::size_t vertices = 0;               ///< points of the mesh's cloud
  std::size_t faces = 0;                  ///< polygons
  std::size_t edges = 0;                  ///< distinct undirected edges
  std::size_t degenerate_faces = 0;       ///< fewer than 3 distinct vertices, or an index out of range
  std::size_t boundary_edges = 0;         ///< edges of one face only (a hole in the surface)
  std::size_t non_manifold_edges = 0;     ///< edges of more than two faces
  std::size_t inconsistent_edges = 0;     ///< edges of two faces that run the same way (orientation flips)
  std::size_t non_manifold_vertices = 0;  ///< vertices whose faces form more than one fan
  /** \brief Closed, manifold and consistently oriented: every edge shared by exactly two faces
   *  running opposite ways, every vertex one fan of faces, no degenerate face, at least one face. */
  bool
  closed() const
  {
    return faces > 0 && degenerate_faces == 0 && boundary_edges == 0 && non_manifold_edges == 0 &&
           inconsistent_edges == 0 && non_manifold_vertices == 0;
  }
  /** \brief One line: the counts. */
  std::string summary() const;
};

/** \brief The topology of \a mesh (polygons of any size; the positions are not looked at). */
MeshTopology checkClosedSurface(const pcl::PolygonMesh& mesh);

/** \brief Signed volume enclosed by \a mesh (divergence theorem over its triangles, polygons fanned
 *  from their first vertex): positive for a closed surface whose faces wind counter-clockwise seen
 *  from outside. NaN when the cloud has no x y z fields or an index is out of range. */
double meshVolume(const pcl::PolygonMesh& mesh);

/** \brief Total area of the faces of \a mesh (NaN as meshVolume). */
double meshArea(const pcl::PolygonMesh& mesh);
}  // namespace pcl_decoration
