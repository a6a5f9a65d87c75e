#pragma once
/**
 * \file base_surface_hole_filling.h
 * \brief Hole filling on a limb's base surface (paper §3.4 and §5, Fig. 15; docs/design.md §1): points
 *        generated on the fitted base surface where the decoration was removed and where the scan
 *        left holes, at the density of the surrounding background.
 */

#include <pcl_decoration/bspline_surface.h>
#include <pcl_decoration/parameter_table.h>
#include <pcl_decoration/stage.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief The parameters of BaseSurfaceHoleFilling. Zero lengths mean: derive from the cloud, with
 *  g = 1 / sqrt(density) the mean spacing of the background (the side of the area per point). */
struct HoleFillingParameters
{
  double cell_size = 0.;          ///< side of the fine chart cells (arc length); 0: g / 2
  double density_cell_size = 0.;  ///< side of the cells the density is measured in; 0: 8 g
  double hole_radius = 1.;  ///< a spot farther than this many local spacings from every background point is a hole
  double min_hole_size =
      0.5;  ///< smallest hole filled, in the points its area holds at the density (smaller: the scan's own gaps)
  std::uint32_t seed = 1;  ///< of the jitter of the generated points
};

/** \brief The fields of HoleFillingParameters (names and ranges), for parameterTable(). */
ParameterTable<HoleFillingParameters> parameterFields(const HoleFillingParameters*);

namespace detail
{
/** \brief The non-template core of BaseSurfaceHoleFilling on n finite points: their chart
 *  coordinates (s, theta) on \a surface (columns) and whether each is background (kept) or not
 *  (removed decoration, which only tells where the scan reaches). Fills \a output with the
 *  generated points and \a chart_out with their (s, theta); \a mean_spacing gets the background's
 *  overall g. Returns false with \a error set on failure (outputs empty). */
bool fillChartHoles(const BSplineSurface& surface, const Eigen::Matrix2Xd& chart, const std::vector<char>& background,
                    const HoleFillingParameters& parameters, pcl::PointCloud<pcl::PointNormal>& output,
                    std::vector<Eigen::Vector2d>& chart_out, double& mean_spacing, std::string& error);
}  // namespace detail

/** \brief BaseSurfaceHoleFilling generates points on a limb's base surface (BSplineSurface, from
 *  BSplineSurfaceFitting) wherever the kept background leaves a hole: where decoration was
 *  removed (paper §3.4: "the decoration is removed and the holes are filled"; §5 and Fig. 15, the
 *  base surface under the decoration) and where the scan itself has holes, so that the completed
 *  background has none. Beyond the paper: it measures the background's density and fills at it.
 *
 * The input cloud is the whole scan; the indices are the background points kept (all points by
 * default: then only the scan's own holes are filled). All finite points project to the surface's
 * chart (s, theta); the points outside the indices only tell where the scan reaches.
 * 1. The chart is cut into fine cells (side g / 2 in arc length, g = 1 / sqrt(density) the mean
 *    spacing) inside the scanned area: per column of density cells, between the first and the
 *    last point along the axis.
 * 2. The density is measured in density cells (side 8 g; area from the surface's metric) that hold
 *    no removed point and lie wholly inside the scanned area, smoothed by the median over their 3 x 3
 *    neighbours (wider where none is usable), and interpolated bilinearly. Once the holes are
 *    known (3.), it is measured again over the cells' area outside the large holes (of 8 points
 *    or more: a scan hole's edge cells are partly empty), and the holes marked again at it.
 * 3. A fine cell is a hole where its centre lies farther than hole_radius local spacings
 *    (1 / sqrt(local density)) from every background point (chart distance in the surface metric):
 *    an empty disc two spacings wide. Connected hole cells whose area holds fewer than
 *    min_hole_size points at the density are the gaps of the scan's own random sampling (a
 *    uniform random sampling leaves spots up to about 2 spacings from every point): left alone.
 *    Holes of 8 points or more reach one cell further where no background point lies within half
 *    the radius (no band of lower density at their edge).
 *    Within one hole radius of the scan's ends along the axis nothing is a hole.
 * 4. The hole cells get points at the local density by error diffusion (Floyd-Steinberg over the
 *    hole cells, serpentine rows), each jittered inside its cell; a last pass puts a point on any
 *    corner or centre of a hole cell still farther than the hole radius from every point
 *    (background or generated): no spot of a hole is left farther than about the hole radius from
 *    a point, so no hole wider than two spacings remains there.
 * 5. Each generated (s, theta) becomes the base surface point with its outward normal.
 * Deterministic: the same input gives the same points for any thread count.
 *
 * \code
 * pcl_decoration::BaseSurfaceHoleFilling<pcl::PointXYZ> filling;
 * filling.setInputCloud (cloud);
 * filling.setIndices (background);               // e.g. the points of no decoration part
 * filling.setBaseSurface (pipeline.getBaseSurface ());
 * pcl::PointCloud<pcl::PointNormal> generated;
 * filling.fill (generated);                      // background + generated: no holes
 * \endcode
 */
template <typename PointT>
class BaseSurfaceHoleFilling : public SurfaceStage<BaseSurfaceHoleFilling<PointT>, PointT>,
                               public ParameterSet<HoleFillingParameters>
{
public:
  using Ptr = std::shared_ptr<BaseSurfaceHoleFilling<PointT>>;
  using ConstPtr = std::shared_ptr<const BaseSurfaceHoleFilling<PointT>>;
  using PointCloudOut = pcl::PointCloud<pcl::PointNormal>;

  BaseSurfaceHoleFilling() = default;

  /** \brief Generate the points: \a output gets them (on the base surface, outward normals), in a
   *  fixed order. On bad input (no cloud or surface, no background point, a bad parameter)
   *  PCL_ERROR, getErrorMessage() and an empty \a output. */
  void fill(PointCloudOut& output);

  /** \brief Results of the last fill(): (s, theta) of every generated point, and g. */
  const std::vector<Eigen::Vector2d>&
  getGeneratedCoordinates() const
  {
    return chart_;
  }
  double
  getMeanSpacing() const
  {
    return mean_spacing_;
  }

  static std::string
  getClassName()
  {
    return "BaseSurfaceHoleFilling";
  }

protected:
  PCL_DECORATION_STAGE_USING(SurfaceStage<BaseSurfaceHoleFilling<PointT>, PointT>);
  using StageBase::initSurfaceCompute;
  using StageBase::surface_;

private:
  std::vector<Eigen::Vector2d> chart_;
  double mean_spacing_ = 0.;
};
/** \brief The completed background as one labelled cloud: the \a background points of \a cloud
 *  (label 0, in the order of the indices), then the \a generated points (label 1). */
template <typename PointT>
pcl::PointCloud<pcl::PointXYZL>
completedBackground(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& background,
                    const pcl::PointCloud<pcl::PointNormal>& generated)
{
  pcl::PointCloud<pcl::PointXYZL> filled;
  filled.reserve(background.size() + generated.size());
  const auto add = [&filled](const Eigen::Vector3f& position, std::uint32_t label) {
    pcl::PointXYZL q;
    q.getVector3fMap() = position;
    q.label = label;
    filled.push_back(q);
  };
  for (const auto k : background)
    add(cloud[k].getVector3fMap(), 0);
  for (const auto& p : generated)
    add(p.getVector3fMap(), 1);
  return filled;
}
}  // namespace pcl_decoration

// The template body is in impl/base_surface_hole_filling.hpp, instantiated in
// src/base_surface_hole_filling.cpp for pcl::PointXYZ, PointXYZI, PointXYZRGB, PointNormal and
// PointXYZL; include the .hpp for other point types.
