/**
 * \file render.cpp
 * \brief Tutorial: a picture of a labelled cloud, front and back side by side.
 *
 * Usage (needs an X display; scripts/with_display.sh starts a virtual one when there is none):
 * \code
 *   scripts/with_display.sh pcl_decoration_render IN.pcd OUT.png [--width W] [--height H] [--point-size P] [--shade]
 * \endcode
 * IN is a .pcd or .ply cloud (or a .ply mesh, sampled); its "label" field colours the points:
 * label 0 (background) light grey, decoration parts 1, 2, ... in distinct colours
 * (pcl_decoration::visualization::labelColour). Without a label field everything is drawn grey.
 * The left view looks at the cloud from the side of its smallest spread, the right view is the
 * same one turned 180 degrees about the cloud's longest axis: together they show the whole limb.
 * Points are drawn flat in their label's colour; --shade darkens them with depth, which shows
 * the shape of an unlabelled scan.
 *
 * Step by step:
 *  1. pcl_decoration::loadInputCloud reads the file into pcl::PointXYZL.
 *  2. pcl_decoration::visualization::renderLabelledCloud renders offscreen with
 *     pcl::visualization::PCLVisualizer and writes the PNG.
 * Errors print one line on stderr, exit 1, and write no file.
 */

#include "tool_support.h"

#include <pcl_decoration/io.h>
#include <pcl_decoration/visualization/labelled_cloud_renderer.h>

#include <pcl/console/parse.h>

#include <iostream>
#include <string>
#include <vector>

int
main(int argc, char** argv)
{
  const pcl_decoration::visualization::RenderOptions defaults;
  if (pcl::console::find_switch(argc, argv, "--help") || pcl::console::find_switch(argc, argv, "-h"))
  {
    std::cout << "usage: pcl_decoration_render IN.pcd OUT.png [options]\n"
              << "  --width W       image width in pixels (default " << defaults.width << ")\n"
              << "  --height H      image height in pixels (default " << defaults.height << ")\n"
              << "  --point-size P  point size in pixels (default " << defaults.point_size << ")\n"
              << "  --shade         darken points with depth (a shape cue; default off: exact label colours)\n";
    return 0;
  }
  pcl_decoration::visualization::RenderOptions options;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--width" || arg == "--height" || arg == "--point-size")
      ++i;  // its value
    else if (arg == "--shade")
      options.depth_shading = true;
    else if (!arg.empty() && arg[0] == '-')
    {
      std::cerr << "pcl_decoration_render: unknown option " << arg << "\n";
      return 2;
    }
    else
      positional.push_back(arg);
  }
  if (positional.size() != 2)
  {
    std::cerr << "pcl_decoration_render: usage: pcl_decoration_render IN.pcd OUT.png [--width W] [--height H] "
                 "[--point-size P] [--shade]\n";
    return 2;
  }

  // An option given must have a valid value.
  const bool values_ok = (pcl::console::find_argument(argc, argv, "--width") < 0 ||
                          pcl::console::parse_argument(argc, argv, "--width", options.width) >= 0) &&
                         (pcl::console::find_argument(argc, argv, "--height") < 0 ||
                          pcl::console::parse_argument(argc, argv, "--height", options.height) >= 0) &&
                         (pcl::console::find_argument(argc, argv, "--point-size") < 0 ||
                          pcl::console::parse_argument(argc, argv, "--point-size", options.point_size) >= 0);
  if (!values_ok || options.width < 2 || options.height < 1 || !(options.point_size > 0.))
  {
    std::cerr << "pcl_decoration_render: --width needs an integer >= 2, --height a positive integer, "
                 "--point-size a positive number\n";
    return 2;
  }

  // 1. The labelled cloud (labels 0 when the file has none).
  pcl::PointCloud<pcl::PointXYZL> cloud;
  pcl_decoration::InputCloudInfo info;
  if (!pcl_decoration_tools::loadInput(positional[0], cloud, info, "pcl_decoration_render: "))
    return 1;

  // 2. The picture.
  if (!pcl_decoration::visualization::renderLabelledCloud(cloud, positional[1], options))
    return 1;  // renderLabelledCloud has said why, in one line
  std::cout << "wrote " << positional[1] << " (" << cloud.size() << " points"
            << (info.has_label ? "" : ", no label field: all drawn as background") << ")\n";
  return 0;
}
