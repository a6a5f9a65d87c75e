/**
 * \file fill_holes.cpp
 * \brief pcl_decoration_fill_holes: hole filling on the base surface and the solid of each
 *        decoration part (paper §3.4, §5, Fig. 15), one stage after the other.
 *
 *   pcl_decoration_fill_holes IN FILLED [--parts DIR] [--render PNG] [--solid-render PNG] [--mesh-render PNG]
 *
 * IN is a .pcd or .ply point cloud, or a .ply, .obj or .stl mesh (its surface is sampled first).
 * FILLED gets the completed background as a binary PCD with x y z label: the background points
 * (label 0) and the points generated on the base surface (label 1). --parts DIR writes each part's
 * solid (DIR/part_00k.pcd, points with normals; DIR/part_00k.ply, the closed mesh). --render draws
 * FILLED, --solid-render the largest part's solid (label 1 its own points on top, 2 the base
 * surface under it, 3 the rim), --mesh-render its mesh, shaded, seen obliquely. On bad input the program prints one line naming the problem,
 * exits non-zero and writes nothing.
 *
 * The program is a tutorial of the two stages, as the pipeline runs them after its segment():
 *   IN -> DecorationSegmentationPipeline::segment (refined: its parts, and each limb's base surface)
 *      -> fillHoles: BaseSurfaceHoleFilling on each limb (indices: its background, getBackground;
 *         generated points at its density) -> completedBackground
 *      -> computeSolid per part: DecorationSolid (surrounding: its limb's background)
 *      -> checkClosedSurface, meshVolume.
 * (pcl_decoration_segment --filled FILE --parts DIR does the same inside the whole tool.)
 */

#include "tool_support.h"

#include <pcl_decoration/base_surface_hole_filling.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/decoration_solid.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/polygon_mesh_checks.h>
#include <pcl_decoration/visualization/labelled_cloud_renderer.h>

#include <pcl/common/centroid.h>
#include <pcl/common/io.h>
#include <pcl/common/time.h>
#include <pcl/conversions.h>
#include <pcl/console/print.h>
#include <pcl/io/ply_io.h>
#include <pcl/visualization/pcl_visualizer.h>

#include <Eigen/Eigenvalues>

#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
namespace tools = pcl_decoration_tools;

struct Options
{
  std::string in, filled, parts, render, solid_render, mesh_render;
};

void
printUsage(const char* program)
{
  std::cout << "usage: " << program << " IN FILLED [options]\n"
            << "  IN     .pcd or .ply point cloud, or .ply/.obj/.stl mesh (surface sampled)\n"
            << "  FILLED .pcd, x y z label: background points (0) and points generated on the base surface (1)\n"
            << "options:\n"
            << "  --parts DIR          each part's solid: DIR/part_00k.pcd (points, normals), DIR/part_00k.ply (mesh)\n"
            << "  --render PNG         picture of FILLED (needs X: scripts/with_display.sh)\n"
            << "  --solid-render PNG   picture of the largest part's solid (1 top, 2 base underneath, 3 rim)\n"
            << "  --mesh-render PNG    shaded picture of the largest part's solid mesh, seen obliquely\n"
            << "  --help               this text\n";
}

/** \brief A shaded picture of \a mesh, seen obliquely (45 degrees between its two smallest principal
 *  axes), offscreen with PCL's visualizer (needs an X display). */
bool
renderMesh(const pcl::PolygonMesh& mesh, const std::string& png_path)
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  pcl::fromPCLPointCloud2(mesh.cloud, vertices);
  if (vertices.empty() || !std::getenv("DISPLAY"))
    return false;
  Eigen::Vector4f centroid;
  Eigen::Matrix3f covariance;
  pcl::computeMeanAndCovarianceMatrix(vertices, covariance, centroid);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eigen(covariance);
  const Eigen::Vector3f small = eigen.eigenvectors().col(0), mid = eigen.eigenvectors().col(1);
  const Eigen::Vector3f c = centroid.head<3>(), view = (small + mid).normalized();
  const float extent = 4.f * std::sqrt(eigen.eigenvalues().maxCoeff());
  const Eigen::Vector3f eye = c + 2.f * extent * view, up = (small - mid).normalized();
  pcl::visualization::PCLVisualizer viewer("solid", false);
  viewer.getRenderWindow()->SetOffScreenRendering(1);
  viewer.setBackgroundColor(1., 1., 1.);
  viewer.addPolygonMesh(mesh, "solid");
  viewer.setPointCloudRenderingProperties(pcl::visualization::PCL_VISUALIZER_COLOR, 0.85, 0.62, 0.2, "solid");
  viewer.setCameraPosition(eye.x(), eye.y(), eye.z(), c.x(), c.y(), c.z(), up.x(), up.y(), up.z());
  vtkRenderWindow* window = viewer.getRenderWindow();
  window->SetSize(1200, 900);
  window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(png_path.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  return std::ifstream(png_path).good();
}

bool
savePLY(const std::string& path, const pcl::PolygonMesh& mesh)
{
  bool ok = false;
  try
  {
    ok = pcl::io::savePLYFileBinary(path, mesh) == 0;
  }
  catch (const std::exception&)
  {
    ok = false;
  }
  if (!ok)
    std::remove(path.c_str());
  return ok;
}
}  // namespace

