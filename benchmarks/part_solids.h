#pragma once
/**
 * \file benchmarks/part_solids.h
 * \brief The closed solid of every decoration part, as the tools build them, shared by the
 *        benchmarks that time it (pipeline, hole_filling).
 */

#include <pcl_decoration/decoration_segmentation_pipeline.h>

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>

namespace bench
{
/** \brief The solid of each part of the \a pipeline's last segment() (its points with normals and
 *  its watertight mesh, DecorationSegmentationPipeline::computeSolid): the first error message,
 *  empty when all succeed. */
inline std::string
buildPartSolids(pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ>& pipeline)
{
  for (std::size_t p = 0; p < pipeline.getParts().size(); ++p)
  {
    pcl::PointCloud<pcl::PointNormal> points;
    pcl::PolygonMesh mesh;
    pipeline.computeSolid(p, points, mesh);
    if (!pipeline.getErrorMessage().empty())
      return pipeline.getErrorMessage();
  }
  return std::string();
}
}  // namespace bench
