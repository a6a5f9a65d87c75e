#pragma once
/**
 * \file curve_plot.h
 * \brief Curve plots (x/y series) written to PNG offscreen with VTK's charts: differentiation
 *        graphs (paper Fig. 6, 11(d)), error curves against a threshold (paper Fig. 17).
 *        Needs an X display (use scripts/with_display.sh, i.e. xvfb-run, where there is none).
 */

#include <array>
#include <string>
#include <vector>

namespace pcl_decoration
{
namespace visualization
{
/** \brief One series of a plot. */
struct CurveSeries
{
  std::string name;  ///< legend entry
  std::vector<double> x;
  std::vector<double> y;  ///< same size as x
  std::array<unsigned char, 3> colour{{31, 119, 180}};
  bool points = false;  ///< draw markers only (a scatter), not a line
};

/** \brief One chart: its series and labels. Several panels are stacked top to bottom in one PNG. */
struct PlotPanel
{
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<CurveSeries> series;
};

/** \brief Draw \a panels stacked vertically into a PNG of \a width x \a height pixels.
 *  Returns false (and PCL_ERROR) when there is nothing to draw, a series' x and y sizes differ,
 *  the size is outside 1..16384, there is no X display, or the file cannot be written; then no
 *  file is written. */
bool savePlot(const std::vector<PlotPanel>& panels, const std::string& png_path, int width = 1000, int height = 600);
}  // namespace visualization
}  // namespace pcl_decoration
