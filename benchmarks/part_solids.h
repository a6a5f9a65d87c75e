#pragma once
/**
 * \file benchmarks/part_solids.h
 * \brief The closed solid of every decoration part, as the tools build them, shared by the
 *        benchmarks that time it (pipeline, hole_filling).
 */

#include <pcl_decoration/bspline_surface.h>
#include <pcl_decoration/decoration_solid.h>

#include <pcl/PointIndices.h>
#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace bench
{
/** \brief DecorationSolid of each of \a parts (its points with normals and its watertight mesh, the
 *  \a background as the surrounding points): the first error message, empty when all succeed. */
inline std::string
buildPartSolids(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const std::vector<pcl::PointIndices>& parts,
                const pcl::IndicesPtr& background, const pcl_decoration::BSplineSurface::ConstPtr& base)
{
  for (const auto& part : parts)
  {
    pcl_decoration::DecorationSolid<pcl::PointXYZ> solid;
    solid.setInputCloud(cloud);
    solid.setIndices(pcl::IndicesPtr(new pcl::Indices(part.indices)));
    solid.setSurroundingIndices(background);
    solid.setBaseSurface(base);
    pcl::PointCloud<pcl::PointNormal> points;
    pcl::PolygonMesh mesh;
    solid.compute(points, mesh);
    if (!solid.getErrorMessage().empty())
      return solid.getErrorMessage();
  }
  return std::string();
}
}  // namespace bench
