#pragma once
/**
 * \file mesh_labels.h
 * \brief The labels of a mesh's own vertices and faces, carried over from labelled points sampled
 *        on its surface (the segmentation runs on the samples: io.h's loadInputCloud).
 */

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <vector>

namespace pcl_decoration
{
/** \brief A label per vertex and per polygon of a mesh, in the mesh's own order (0 the body,
 *  k > 0 decoration part k). */
struct MeshLabels
{
  std::vector<std::uint32_t> vertices;  ///< one per vertex of the mesh's cloud
  std::vector<std::uint32_t> faces;     ///< one per polygon of the mesh
  /** per vertex, the index in the samples of the sample it took its label from (-1: none), to
   *  carry any other per-sample value (a height) the same way */
  std::vector<int> vertex_samples;
};

/** \brief Carries the labels of \a samples (labelled points on the surface of \a mesh) to every
 *  vertex and every polygon of \a mesh, in their order.
 *
 *  A vertex takes the label of its nearest sample, a polygon the label of the sample nearest its
 *  centroid (the mean of its valid corners): the labels then follow the samples to within their
 *  spacing, and a polygon is labelled as its middle is, also when it spans a boundary. The search
 *  is an exact kd-tree search, one query after another: the same labels on every run. A
 *  vertex without a finite position, and a polygon without a valid corner, get 0 (the body). The
 *  transfer is the mesh half of the segment tool's mesh in, mesh out:
 *  \code
 *  pcl::PointCloud<pcl::PointXYZL> samples;  // loadInputCloud (path, samples, info): info.mesh
 *  // ... segment the samples, set samples[k].label ...
 *  pcl_decoration::MeshLabels labels;
 *  pcl_decoration::transferLabelsToMesh (*info.mesh, samples, labels);
 *  \endcode
 *  \return false (and empty \a labels) when \a samples has no finite point or \a mesh has no
 *  x y z vertices. */
bool transferLabelsToMesh(const pcl::PolygonMesh& mesh, const pcl::PointCloud<pcl::PointXYZL>& samples,
                          MeshLabels& labels);
}  // namespace pcl_decoration