int
main(int argc, char** argv)
{
  Options options;
  const int stop = tools::readCommandLine([&] {
    tools::OptionTable table;
    table.values = {{"--parts", [&](const std::string&, const std::string& v) { options.parts = v; }},
                    {"--render", [&](const std::string&, const std::string& v) { options.render = v; }},
                    {"--solid-render", [&](const std::string&, const std::string& v) { options.solid_render = v; }},
                    {"--mesh-render", [&](const std::string&, const std::string& v) { options.mesh_render = v; }}};
    if (tools::walkInOut(argc, argv, table, options.in, options.filled, tools::OptionStyle::Dash, "IN and FILLED"))
    {
      printUsage(argv[0]);
      return true;
    }
    return false;
  });
  if (stop >= 0)
    return stop;

  // 1. The scan, segmented: parts and the base surface.
  pcl::PointCloud<pcl::PointXYZL> input;
  pcl_decoration::InputCloudInfo info;
  if (!tools::loadInput(options.in, input, info, "error: "))
    return 1;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(input, *cloud);
  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(cloud);
  std::vector<pcl::PointIndices> parts;
  pipeline.segment(parts);
  if (!pipeline.getErrorMessage().empty())
  {
    std::cerr << "error: " << pipeline.getErrorMessage() << "\n";
    return 1;
  }

  // 2. Hole filling on each limb's base surface, at the background's density.
  pcl::StopWatch watch;
  pcl::PointCloud<pcl::PointNormal> generated;
  pipeline.fillHoles(generated);
  if (!pipeline.getErrorMessage().empty())
  {
    std::cerr << "error: " << pipeline.getErrorMessage() << "\n";
    return 1;
  }
  const double fill_time = watch.getTimeSeconds();
  const pcl::IndicesPtr background = pipeline.getBackground();
  const pcl::PointCloud<pcl::PointXYZL> filled = pcl_decoration::completedBackground(*cloud, *background, generated);
  std::printf("%zu points, %zu parts, %zu limb(s); background %zu points, %zu generated in %.3f s\n", cloud->size(),
              parts.size(), pipeline.getLimbs().size(), background->size(), generated.size(), fill_time);

  // 3. The solid of each part, checked.
  std::vector<pcl::PointCloud<pcl::PointNormal>> solid_points(parts.size());
  std::vector<pcl::PolygonMesh> meshes(parts.size());
  pcl::PointCloud<pcl::PointXYZL> solid_picture;
  for (std::size_t p = 0; p < parts.size(); ++p)
  {
    pcl_decoration::DecorationSolidInfo s;
    pipeline.computeSolid(p, solid_points[p], meshes[p], pcl_decoration::DecorationSolidParameters(), &s);
    if (!pipeline.getErrorMessage().empty())
    {
      std::cerr << "error: " << pipeline.getErrorMessage() << "\n";
      return 1;
    }
    const auto topology = pcl_decoration::checkClosedSurface(meshes[p]);
    std::printf("part %zu: %zu points, footprint %zu cells of %.4g (area %.4g), peak %.4g; mesh: %s; volume %.6g\n",
                p + 1, parts[p].indices.size(), s.cells, s.cell_size, s.footprint_area, s.max_height,
                topology.summary().c_str(), pcl_decoration::meshVolume(meshes[p]));
    if (p == 0)
      for (std::size_t k = 0; k < solid_points[p].size(); ++k)
      {
        pcl::PointXYZL q;
        q.getVector3fMap() = solid_points[p][k].getVector3fMap();
        q.label = k < s.top_points ? 1 : k < s.top_points + s.base_points ? 2 : 3;
        solid_picture.push_back(q);
      }
  }

  // 4. Pictures, then files: a failure leaves nothing behind.
  pcl_decoration::visualization::RenderOptions look;
  look.depth_shading = true;
  if (!options.render.empty() && !pcl_decoration::visualization::renderLabelledCloud(filled, options.render, look))
  {
    std::cerr << "error: cannot render '" << options.render << "' (no X display? scripts/with_display.sh)\n";
    return 1;
  }
  if (!options.solid_render.empty() && (solid_picture.empty() || !pcl_decoration::visualization::renderLabelledCloud(
                                                                     solid_picture, options.solid_render, look)))
  {
    std::cerr << "error: cannot render '" << options.solid_render << "' (no part, or no X display)\n";
    std::remove(options.render.c_str());
    return 1;
  }
  if (!options.mesh_render.empty() && (meshes.empty() || !renderMesh(meshes[0], options.mesh_render)))
  {
    std::cerr << "error: cannot render '" << options.mesh_render << "' (no part, or no X display)\n";
    std::remove(options.render.c_str());
    std::remove(options.solid_render.c_str());
    std::remove(options.mesh_render.c_str());
    return 1;
  }
  std::vector<std::string> written;
  const auto undo = [&](const std::string& what) {
    for (const auto& path : written)
      std::remove(path.c_str());
    std::cerr << "error: cannot write '" << what << "'\n";
    return 1;
  };
  if (!tools::savePCD(options.filled, filled))
    return undo(options.filled);
  written.push_back(options.filled);
  if (!options.parts.empty())
  {
    std::error_code ec;
    std::filesystem::create_directories(options.parts, ec);
    for (std::size_t p = 0; p < parts.size(); ++p)
    {
      char name[32];
      std::snprintf(name, sizeof(name), "part_%03zu", p + 1);
      const std::string base = (std::filesystem::path(options.parts) / name).string();
      if (!tools::savePCD(base + ".pcd", solid_points[p]))
        return undo(base + ".pcd");
      written.push_back(base + ".pcd");
      if (!savePLY(base + ".ply", meshes[p]))
        return undo(base + ".ply");
      written.push_back(base + ".ply");
    }
  }
  return 0;
}
