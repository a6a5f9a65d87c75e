/**
 * \file labelled_cloud_renderer.cpp
 * \brief Offscreen two-view pictures of a labelled cloud with PCL's visualizer.
 *
 * The views are framed in the cloud's principal frame (e_long, e_mid, e_small: the eigenvectors
 * of its covariance, longest spread first): the front camera looks at the cloud's centre from the
 * side of its smallest spread (+e_small), the back camera is the front one rotated 180 degrees
 * about e_long. Both use a parallel projection fitted to the cloud, points are unlit and drawn in
 * labelColour(label) exactly (no lighting, no multisampling), so a picture can be checked pixel
 * by pixel; RenderOptions::depth_shading darkens them with depth instead.
 */

#include <pcl_decoration/visualization/labelled_cloud_renderer.h>

#include "offscreen_png.h"

#include <pcl/common/centroid.h>
#include <pcl/console/print.h>
#include <pcl/visualization/pcl_visualizer.h>

#include <Eigen/Eigenvalues>

#include <vtkCamera.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkSmartPointer.h>

#include <vector>

namespace pcl_decoration
{
namespace visualization
{
namespace
{
/** \brief A camera looking at \a focal_point from \a view_direction (unit, from the focal point
 *  towards the camera) with \a up, and the half extents it must show. */
struct ViewFrame
{
  Eigen::Vector3d focal_point;
  Eigen::Vector3d view_direction;
  Eigen::Vector3d up;
  double half_width = 1.;
  double half_height = 1.;
  double depth = 1.;  ///< full extent of the cloud along the view direction
};

/** \brief Eigenvectors of the covariance of \a indices, columns sorted by decreasing eigenvalue
 *  (e_long, e_mid, e_small), each signed so that its largest component is positive, the frame
 *  right-handed by flipping e_mid. */
Eigen::Matrix3d
principalAxes(const pcl::PointCloud<pcl::PointXYZL>& cloud, const pcl::Indices& indices)
{
  // Two passes (centroid, then covariance about it): exact also for clouds far from the origin.
  Eigen::Vector4d centroid = Eigen::Vector4d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  pcl::compute3DCentroid(cloud, indices, centroid);
  pcl::computeCovarianceMatrix(cloud, indices, centroid, covariance);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Matrix3d axes = solver.eigenvectors().rowwise().reverse();  // ascending -> descending
  for (int c = 0; c < 3; ++c)
  {
    Eigen::Index largest = 0;
    axes.col(c).cwiseAbs().maxCoeff(&largest);
    if (axes(largest, c) < 0.)
      axes.col(c) = -axes.col(c);
  }
  if (axes.determinant() < 0.)
    axes.col(1) = -axes.col(1);
  return axes;
}

/** \brief The front view of the points \a indices, looking along -e_small of their principal
 *  \a axes, framed for a view of aspect ratio \a aspect (width / height): the longest axis is
 *  laid along the longer side of the view. */
ViewFrame
frontView(const pcl::PointCloud<pcl::PointXYZL>& cloud, const pcl::Indices& indices, const Eigen::Matrix3d& axes,
          double aspect)
{
  Eigen::Matrix3Xd local(3, indices.size());  // coordinates in the principal frame
  for (std::size_t k = 0; k < indices.size(); ++k)
    local.col(k) = axes.transpose() * cloud[indices[k]].getVector3fMap().cast<double>();
  const Eigen::Vector3d low = local.rowwise().minCoeff(), high = local.rowwise().maxCoeff();
  const Eigen::Vector3d half = 0.5 * (high - low);

  ViewFrame view;
  view.focal_point = axes * (0.5 * (low + high));  // centre of the principal bounding box
  view.view_direction = axes.col(2);
  const bool long_axis_horizontal = aspect >= 1.;
  view.up = long_axis_horizontal ? axes.col(1) : axes.col(0);
  view.half_width = long_axis_horizontal ? half(0) : half(1);
  view.half_height = long_axis_horizontal ? half(1) : half(0);
  view.depth = 2. * half(2);
  return view;
}

/** \brief \a view rotated 180 degrees about the axis \a axis through its focal point. */
ViewFrame
rotatedHalfTurn(const ViewFrame& view, const Eigen::Vector3d& axis)
{
  const Eigen::AngleAxisd half_turn(M_PI, axis.normalized());
  ViewFrame back = view;
  back.view_direction = half_turn * view.view_direction;
  back.up = half_turn * view.up;
  return back;
}

/** \brief The finite points \a indices coloured by label; with \a depth_shading, darkened
 *  linearly with their depth along \a view's direction, down to half brightness at the back. */
pcl::PointCloud<pcl::PointXYZRGB>::Ptr
colouredPoints(const pcl::PointCloud<pcl::PointXYZL>& cloud, const pcl::Indices& indices, const ViewFrame& view,
               bool depth_shading)
{
  Eigen::VectorXd depth(indices.size());  // towards the camera
  for (std::size_t k = 0; k < indices.size(); ++k)
    depth(k) = view.view_direction.dot(cloud[indices[k]].getVector3fMap().cast<double>() - view.focal_point);
  const double nearest = depth.maxCoeff(), range = std::max(nearest - depth.minCoeff(), 1e-12);
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr coloured(new pcl::PointCloud<pcl::PointXYZRGB>);
  coloured->reserve(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k)
  {
    const std::array<unsigned char, 3> c = labelColour(cloud[indices[k]].label);
    const double brightness = depth_shading ? 1. - 0.5 * (nearest - depth(k)) / range : 1.;
    const auto shade = [brightness](unsigned char v) { return static_cast<std::uint8_t>(std::lround(brightness * v)); };
    pcl::PointXYZRGB p(shade(c[0]), shade(c[1]), shade(c[2]));
    p.getVector3fMap() = cloud[indices[k]].getVector3fMap();
    coloured->push_back(p);
  }
  return coloured;
}

/** \brief Points the camera of \a renderer, a view of \a width x \a height pixels, at \a view with a
 *  parallel projection that fits the cloud with a margin of 3 % plus \a point_size pixels. */
void
placeCamera(vtkRenderer& renderer, const ViewFrame& view, int width, int height, double point_size)
{
  const double margin_pixels = point_size + 2.;
  const double fit = 1.03 * std::max(view.half_height / std::max(1., 0.5 * height - margin_pixels),
                                     view.half_width / std::max(1., 0.5 * width - margin_pixels));
  // Parallel scale: half the view height in world units; a lone point still gets a finite one.
  const double scale = std::max(fit * 0.5 * height, 1e-6 * (1. + view.focal_point.norm()));
  vtkCamera* camera = renderer.GetActiveCamera();
  const Eigen::Vector3d position = view.focal_point + (view.depth + 4. * scale) * view.view_direction;
  camera->ParallelProjectionOn();
  camera->SetFocalPoint(view.focal_point.data());
  camera->SetPosition(position.data());
  camera->SetViewUp(view.up.data());
  camera->SetParallelScale(scale);
  renderer.ResetCameraClippingRange();
}

}  // namespace

std::array<unsigned char, 3>
labelColour(std::uint32_t label)
{
  static const std::array<std::array<unsigned char, 3>, 10> palette{{{{230, 25, 75}},
                                                                     {{0, 130, 200}},
                                                                     {{60, 180, 75}},
                                                                     {{245, 130, 48}},
                                                                     {{145, 30, 180}},
                                                                     {{70, 200, 220}},
                                                                     {{240, 50, 230}},
                                                                     {{150, 150, 0}},
                                                                     {{0, 110, 110}},
                                                                     {{170, 110, 40}}}};
  if (label == 0)
    return {{200, 200, 200}};
  return palette[(label - 1) % palette.size()];
}

bool
renderLabelledCloud(const pcl::PointCloud<pcl::PointXYZL>& cloud, const std::string& png_path,
                    const RenderOptions& options)
{
  pcl::Indices finite;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (pcl::isFinite(cloud[i]))
      finite.push_back(static_cast<pcl::index_t>(i));
  if (finite.empty())
  {
    PCL_ERROR("[pcl_decoration::renderLabelledCloud] the cloud has no finite point to draw.\n");
    return false;
  }
  if (options.width < 2 || options.height < 1 || options.width > detail::kMaxImageSide ||
      options.height > detail::kMaxImageSide || !(options.point_size > 0.))
  {
    PCL_ERROR("[pcl_decoration::renderLabelledCloud] invalid size %d x %d or point size %g.\n", options.width,
              options.height, options.point_size);
    return false;
  }
  if (!detail::displayAvailable("pcl_decoration::renderLabelledCloud"))
    return false;
  if (!detail::writableLocation(png_path))
  {
    PCL_ERROR("[pcl_decoration::renderLabelledCloud] cannot write %s.\n", png_path.c_str());
    return false;
  }

  const double aspect = 0.5 * options.width / options.height;  // of each view
  const Eigen::Matrix3d axes = principalAxes(cloud, finite);
  const ViewFrame front = frontView(cloud, finite, axes, aspect);
  const ViewFrame back = rotatedHalfTurn(front, axes.col(0));

  pcl::visualization::PCLVisualizer viewer("pcl_decoration render", false);
  vtkRenderWindow* window = viewer.getRenderWindow();
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(options.width, options.height);
  int front_port = 0, back_port = 0;
  viewer.createViewPort(0., 0., 0.5, 1., front_port);
  viewer.createViewPort(0.5, 0., 1., 1., back_port);
  viewer.createViewPortCamera(back_port);
  viewer.setBackgroundColor(1., 1., 1.);

  const std::vector<std::pair<int, ViewFrame>> views{{front_port, front}, {back_port, back}};
  vtkRendererCollection* renderers = viewer.getRendererCollection();
  for (const auto& [port, view] : views)
  {
    const std::string id = "labelled_cloud_" + std::to_string(port);
    const pcl::PointCloud<pcl::PointXYZRGB>::Ptr coloured = colouredPoints(cloud, finite, view, options.depth_shading);
    const pcl::visualization::PointCloudColorHandlerRGBField<pcl::PointXYZRGB> colours(coloured);
    viewer.addPointCloud<pcl::PointXYZRGB>(coloured, colours, id, port);
    viewer.setPointCloudRenderingProperties(pcl::visualization::PCL_VISUALIZER_POINT_SIZE, options.point_size, id);
    viewer.getCloudActorMap()->at(id).actor->GetProperty()->LightingOff();
    placeCamera(*vtkRenderer::SafeDownCast(renderers->GetItemAsObject(port)), view, options.width / 2, options.height,
                options.point_size);
  }
  return detail::writeWindowPng(*window, png_path, "pcl_decoration::renderLabelledCloud");
}
}  // namespace visualization
}  // namespace pcl_decoration
