// Tests of the pictures: labelled-cloud renders (Render.*) and curve plots (Plot.*).
// They need an X display: run them under scripts/with_display.sh (xvfb-run); without one they skip.

#include <pcl_decoration/visualization/curve_plot.h>
#include <pcl_decoration/visualization/labelled_cloud_renderer.h>

#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include "test_support.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace
{
namespace fs = std::filesystem;
using Colour = std::array<unsigned char, 3>;

using pcl_decoration_test::TempFolder;
using pcl_decoration_test::toolPath;

bool
haveDisplay()
{
  const char* display = std::getenv("DISPLAY");
  return display && *display;
}

#define REQUIRE_DISPLAY()                                                                                              \
  if (!haveDisplay())                                                                                                  \
  GTEST_SKIP() << "no X display: run under scripts/with_display.sh"

/** An RGB image read back from a PNG. */
struct Image
{
  int width = 0;
  int height = 0;
  std::vector<Colour> pixels;  // row by row, bottom row first (VTK's order)

  const Colour&
  at(int x, int y) const
  {
    return pixels[static_cast<std::size_t>(y) * width + x];
  }
};

Image
readPng(const std::string& path)
{
  Image image;
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(path.c_str()))
    return image;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* data = reader->GetOutput();
  int dims[3];
  data->GetDimensions(dims);
  const int components = data->GetNumberOfScalarComponents();
  image.width = dims[0];
  image.height = dims[1];
  const auto* bytes = static_cast<const unsigned char*>(data->GetScalarPointer());
  for (int i = 0; i < dims[0] * dims[1]; ++i)
    image.pixels.push_back({{bytes[i * components], bytes[i * components + std::min(1, components - 1)],
                             bytes[i * components + std::min(2, components - 1)]}});
  return image;
}

/** Pixels of exactly \a colour, in the left half and the right half of the image. */
std::pair<std::size_t, std::size_t>
countColour(const Image& image, const Colour& colour)
{
  std::pair<std::size_t, std::size_t> count{0, 0};
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y) == colour)
        (x < image.width / 2 ? count.first : count.second)++;
  return count;
}

/** Pixels within \a tolerance (per channel) of \a colour. */
std::size_t
countNear(const Image& image, const Colour& colour, int tolerance)
{
  std::size_t count = 0;
  for (const Colour& c : image.pixels)
    count += std::abs(c[0] - colour[0]) <= tolerance && std::abs(c[1] - colour[1]) <= tolerance &&
             std::abs(c[2] - colour[2]) <= tolerance;
  return count;
}

/** A tube of elliptic section (semi-axes 1.5 along y, 1 along z, so its smallest spread is z),
 *  6 long along x, tilted; a patch labelled 1 on its +z side, one labelled 2 on its -z side. */
pcl::PointCloud<pcl::PointXYZL>
tubeWithTwoPatches()
{
  const Eigen::Matrix3f tilt = Eigen::AngleAxisf(0.3f, Eigen::Vector3f(0.2f, 1.f, 0.4f).normalized()).matrix();
  pcl::PointCloud<pcl::PointXYZL> cloud;
  const int rings = 240, sectors = 120;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sectors; ++j)
    {
      const float s = -3.f + 6.f * (i + 0.5f) / rings;
      const float theta = 2.f * static_cast<float>(M_PI) * j / sectors;
      pcl::PointXYZL p;
      p.getVector3fMap() = tilt * Eigen::Vector3f(s, 1.5f * std::cos(theta), std::sin(theta));
      const bool band = std::abs(s) < 1.f && std::abs(std::cos(theta)) < 0.5f;
      p.label = band ? (std::sin(theta) > 0.f ? 1u : 2u) : 0u;
      cloud.push_back(p);
    }
  return cloud;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Render

