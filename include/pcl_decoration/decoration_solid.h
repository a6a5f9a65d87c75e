#pragma once
/**
 * \file decoration_solid.h
 * \brief The closed solid of one decoration part (the paper's future work, §5; docs/design.md §1): its
 *        points on top, the base surface underneath as its backside, the rims joined; as a point
 *        cloud with normals and as a watertight triangle mesh.
 */

#include <pcl_decoration/bspline_surface.h>
#include <pcl_decoration/parameter_table.h>
#include <pcl_decoration/stage.h>

#include <pcl/PolygonMesh.h>
#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief The parameters of DecorationSolid. Zero lengths mean: derive from the part. */
struct DecorationSolidParameters
{
  double cell_size = 0.;      ///< side of the height-field cells (arc length); 0: about 6 part points per cell
  int rim_cells = 2;          ///< cells around the part whose surrounding points give the foot of its flank
  double min_thickness = 0.;  ///< the thinnest the solid gets (its rim walls); 0: 2e-4 R
};

/** \brief The fields of DecorationSolidParameters (names and ranges), for parameterTable(). */
ParameterTable<DecorationSolidParameters> parameterFields(const DecorationSolidParameters*);

/** \brief What DecorationSolid::compute measured. */
struct DecorationSolidInfo
{
  double cell_size = 0.;        ///< used
  std::size_t cells = 0;        ///< of the footprint (the part's cells, closed, and the rim)
  double footprint_area = 0.;   ///< on the base surface
  double max_height = 0.;       ///< tallest cell above the base
  std::size_t top_points = 0;   ///< points of the cloud: first the part's own (on top), ...
  std::size_t base_points = 0;  ///< ... then those on the base surface under it, ...
  std::size_t rim_points = 0;   ///< ... then those on the rim walls
};

namespace detail
{
/** \brief The non-template core of DecorationSolid: the part's points (\a part, columns x y z) and
 *  the surrounding points (\a around), each with its chart coordinates (s, theta, height above the
 *  base) on \a surface. Fills the solid's cloud and mesh; false with \a error set on failure. */
bool buildDecorationSolid(const BSplineSurface& surface, const Eigen::Matrix3Xd& part,
                          const Eigen::Matrix3Xd& part_chart, const Eigen::Matrix3Xd& around_chart,
                          const DecorationSolidParameters& parameters, pcl::PointCloud<pcl::PointNormal>& cloud,
                          pcl::PolygonMesh& mesh, DecorationSolidInfo& info, std::string& error);
}  // namespace detail

/** \brief DecorationSolid builds the closed solid of one decoration part on the limb's base surface
 *  (BSplineSurface): the paper's future work (§5), a solid model of each decoration, whose backside
 *  is the base surface under it (the surface that fills the hole it leaves, Fig. 15).
 *
 * A height field over the surface's chart (s, theta):
 * 1. the part's points (the indices) and, optionally, the points around it (setSurroundingIndices,
 *    typically the background: they give the foot of the part's flank, which lies below the part's
 *    half-height boundary; those higher than the part's highest point are strays and ignored) are
 *    projected; each point's height is r - rho(s, theta);
 * 2. cells of side about sqrt(6 / density of the part) (periodic around the limb) that hold part
 *    points make the footprint; one-cell gaps are closed, then rim_cells rings of cells are added
 *    around it, and cells touching only at a corner are joined (a manifold footprint);
 * 3. a cell's height is the median height of the points in it (the mean of its neighbours' where
 *    it has none, 0 at the rim where there is nothing), a grid node's the mean of its cells', at
 *    least min_thickness;
 * 4. the mesh: top vertices at the node's height along the surface's radial direction, bottom
 *    vertices on the base surface, two triangles per cell on each sheet and a wall quad on every
 *    footprint edge: closed, manifold and outward-oriented by construction (checkClosedSurface);
 * 5. the cloud: the part's own points on top (normals of the top sheet), base-surface points
 *    underneath at the part's density (normals into the limb, out of the solid), and points on the
 *    walls at that density too.
 *
 * \code
 * pcl_decoration::DecorationSolid<pcl::PointXYZ> solid;
 * solid.setInputCloud (cloud);
 * solid.setIndices (part);                           // one part of the pipeline
 * solid.setSurroundingIndices (background);          // optional: the flank's foot
 * solid.setBaseSurface (pipeline.getBaseSurface ());
 * pcl::PointCloud<pcl::PointNormal> points;
 * pcl::PolygonMesh mesh;
 * solid.compute (points, mesh);
 * double volume = pcl_decoration::meshVolume (mesh);  // polygon_mesh_checks.h
 * \endcode
 */
template <typename PointT>
class DecorationSolid : public SurfaceStage<DecorationSolid<PointT>, PointT>,
                        public ParameterSet<DecorationSolidParameters>
{
public:
  using Ptr = std::shared_ptr<DecorationSolid<PointT>>;
  using ConstPtr = std::shared_ptr<const DecorationSolid<PointT>>;
  DecorationSolid() = default;

  /** \brief Points around the part that measure its foot (default none: the solid ends at the
   *  part's points, its rim cells at the base). */
  void
  setSurroundingIndices(const pcl::IndicesConstPtr& indices)
  {
    surrounding_ = indices;
  }
  pcl::IndicesConstPtr
  getSurroundingIndices() const
  {
    return surrounding_;
  }

  /** \brief Build the solid: \a cloud its points with outward normals, \a mesh its closed surface
   *  (vertices x y z normal_x normal_y normal_z). On bad input (no cloud, surface or part points, a
   *  bad parameter) PCL_ERROR, getErrorMessage() and both empty. */
  void compute(pcl::PointCloud<pcl::PointNormal>& cloud, pcl::PolygonMesh& mesh);

  /** \brief What the last compute() measured. */
  const DecorationSolidInfo&
  getInfo() const
  {
    return info_;
  }

  static std::string
  getClassName()
  {
    return "DecorationSolid";
  }

protected:
  PCL_DECORATION_STAGE_USING(SurfaceStage<DecorationSolid<PointT>, PointT>);
  using StageBase::initSurfaceCompute;
  using StageBase::surface_;

private:
  /** \brief Positions and (s, theta, height) of the finite points among \a indices. */
  void project(const pcl::Indices& indices, Eigen::Matrix3Xd& points, Eigen::Matrix3Xd& chart) const;

  pcl::IndicesConstPtr surrounding_;
  DecorationSolidInfo info_;
};
}  // namespace pcl_decoration

// The template body is in impl/decoration_solid.hpp, instantiated in src/decoration_solid.cpp for
// pcl::PointXYZ, PointXYZI, PointXYZRGB, PointNormal and PointXYZL; include the .hpp for others.
