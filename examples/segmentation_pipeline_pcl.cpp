/**
 * \file segmentation_pipeline_pcl.cpp
 * \brief pcl_decoration_segmentation_pipeline_pcl: the whole segmentation as a tutorial, each
 *        stage one PCL-style class, and the modification of paper §3.4 (Fig. 10) written as plain
 *        PCL code: pcl::StatisticalOutlierRemoval twice, then pcl::EuclideanClusterExtraction.
 *        DecorationSegmentationPipeline wraps the same steps in one class.
 *
 *   pcl_decoration_synth arm.pcd --preset arm
 *   pcl_decoration_segmentation_pipeline_pcl arm.pcd arm_parts.pcd
 *
 * OUTPUT: x y z label in input order, 0 background, 1..K decoration parts, largest first.
 */

// PCL's own classes first, before pcl_decoration/point_types.h defines PCL_NO_PRECOMPILE: they
// then come from PCL's libraries (their kd-tree set-up would otherwise need FLANN's LZ4 at link time).
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/io/pcd_io.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "tool_support.h"

#include <pcl_decoration/differentiation_graph_feature.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/rectangular_surface_classification.h>
#include <pcl_decoration/template_decoration_segmentation.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <iterator>

int
main(int argc, char** argv)
{
  const bool help = argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h");
  if (help || argc != 3)
  {
    // Help on stdout (exit 0); a wrong command line is one line on stderr (exit 2).
    if (!help)
    {
      std::cerr << "error: expected INPUT and OUTPUT.pcd (see --help)\n";
      return 2;
    }
    std::cout << "Usage: " << argv[0] << " INPUT OUTPUT.pcd\n"
              << "The decoration segmentation step by step (paper §3), the §3.4 modification in plain PCL.\n";
    return 0;
  }
  for (const char* arg : {argv[1], argv[2]})
    if (arg[0] == '-')
    {
      std::cerr << "error: unknown option " << arg << " (see --help)\n";
      return 2;
    }
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;

  // Input: any cloud or mesh, reduced to x y z; the finite points are the ones we work on.
  pcl::PointCloud<pcl::PointXYZL> labelled;
  pcl_decoration::InputCloudInfo info;
  if (!pcl_decoration::loadInputCloud(argv[1], labelled, info))
  {
    std::cerr << "error: " << info.error << "\n";
    return 1;
  }
  Cloud::Ptr cloud(new Cloud);
  pcl::copyPointCloud(labelled, *cloud);
  pcl::IndicesPtr finite(new pcl::Indices);
  for (std::size_t k = 0; k < cloud->size(); ++k)
    if (pcl::isFinite((*cloud)[k]))
      finite->push_back(static_cast<pcl::index_t>(k));

  // 1. The medial axis (paper §3.1).
  pcl_decoration::MedialAxisEstimation<pcl::PointXYZ> mae;
  mae.setInputCloud(cloud);
  mae.setIndices(finite);
  pcl::PointCloud<pcl_decoration::AxisPoint>::Ptr axis(new pcl::PointCloud<pcl_decoration::AxisPoint>);
  mae.compute(*axis);
  if (axis->size() < 2)
  {
    std::cerr << "error: no usable medial axis: " << mae.getErrorMessage() << "\n";
    return 1;
  }

  // 2. Rings and strips, their expanded profiles (§3.1).
  pcl_decoration::RectangularSurfaceClassification<pcl::PointXYZ> rsc;
  rsc.setInputCloud(cloud);
  rsc.setIndices(finite);
  rsc.setAxis(axis);
  pcl::PointCloud<pcl_decoration::RectangularSurfacePoint> surface;
  rsc.compute(surface);
  if (surface.size() != finite->size())
  {
    std::cerr << "error: the points cannot be classified around the axis\n";
    return 1;
  }
  const double h = rsc.getProfiles()->point_spacing;

  // 3. The signed differentiation graphs (§3.2), radius 12 h.
  pcl_decoration::DifferentiationGraphFeature<pcl::PointXYZ> dg;
  dg.setInputCloud(cloud);
  dg.setIndices(finite);
  dg.setProfiles(rsc.getProfiles());
  dg.setSignedAngle(true);
  dg.setRadiusSearch(12. * h);
  pcl::PointCloud<pcl_decoration::TangentVariation> alpha;
  dg.compute(alpha);
  if (alpha.size() != finite->size())
  {
    std::cerr << "error: the differentiation graphs cannot be computed\n";
    return 1;
  }

  // 4. The template segmentation (§3.3): decoration and background, a FilterIndices.
  pcl_decoration::TemplateDecorationSegmentation<pcl::PointXYZ> tds;
  tds.setInputCloud(cloud);
  tds.setIndices(finite);
  tds.setDifferentiationGraphs(dg.getRingGraphs(), dg.getStripGraphs(), dg.getUsedRadius(), h);
  pcl::Indices decoration, background;
  tds.filter(decoration);
  tds.setNegative(true);
  tds.filter(background);
  if (!tds.getErrorMessage().empty())
  {
    std::cerr << "error: " << tds.getErrorMessage() << "\n";
    return 1;
  }

  // 5. The modification (§3.4, Fig. 10), plain PCL. SOR on the background alone (its own
  //    neighbourhoods: a copy of it) gives the background's outliers...
  Cloud::Ptr background_cloud(new Cloud);
  pcl::copyPointCloud(*cloud, background, *background_cloud);
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor(true);
  sor.setMeanK(16);
  sor.setStddevMulThresh(3.0);
  sor.setInputCloud(background_cloud);
  pcl::Indices kept;
  sor.filter(kept);
  pcl::Indices outliers;
  for (const auto k : *sor.getRemovedIndices())
    outliers.push_back(background[k]);
  // ... SOR on (outliers + decoration) gives the modified decoration.
  pcl::Indices united = decoration;
  united.insert(united.end(), outliers.begin(), outliers.end());
  std::sort(united.begin(), united.end());
  Cloud::Ptr united_cloud(new Cloud);
  pcl::copyPointCloud(*cloud, united, *united_cloud);
  sor.setInputCloud(united_cloud);
  pcl::Indices modified_local;
  sor.filter(modified_local);
  pcl::IndicesPtr modified(new pcl::Indices);
  for (const auto k : modified_local)
    modified->push_back(united[k]);

  // 6. The parts: Euclidean clusters of the modified decoration (finite points only), 3 h apart.
  std::vector<pcl::PointIndices> parts;
  if (!modified->empty())
  {
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setInputCloud(cloud);
    ec.setIndices(modified);
    ec.setClusterTolerance(3. * h);
    ec.setMinClusterSize(20);
    ec.extract(parts);  // largest first
  }

  pcl::PointCloud<pcl::PointXYZL> output;
  pcl::copyPointCloud(*cloud, output);
  for (auto& point : output)
    point.label = 0;
  for (std::size_t k = 0; k < parts.size(); ++k)
    for (const auto index : parts[k].indices)
      output[index].label = static_cast<std::uint32_t>(k + 1);
  if (!pcl_decoration_tools::savePCD(argv[2], output))  // PCL throws on an unopenable path
  {
    std::cerr << "error: cannot write '" << argv[2] << "'\n";
    return 1;
  }
  std::printf("points %zu: template decoration %zu, background outliers %zu, modified decoration %zu, %zu parts\n",
              cloud->size(), decoration.size(), outliers.size(), modified->size(), parts.size());
  return 0;
}