TEST(Render, LabelColoursAreDistinct)
{
  const Colour background = pcl_decoration::visualization::labelColour(0);
  EXPECT_EQ(background[0], background[1]);  // grey
  EXPECT_EQ(background[1], background[2]);
  EXPECT_GE(background[0], 150);  // light, but visible on white
  EXPECT_LE(background[0], 235);
  std::set<Colour> seen{background, {{255, 255, 255}}};
  for (std::uint32_t label = 1; label <= 8; ++label)
  {
    const Colour c = pcl_decoration::visualization::labelColour(label);
    EXPECT_TRUE(seen.insert(c).second) << "label " << label;
    EXPECT_GE(std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}), 60) << "label " << label;  // saturated
  }
  // Any label has a colour, and it is never the background's.
  EXPECT_NE(pcl_decoration::visualization::labelColour(1000000), background);
}

TEST(Render, LabelledTubeShowsEachPatchOnOneSide)
{
  REQUIRE_DISPLAY();
  const TempFolder folder;
  const std::string png = folder / "tube.png";
  pcl_decoration::visualization::RenderOptions options;
  options.width = 800;
  options.height = 400;
  options.point_size = 3.;
  ASSERT_TRUE(pcl_decoration::visualization::renderLabelledCloud(tubeWithTwoPatches(), png, options));

  const Image image = readPng(png);
  ASSERT_EQ(image.width, 800);
  ASSERT_EQ(image.height, 400);
  const std::size_t total = image.pixels.size();
  const auto white = countColour(image, {{255, 255, 255}});
  const auto grey = countColour(image, pcl_decoration::visualization::labelColour(0));
  const auto one = countColour(image, pcl_decoration::visualization::labelColour(1));
  const auto two = countColour(image, pcl_decoration::visualization::labelColour(2));
  // Exact colours, nothing else (no shading, no blending).
  EXPECT_EQ(white.first + white.second + grey.first + grey.second + one.first + one.second + two.first + two.second,
            total);
  // The tube fills a good part of each view, the background the rest.
  EXPECT_GT(grey.first, total / 20);
  EXPECT_GT(grey.second, total / 20);
  EXPECT_GT(white.first + white.second, total / 5);
  // Seen from +z, patch 1 covers about a third of the tube's length and a third of its width:
  // about a ninth of the tube's silhouette, i.e. thousands of pixels, in one view only.
  const std::size_t patch_one = std::max(one.first, one.second), patch_two = std::max(two.first, two.second);
  EXPECT_GT(patch_one, total / 200);
  EXPECT_GT(patch_two, total / 200);
  EXPECT_LT(patch_one, (grey.first + grey.second) / 2);
  EXPECT_EQ(std::min(one.first, one.second), 0u);  // the other side of the tube hides it
  EXPECT_EQ(std::min(two.first, two.second), 0u);
  EXPECT_NE(one.first > 0, two.first > 0);  // front and back: one patch in each view
}

TEST(Render, DepthShadingDarkensButKeepsHues)
{
  REQUIRE_DISPLAY();
  const TempFolder folder;
  pcl_decoration::visualization::RenderOptions options;
  options.width = 800;
  options.height = 400;
  options.point_size = 3.;
  options.depth_shading = true;
  ASSERT_TRUE(pcl_decoration::visualization::renderLabelledCloud(tubeWithTwoPatches(), folder / "shaded.png", options));
  const Image image = readPng(folder / "shaded.png");
  ASSERT_EQ(image.width, 800);
  // Every non-white pixel is a label colour times a brightness in [0.5, 1]; the patch in front
  // keeps its full colour at its nearest points, and the tube shows a range of brightness.
  std::map<int, std::size_t> brightness_histogram;  // in tenths
  std::size_t patch_pixels = 0;
  for (const Colour& c : image.pixels)
  {
    if (c == Colour{{255, 255, 255}})
      continue;
    bool explained = false;
    for (std::uint32_t label = 0; label <= 2 && !explained; ++label)
    {
      const Colour base = pcl_decoration::visualization::labelColour(label);
      const double k = static_cast<double>(std::max({c[0], c[1], c[2]})) / std::max({base[0], base[1], base[2]});
      explained = k >= 0.5 - 1e-2 && k <= 1. + 1e-9 && std::abs(c[0] - k * base[0]) <= 1.5 &&
                  std::abs(c[1] - k * base[1]) <= 1.5 && std::abs(c[2] - k * base[2]) <= 1.5;
      if (explained && label == 0)
        brightness_histogram[static_cast<int>(k * 10.)]++;
      patch_pixels += explained && label > 0;
    }
    EXPECT_TRUE(explained) << int(c[0]) << " " << int(c[1]) << " " << int(c[2]);
  }
  EXPECT_GT(patch_pixels, image.pixels.size() / 100);
  EXPECT_GE(brightness_histogram.size(), 4u);  // from the front of the tube to its silhouette
  // Only the nearest points keep the flat colour: far fewer pixels than in the flat picture.
  options.depth_shading = false;
  ASSERT_TRUE(pcl_decoration::visualization::renderLabelledCloud(tubeWithTwoPatches(), folder / "flat.png", options));
  const auto shaded_grey = countColour(image, pcl_decoration::visualization::labelColour(0));
  const auto flat_grey = countColour(readPng(folder / "flat.png"), pcl_decoration::visualization::labelColour(0));
  EXPECT_LT(shaded_grey.first + shaded_grey.second, (flat_grey.first + flat_grey.second) / 4);
}

