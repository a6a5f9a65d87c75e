#pragma once
/**
 * \file labelled_cloud_renderer.h
 * \brief Offscreen pictures of a labelled cloud (a colour per label, two viewpoints side by
 *        side) with PCL's visualizer. Needs an X display (scripts/with_display.sh runs xvfb-run).
 */

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <array>
#include <cstdint>
#include <string>

namespace pcl_decoration
{
namespace visualization
{
/** \brief The colour a label is drawn in: label 0 (background) light grey, 1.. a fixed palette
 *  of distinct saturated colours (cycled). */
std::array<unsigned char, 3> labelColour(std::uint32_t label);

struct RenderOptions
{
  int width = 1600;  ///< whole image; each of the two views is width / 2
  int height = 800;
  double point_size = 2.0;
  /** \brief Darken each point with its distance from the camera (nearest: label colour, farthest:
   *  half as bright), a depth cue that shows the shape of a grey, unlabelled scan. Off by default,
   *  so that every point has exactly the colour of its label. */
  bool depth_shading = false;
};

/** \brief Render \a cloud coloured by label from two viewpoints (the front, and rotated 180 degrees
 *  about the cloud's longest principal axis) into one PNG. Non-finite points are skipped.
 *  Returns false (and PCL_ERROR, one line) on a cloud with no finite point, an unwritable file,
 *  invalid options (sides 2..16384 wide, 1..16384 high, point size > 0) or no X display; then no
 *  file is written.
 *
 *  The front camera looks at the centre of the cloud's principal bounding box from the side of
 *  its smallest spread, with a parallel projection fitted to the cloud; the longest axis lies along
 *  the longer side of each view. Points are unlit: each pixel has exactly labelColour(label)
 *  (unless \a depth_shading), so pictures can be checked pixel by pixel. */
bool renderLabelledCloud(const pcl::PointCloud<pcl::PointXYZL>& cloud, const std::string& png_path,
                         const RenderOptions& options = RenderOptions());
}  // namespace visualization
}  // namespace pcl_decoration