TEST(Render, SameCloudSamePicture)
{
  REQUIRE_DISPLAY();
  const TempFolder folder;
  pcl_decoration::visualization::RenderOptions options;
  options.width = 400;
  options.height = 300;
  const pcl::PointCloud<pcl::PointXYZL> cloud = tubeWithTwoPatches();
  ASSERT_TRUE(pcl_decoration::visualization::renderLabelledCloud(cloud, folder / "a.png", options));
  ASSERT_TRUE(pcl_decoration::visualization::renderLabelledCloud(cloud, folder / "b.png", options));
  const Image a = readPng(folder / "a.png"), b = readPng(folder / "b.png");
  ASSERT_EQ(a.width, 400);
  ASSERT_EQ(a.height, 300);
  EXPECT_TRUE(a.pixels == b.pixels);
}

TEST(Render, NothingToDrawWritesNoFile)
{
  REQUIRE_DISPLAY();
  const TempFolder folder;
  pcl::PointCloud<pcl::PointXYZL> empty;
  EXPECT_FALSE(pcl_decoration::visualization::renderLabelledCloud(empty, folder / "empty.png"));
  EXPECT_FALSE(fs::exists(folder / "empty.png"));

  pcl::PointCloud<pcl::PointXYZL> invalid;
  pcl::PointXYZL nan;
  nan.x = nan.y = nan.z = std::numeric_limits<float>::quiet_NaN();
  invalid.push_back(nan);
  EXPECT_FALSE(pcl_decoration::visualization::renderLabelledCloud(invalid, folder / "nan.png"));
  EXPECT_FALSE(fs::exists(folder / "nan.png"));

  EXPECT_FALSE(
      pcl_decoration::visualization::renderLabelledCloud(tubeWithTwoPatches(), folder / "no_such_folder/out.png"));
}

TEST(Render, ToolRendersUnlabelledCloudAndRefusesMissingInput)
{
  REQUIRE_DISPLAY();
  const std::string tool = toolPath("render");
  if (!fs::exists(tool))
    GTEST_SKIP() << tool << " is not built";
  const TempFolder folder;
  pcl::PointCloud<pcl::PointXYZ> unlabelled;
  for (const auto& p : tubeWithTwoPatches())
    unlabelled.push_back(pcl::PointXYZ(p.x, p.y, p.z));
  pcl::io::savePCDFileBinary(folder / "plain.pcd", unlabelled);

  const std::string quiet = " >/dev/null 2>" + (folder / "err.txt");
  ASSERT_EQ(std::system((tool + " " + (folder / "plain.pcd") + " " + (folder / "plain.png") +
                         " --width 300 --height 200 --point-size 2" + quiet)
                            .c_str()),
            0);
  const Image image = readPng(folder / "plain.png");
  ASSERT_EQ(image.width, 300);
  ASSERT_EQ(image.height, 200);
  const auto grey = countColour(image, pcl_decoration::visualization::labelColour(0));
  EXPECT_GT(grey.first, 0u);  // all background: grey in both views, no other label colour
  EXPECT_GT(grey.second, 0u);
  const auto one = countColour(image, pcl_decoration::visualization::labelColour(1));
  EXPECT_EQ(one.first + one.second, 0u);

  EXPECT_NE(std::system((tool + " " + (folder / "missing.pcd") + " " + (folder / "missing.png") + quiet).c_str()), 0);
  EXPECT_FALSE(fs::exists(folder / "missing.png"));
}

// ---------------------------------------------------------------------------------------------
// Plot

TEST(Plot, TwoSeriesInStackedPanels)
{
  REQUIRE_DISPLAY();
  const TempFolder folder;
  pcl_decoration::visualization::CurveSeries line, scatter;
  line.name = "sine";
  line.colour = {{220, 30, 30}};
  scatter.name = "samples";
  scatter.colour = {{20, 60, 220}};
  scatter.points = true;
  for (int i = 0; i <= 100; ++i)
  {
    line.x.push_back(0.1 * i);
    line.y.push_back(std::sin(0.1 * i));
    if (i % 5 == 0)
    {
      scatter.x.push_back(0.1 * i);
      scatter.y.push_back(std::cos(0.1 * i));
    }
  }
  pcl_decoration::visualization::PlotPanel top, bottom;
  top.title = "a line";
  top.x_label = "x";
  top.y_label = "sin x";
  top.series = {line};
  bottom.title = "a scatter";
  bottom.x_label = "x";
  bottom.y_label = "cos x";
  bottom.series = {scatter};
  const std::string png = folder / "plot.png";
  ASSERT_TRUE(pcl_decoration::visualization::savePlot({top, bottom}, png, 640, 480));

  const Image image = readPng(png);
  ASSERT_EQ(image.width, 640);
  ASSERT_EQ(image.height, 480);
  // Each colour appears, in its own panel: the line in the top half, the markers in the bottom half
  // (VTK's rows run bottom to top).
  std::size_t red_top = 0, red_bottom = 0, blue_top = 0, blue_bottom = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
    {
      const Colour& c = image.at(x, y);
      const bool red = std::abs(c[0] - 220) <= 8 && std::abs(c[1] - 30) <= 8 && std::abs(c[2] - 30) <= 8;
      const bool blue = std::abs(c[0] - 20) <= 8 && std::abs(c[1] - 60) <= 8 && std::abs(c[2] - 220) <= 8;
      (y >= image.height / 2 ? red_top : red_bottom) += red;
      (y >= image.height / 2 ? blue_top : blue_bottom) += blue;
    }
  EXPECT_GT(red_top, 200u);                  // a 2-pixel line across most of the width
  EXPECT_GT(blue_bottom, 21u * 4u);          // 21 markers of several pixels each
  EXPECT_LT(red_bottom, red_top / 10 + 30);  // (a legend swatch at most)
  EXPECT_LT(blue_top, blue_bottom / 10 + 30);
  EXPECT_GT(countNear(image, {{255, 255, 255}}, 0), image.pixels.size() / 3);  // white background
}

TEST(Plot, BadSeriesWriteNoFile)
{
  REQUIRE_DISPLAY();
  const TempFolder folder;
  pcl_decoration::visualization::CurveSeries mismatched;
  mismatched.x = {0., 1., 2.};
  mismatched.y = {0., 1.};
  pcl_decoration::visualization::PlotPanel panel;
  panel.series = {mismatched};
  EXPECT_FALSE(pcl_decoration::visualization::savePlot({panel}, folder / "mismatched.png"));
  EXPECT_FALSE(fs::exists(folder / "mismatched.png"));

  EXPECT_FALSE(pcl_decoration::visualization::savePlot({}, folder / "nothing.png"));
  EXPECT_FALSE(fs::exists(folder / "nothing.png"));
  pcl_decoration::visualization::PlotPanel empty_panel;
  empty_panel.series.resize(1);
  EXPECT_FALSE(pcl_decoration::visualization::savePlot({empty_panel}, folder / "empty.png"));
  EXPECT_FALSE(fs::exists(folder / "empty.png"));
}
