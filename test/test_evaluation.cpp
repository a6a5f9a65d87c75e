// Tests of evaluation.h (Evaluation.*) and io.h (Io.*).

#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/synthetic_limb.h>

#include <pcl/PolygonMesh.h>
#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <gtest/gtest.h>

#include "test_support.h"

#include <Eigen/Geometry>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{
namespace fs = std::filesystem;

using pcl_decoration::SyntheticLimb;
using pcl_decoration::SyntheticLimbParameters;
using pcl_decoration_test::TempFolder;
using pcl_decoration_test::toolPath;

/** A random labelled cloud with some NaN-free coordinates (fixed seed). */
pcl::PointCloud<pcl::PointXYZL>
randomLabelledCloud(std::size_t n, std::uint32_t seed)
{
  std::mt19937 generator(seed);
  std::uniform_real_distribution<float> coordinate(-5.f, 5.f);
  std::uniform_int_distribution<std::uint32_t> label(0, 4);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  for (std::size_t i = 0; i < n; ++i)
  {
    pcl::PointXYZL p;
    p.x = coordinate(generator);
    p.y = coordinate(generator);
    p.z = coordinate(generator);
    p.label = label(generator);
    cloud.push_back(p);
  }
  return cloud;
}

void
writeBytes(const std::string& path, const std::string& bytes)
{
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string
readBytes(const std::string& path)
{
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

/** Expects loadInputCloud to fail cleanly on \a path: false, an error naming the file, an empty cloud. */
void
expectLoadFails(const std::string& path)
{
  pcl::PointCloud<pcl::PointXYZL> cloud = randomLabelledCloud(3, 1);  // must be emptied
  pcl_decoration::InputCloudInfo info;
  EXPECT_FALSE(pcl_decoration::loadInputCloud(path, cloud, info)) << path;
  EXPECT_FALSE(info.error.empty()) << path;
  EXPECT_NE(info.error.find(path), std::string::npos) << info.error;
  EXPECT_EQ(info.error.find('\n'), std::string::npos) << info.error;
  EXPECT_TRUE(cloud.empty()) << path;
}

/** Distance from \a p to the triangle (a, b, c), by projection on its plane and clamping to the
 *  edges (an independent computation from the sampler's). */
double
pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      const Eigen::Vector3d& c)
{
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  const Eigen::Vector3d q = p - n.dot(p - a) * n;
  const auto inside = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    return n.dot((v - u).cross(q - u)) >= -1e-12;
  };
  if (inside(a, b) && inside(b, c) && inside(c, a))
    return (p - q).norm();
  const auto segment = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0., 1.);
    return (p - (u + t * (v - u))).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

/** A small closed mesh: a tetrahedron with faces of different areas. */
pcl::PolygonMesh
tetrahedron(std::vector<Eigen::Vector3d>& corners)
{
  corners = {{0., 0., 0.}, {4., 0., 0.}, {0., 2., 0.}, {0., 0., 1.}};
  pcl::PointCloud<pcl::PointXYZ> vertices;
  for (const Eigen::Vector3d& c : corners)
    vertices.push_back(pcl::PointXYZ(c.x(), c.y(), c.z()));
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2(vertices, mesh.cloud);
  for (const std::vector<int>& f : std::vector<std::vector<int>>{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}})
  {
    pcl::Vertices polygon;
    polygon.vertices.assign(f.begin(), f.end());
    mesh.polygons.push_back(polygon);
  }
  return mesh;
}

/** Exit status of a shell command. */
int
run(const std::string& command)
{
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Evaluation

TEST(Evaluation, HandCountedExample)
{
  // index:            0  1  2  3  4  5  6  7  8  9
  const std::vector<std::uint32_t> gt{0, 0, 1, 1, 1, 2, 2, 0, 0, 0};
  const std::vector<std::uint32_t> pred{0, 1, 1, 0, 1, 3, 0, 0, 0, 0};
  // Decoration in gt: 2..6 (N = 5); missed: 3 and 6 (U_N = 2); over: 1 (O_N = 1); both: 2, 4, 5.
  const pcl_decoration::SegmentationScore s = pcl_decoration::evaluateLabels(gt, pred);
  EXPECT_EQ(s.points, 10u);
  EXPECT_EQ(s.N, 5u);
  EXPECT_EQ(s.U_N, 2u);
  EXPECT_EQ(s.O_N, 1u);
  EXPECT_DOUBLE_EQ(s.undetected_ratio, 2. / 5.);
  EXPECT_DOUBLE_EQ(s.overdetected_ratio, 1. / 5.);
  EXPECT_DOUBLE_EQ(s.ER, 3. / 5.);
  EXPECT_DOUBLE_EQ(s.accuracy, 2. / 5.);
  EXPECT_DOUBLE_EQ(s.IoU, 3. / 6.);
  EXPECT_DOUBLE_EQ(s.F1, 6. / 9.);
  EXPECT_EQ(s.gt_parts, 2u);
  EXPECT_EQ(s.predicted_parts, 2u);
}

TEST(Evaluation, RandomLabelsMatchSetCounts)
{
  std::mt19937 generator(7);
  std::uniform_int_distribution<std::uint32_t> label(0, 3);
  std::vector<std::uint32_t> gt(5000), pred(5000);
  std::set<std::size_t> gt_set, pred_set;
  std::set<std::uint32_t> gt_labels, pred_labels;
  for (std::size_t i = 0; i < gt.size(); ++i)
  {
    gt[i] = label(generator) < 2 ? 0 : label(generator);  // about 3/8 decorated
    pred[i] = label(generator) < 2 ? 0 : label(generator);
    if (gt[i])
      gt_set.insert(i), gt_labels.insert(gt[i]);
    if (pred[i])
      pred_set.insert(i), pred_labels.insert(pred[i]);
  }
  std::vector<std::size_t> both, missed, extra;
  std::set_intersection(gt_set.begin(), gt_set.end(), pred_set.begin(), pred_set.end(), std::back_inserter(both));
  std::set_difference(gt_set.begin(), gt_set.end(), pred_set.begin(), pred_set.end(), std::back_inserter(missed));
  std::set_difference(pred_set.begin(), pred_set.end(), gt_set.begin(), gt_set.end(), std::back_inserter(extra));

  const pcl_decoration::SegmentationScore s = pcl_decoration::evaluateLabels(gt, pred);
  EXPECT_EQ(s.N, gt_set.size());
  EXPECT_EQ(s.U_N, missed.size());
  EXPECT_EQ(s.O_N, extra.size());
  const double union_size = gt_set.size() + pred_set.size() - both.size();
  EXPECT_DOUBLE_EQ(s.IoU, both.size() / union_size);
  EXPECT_NEAR(s.F1, 2. * s.IoU / (1. + s.IoU), 1e-12);  // F1 = 2 IoU / (1 + IoU)
  EXPECT_DOUBLE_EQ(s.ER, s.undetected_ratio + s.overdetected_ratio);
  EXPECT_DOUBLE_EQ(s.accuracy, 1. - s.ER);
  EXPECT_EQ(s.gt_parts, gt_labels.size());
  EXPECT_EQ(s.predicted_parts, pred_labels.size());
}

TEST(Evaluation, PerfectLabellingIgnoresPartNumbers)
{
  const std::vector<std::uint32_t> gt{0, 1, 1, 2, 0, 3};
  const std::vector<std::uint32_t> pred{0, 5, 5, 5, 0, 1};  // same decoration points, other parts
  const pcl_decoration::SegmentationScore s = pcl_decoration::evaluateLabels(gt, pred);
  EXPECT_EQ(s.U_N + s.O_N, 0u);
  EXPECT_EQ(s.ER, 0.);
  EXPECT_EQ(s.accuracy, 1.);
  EXPECT_EQ(s.IoU, 1.);
  EXPECT_EQ(s.F1, 1.);
  EXPECT_EQ(s.gt_parts, 3u);
  EXPECT_EQ(s.predicted_parts, 2u);
}

TEST(Evaluation, NoGroundTruthDecoration)
{
  const std::vector<std::uint32_t> none(4, 0);
  const pcl_decoration::SegmentationScore clean = pcl_decoration::evaluateLabels(none, none);
  EXPECT_EQ(clean.N, 0u);
  EXPECT_EQ(clean.ER, 0.);
  EXPECT_EQ(clean.IoU, 1.);

  const pcl_decoration::SegmentationScore over = pcl_decoration::evaluateLabels(none, {0, 1, 0, 0});
  EXPECT_EQ(over.O_N, 1u);
  EXPECT_TRUE(std::isinf(over.ER));
  EXPECT_TRUE(std::isinf(over.overdetected_ratio));
  EXPECT_EQ(over.IoU, 0.);
  EXPECT_EQ(over.F1, 0.);
  // JSON has no infinity: the line stays valid JSON.
  EXPECT_NE(over.toJson().find("\"ER\": null"), std::string::npos) << over.toJson();
  EXPECT_EQ(over.toJson().find("inf"), std::string::npos) << over.toJson();
}

TEST(Evaluation, DifferentSizesThrow)
{
  EXPECT_THROW(pcl_decoration::evaluateLabels({0, 1}, {0, 1, 1}), std::invalid_argument);
}

TEST(Evaluation, JsonLineCarriesEveryFigure)
{
  const pcl_decoration::SegmentationScore s =
      pcl_decoration::evaluateLabels({0, 0, 1, 1, 1, 2, 2, 0, 0, 0}, {0, 1, 1, 0, 1, 3, 0, 0, 0, 0});
  const std::string json = s.toJson();
  EXPECT_EQ(json.find('\n'), std::string::npos);
  ASSERT_EQ(json.front(), '{');
  ASSERT_EQ(json.back(), '}');
  // docs/design.md §4 order first, then the extras.
  const std::vector<std::string> keys{"N",
                                      "U_N",
                                      "O_N",
                                      "ER",
                                      "accuracy",
                                      "IoU",
                                      "F1",
                                      "undetected_ratio",
                                      "overdetected_ratio",
                                      "points",
                                      "gt_parts",
                                      "predicted_parts"};
  std::size_t previous = 0;
  std::map<std::string, double> values;
  for (const std::string& key : keys)
  {
    const std::regex pattern("\"" + key + "\": ([-0-9.e+]+)");
    std::smatch match;
    ASSERT_TRUE(std::regex_search(json, match, pattern)) << key << " in " << json;
    EXPECT_GE(static_cast<std::size_t>(match.position(0)), previous) << key;
    previous = match.position(0);
    values[key] = std::stod(match[1]);
  }
  EXPECT_EQ(values["N"], s.N);
  EXPECT_EQ(values["U_N"], s.U_N);
  EXPECT_EQ(values["O_N"], s.O_N);
  EXPECT_NEAR(values["ER"], s.ER, 1e-9);
  EXPECT_NEAR(values["accuracy"], s.accuracy, 1e-9);
  EXPECT_NEAR(values["IoU"], s.IoU, 1e-9);
  EXPECT_NEAR(values["F1"], s.F1, 1e-9);
  EXPECT_NEAR(values["undetected_ratio"], s.undetected_ratio, 1e-9);
  EXPECT_NEAR(values["overdetected_ratio"], s.overdetected_ratio, 1e-9);
  EXPECT_EQ(values["points"], s.points);
  EXPECT_EQ(values["gt_parts"], s.gt_parts);
  EXPECT_EQ(values["predicted_parts"], s.predicted_parts);
}

TEST(Evaluation, CloudsMustBeTheSamePoints)
{
  const pcl::PointCloud<pcl::PointXYZL> gt = randomLabelledCloud(200, 3);
  pcl::PointCloud<pcl::PointXYZL> pred = gt;
  for (auto& p : pred)
    p.label = p.label ? 0 : 1;  // everything wrong
  const pcl_decoration::SegmentationScore s = pcl_decoration::evaluateClouds(gt, pred);
  EXPECT_EQ(s.U_N, s.N);
  EXPECT_EQ(s.O_N, gt.size() - s.N);

  pcl::PointCloud<pcl::PointXYZL> shorter = pred;
  shorter.resize(199);
  EXPECT_THROW(pcl_decoration::evaluateClouds(gt, shorter), std::invalid_argument);

  pcl::PointCloud<pcl::PointXYZL> moved = pred;
  moved[57].y += 1e-3f;
  try
  {
    pcl_decoration::evaluateClouds(gt, moved);
    ADD_FAILURE() << "a moved point was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("57"), std::string::npos) << e.what();  // names the point
  }
  EXPECT_NO_THROW(pcl_decoration::evaluateClouds(gt, moved, 1e-2));

  // NaN matches NaN, not a number.
  pcl::PointCloud<pcl::PointXYZL> gt_nan = gt, pred_nan = pred;
  gt_nan[3].x = pred_nan[3].x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NO_THROW(pcl_decoration::evaluateClouds(gt_nan, pred_nan));
  EXPECT_THROW(pcl_decoration::evaluateClouds(gt_nan, pred), std::invalid_argument);
}

TEST(Evaluation, ToolPrintsJsonAndRefusesBadInput)
{
  if (!fs::exists(toolPath("evaluate")))
    GTEST_SKIP() << toolPath("evaluate") << " is not built";
  const TempFolder folder;
  const pcl::PointCloud<pcl::PointXYZL> gt = randomLabelledCloud(300, 5);
  pcl::PointCloud<pcl::PointXYZL> pred = gt;
  pred[0].label = gt[0].label ? 0 : 2;
  pcl::io::savePCDFileBinary(folder / "gt.pcd", gt);
  pcl::io::savePCDFileBinary(folder / "pred.pcd", pred);
  const std::string out = folder / "out.txt", err = folder / "err.txt";
  const std::string redirect = " >" + out + " 2>" + err;

  ASSERT_EQ(run(toolPath("evaluate") + " " + (folder / "gt.pcd") + " " + (folder / "pred.pcd") + redirect), 0);
  const std::string json = readBytes(out);
  const pcl_decoration::SegmentationScore expected = pcl_decoration::evaluateClouds(gt, pred);
  EXPECT_EQ(json, expected.toJson() + "\n");

  // Different points, a missing file, no label field: one line on stderr, non-zero exit.
  pcl::PointCloud<pcl::PointXYZL> other = pred;
  other[10].z += 1.f;
  pcl::io::savePCDFileBinary(folder / "other.pcd", other);
  pcl::PointCloud<pcl::PointXYZ> unlabelled;
  pcl::copyPointCloud(gt, unlabelled);
  pcl::io::savePCDFileBinary(folder / "unlabelled.pcd", unlabelled);
  pcl::PointCloud<pcl::PointXYZL> fewer = pred;
  fewer.resize(100);
  pcl::io::savePCDFileBinary(folder / "fewer.pcd", fewer);
  for (const std::string bad : {"other.pcd", "missing.pcd", "unlabelled.pcd", "fewer.pcd"})
  {
    EXPECT_NE(run(toolPath("evaluate") + " " + (folder / "gt.pcd") + " " + (folder / bad) + redirect), 0) << bad;
    const std::string message = readBytes(err);
    EXPECT_FALSE(message.empty()) << bad;
    EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
    EXPECT_TRUE(readBytes(out).empty()) << bad;
  }
}

// ---------------------------------------------------------------------------------------------
// Io

TEST(Io, PcdRoundTripWithLabel)
{
  const TempFolder folder;
  pcl::PointCloud<pcl::PointXYZL> original = randomLabelledCloud(500, 11);
  original[7].x = std::numeric_limits<float>::quiet_NaN();  // kept, in place
  const std::vector<std::pair<std::string, int>> formats{{"ascii.pcd", 0}, {"binary.pcd", 1}, {"compressed.pcd", 2}};
  for (const auto& [name, format] : formats)
  {
    const std::string path = folder / name;
    if (format == 0)
      pcl::io::savePCDFileASCII(path, original);
    else if (format == 1)
      pcl::io::savePCDFileBinary(path, original);
    else
      pcl::io::savePCDFileBinaryCompressed(path, original);
    pcl::PointCloud<pcl::PointXYZL> loaded;
    pcl_decoration::InputCloudInfo info;
    ASSERT_TRUE(pcl_decoration::loadInputCloud(path, loaded, info)) << info.error;
    EXPECT_TRUE(info.has_label);
    EXPECT_FALSE(info.from_mesh);
    EXPECT_TRUE(info.error.empty());
    ASSERT_EQ(loaded.size(), original.size());
    EXPECT_FALSE(loaded.is_dense);
    for (std::size_t i = 0; i < original.size(); ++i)
    {
      EXPECT_EQ(loaded[i].label, original[i].label);
      if (i == 7)
        EXPECT_TRUE(std::isnan(loaded[i].x));
      else
        EXPECT_NEAR((loaded[i].getVector3fMap() - original[i].getVector3fMap()).norm(), 0.f, 1e-5f) << name;
    }
  }
}

TEST(Io, PcdAndPlyWithoutLabel)
{
  const TempFolder folder;
  const pcl::PointCloud<pcl::PointXYZL> labelled = randomLabelledCloud(300, 12);
  pcl::PointCloud<pcl::PointXYZ> original;
  pcl::copyPointCloud(labelled, original);
  pcl::io::savePCDFileBinary(folder / "plain.pcd", original);
  pcl::io::savePLYFileBinary(folder / "plain.ply", original);
  for (const std::string name : {"plain.pcd", "plain.ply"})
  {
    pcl::PointCloud<pcl::PointXYZL> loaded;
    pcl_decoration::InputCloudInfo info;
    ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / name, loaded, info)) << info.error;
    EXPECT_FALSE(info.has_label);
    EXPECT_FALSE(info.from_mesh);
    ASSERT_EQ(loaded.size(), original.size());
    for (std::size_t i = 0; i < original.size(); ++i)
    {
      EXPECT_EQ(loaded[i].label, 0u);
      EXPECT_EQ(loaded[i].getVector3fMap(), original[i].getVector3fMap()) << name << " point " << i;
    }
  }
}

TEST(Io, PlyCloudWithLabel)
{
  const TempFolder folder;
  const pcl::PointCloud<pcl::PointXYZL> original = randomLabelledCloud(250, 13);
  pcl::io::savePLYFileBinary(folder / "labelled.ply", original);
  pcl::PointCloud<pcl::PointXYZL> loaded;
  pcl_decoration::InputCloudInfo info;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "labelled.ply", loaded, info)) << info.error;
  EXPECT_TRUE(info.has_label);
  ASSERT_EQ(loaded.size(), original.size());
  for (std::size_t i = 0; i < original.size(); ++i)
  {
    EXPECT_EQ(loaded[i].label, original[i].label);
    EXPECT_EQ(loaded[i].getVector3fMap(), original[i].getVector3fMap());
  }
}

TEST(Io, PlyMeshIsSampledOnItsTriangles)
{
  const TempFolder folder;
  std::vector<Eigen::Vector3d> corners;
  const pcl::PolygonMesh mesh = tetrahedron(corners);
  pcl::io::savePLYFile(folder / "ascii.ply", mesh);
  pcl::io::savePLYFileBinary(folder / "binary.ply", mesh);
  const std::vector<Eigen::Vector3i> faces{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::vector<double> areas;
  for (const Eigen::Vector3i& f : faces)
    areas.push_back(0.5 * (corners[f[1]] - corners[f[0]]).cross(corners[f[2]] - corners[f[0]]).norm());
  const double total_area = areas[0] + areas[1] + areas[2] + areas[3];

  const std::size_t samples = 4000;
  for (const std::string name : {"ascii.ply", "binary.ply"})
  {
    pcl::PointCloud<pcl::PointXYZL> cloud;
    pcl_decoration::InputCloudInfo info;
    ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / name, cloud, info, samples, 3)) << info.error;
    EXPECT_TRUE(info.from_mesh);
    EXPECT_FALSE(info.has_label);
    ASSERT_EQ(cloud.size(), samples);
    // Every point on a triangle; the share of each triangle follows its area.
    std::vector<double> hits(faces.size(), 0.);
    for (const pcl::PointXYZL& p : cloud)
    {
      EXPECT_EQ(p.label, 0u);
      const Eigen::Vector3d q = p.getVector3fMap().cast<double>();
      std::vector<double> distances;
      for (const Eigen::Vector3i& f : faces)
        distances.push_back(pointTriangleDistance(q, corners[f[0]], corners[f[1]], corners[f[2]]));
      const auto nearest = std::min_element(distances.begin(), distances.end());
      EXPECT_LT(*nearest, 1e-5) << q.transpose();
      hits[nearest - distances.begin()] += 1.;
    }
    for (std::size_t f = 0; f < faces.size(); ++f)
    {
      const double p = areas[f] / total_area;
      const double sigma = std::sqrt(samples * p * (1. - p));
      EXPECT_NEAR(hits[f], samples * p, 4. * sigma) << "face " << f;
    }
  }
}

TEST(Io, ObjAndStlMeshesAreSampledLikeTheirPly)
{
  // The tetrahedron as PLY, OBJ (its own vertices, corners as "a/t/n" and negative indices), binary
  // STL and ASCII STL (a triangle's own three vertices each): the same triangles in the same order,
  // so the same samples bit for bit.
  const TempFolder folder;
  std::vector<Eigen::Vector3d> corners;
  const pcl::PolygonMesh mesh = tetrahedron(corners);
  pcl::io::savePLYFileBinary(folder / "mesh.ply", mesh);
  std::string obj = "# a tetrahedron\no tetra\n";
  for (const Eigen::Vector3d& c : corners)
    obj += "v " + std::to_string(c.x()) + " " + std::to_string(c.y()) + " " + std::to_string(c.z()) + "\n";
  obj += "vn 0 0 1\nf 1/1/1 3/1/1 2/1/1\nf 1//1 2//1 4//1\nf -4 -1 -2\nf 2 3 4\n";
  writeBytes(folder / "mesh.obj", obj);
  std::string binary(80, ' '), ascii = "solid tetra\n";
  const std::uint32_t count = 4;
  binary.append(reinterpret_cast<const char*>(&count), 4);
  for (const pcl::Vertices& face : mesh.polygons)
  {
    const float normal[3] = {0.f, 0.f, 0.f};
    binary.append(reinterpret_cast<const char*>(normal), 12);
    ascii += "  facet normal 0 0 0\n    outer loop\n";
    for (const pcl::index_t v : face.vertices)
    {
      const float xyz[3] = {float(corners[v].x()), float(corners[v].y()), float(corners[v].z())};
      binary.append(reinterpret_cast<const char*>(xyz), 12);
      ascii +=
          "      vertex " + std::to_string(xyz[0]) + " " + std::to_string(xyz[1]) + " " + std::to_string(xyz[2]) + "\n";
    }
    binary.append(2, '\0');
    ascii += "    endloop\n  endfacet\n";
  }
  writeBytes(folder / "binary.stl", binary);
  writeBytes(folder / "ascii.stl", ascii + "endsolid tetra\n");

  pcl::PointCloud<pcl::PointXYZL> reference;
  pcl_decoration::InputCloudInfo info;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "mesh.ply", reference, info, 2000, 3)) << info.error;
  for (const std::string name : {"mesh.obj", "binary.stl", "ascii.stl"})
  {
    pcl::PointCloud<pcl::PointXYZL> cloud;
    ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / name, cloud, info, 2000, 3)) << info.error;
    EXPECT_TRUE(info.from_mesh) << name;
    ASSERT_TRUE(info.mesh) << name;
    EXPECT_EQ(info.mesh->polygons.size(), 4u) << name;
    ASSERT_EQ(cloud.size(), reference.size()) << name;
    for (std::size_t k = 0; k < cloud.size(); ++k)
      ASSERT_EQ(cloud[k].getVector3fMap(), reference[k].getVector3fMap()) << name << " sample " << k;
    pcl::PolygonMesh loaded;
    std::string error;
    EXPECT_TRUE(pcl_decoration::loadInputMesh(folder / name, loaded, error)) << error;
  }

  // Bad ones: one line naming the problem, nothing loaded.
  writeBytes(folder / "bad_corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
  writeBytes(folder / "nan_vertex.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  writeBytes(folder / "truncated.stl", binary.substr(0, binary.size() - 10));
  writeBytes(folder / "short_facet.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n");
  for (const std::string name : {"bad_corner.obj", "nan_vertex.obj", "truncated.stl", "short_facet.stl"})
  {
    pcl::PointCloud<pcl::PointXYZL> cloud;
    EXPECT_FALSE(pcl_decoration::loadInputCloud(folder / name, cloud, info)) << name;
    EXPECT_TRUE(cloud.empty()) << name;
    EXPECT_EQ(info.error.find('\n'), std::string::npos) << info.error;
    EXPECT_NE(info.error.find(name), std::string::npos) << info.error;
  }
}

TEST(Io, MeshSamplingIsDeterministicPerSeed)
{
  std::vector<Eigen::Vector3d> corners;
  const pcl::PolygonMesh mesh = tetrahedron(corners);
  pcl::PointCloud<pcl::PointXYZ> a, b, c;
  ASSERT_TRUE(pcl_decoration::sampleMeshSurface(mesh, 1000, 42, a));
  ASSERT_TRUE(pcl_decoration::sampleMeshSurface(mesh, 1000, 42, b));
  ASSERT_TRUE(pcl_decoration::sampleMeshSurface(mesh, 1000, 43, c));
  std::size_t same_as_other_seed = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(a[i].getVector3fMap(), b[i].getVector3fMap());
    same_as_other_seed += a[i].getVector3fMap() == c[i].getVector3fMap();
  }
  EXPECT_LT(same_as_other_seed, 5u);
}

TEST(Io, DegenerateMeshHasNoSamples)
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  vertices.push_back(pcl::PointXYZ(0, 0, 0));
  vertices.push_back(pcl::PointXYZ(1, 0, 0));
  vertices.push_back(pcl::PointXYZ(2, 0, 0));  // collinear
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2(vertices, mesh.cloud);
  pcl::Vertices flat, out_of_range, too_small;
  flat.vertices = {0, 1, 2};
  out_of_range.vertices = {0, 1, 7};
  too_small.vertices = {0, 1};
  mesh.polygons = {flat, out_of_range, too_small};
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back(pcl::PointXYZ(1, 1, 1));
  EXPECT_FALSE(pcl_decoration::sampleMeshSurface(mesh, 100, 1, cloud));
  EXPECT_TRUE(cloud.empty());
}

TEST(Io, AbsurdSampleCountsFailCleanly)
{
  const TempFolder folder;
  std::vector<Eigen::Vector3d> corners;
  const pcl::PolygonMesh mesh = tetrahedron(corners);
  pcl::io::savePLYFileBinary(folder / "mesh.ply", mesh);
  for (const std::size_t count : {std::size_t(0), std::numeric_limits<std::size_t>::max() / 2})
  {
    pcl::PointCloud<pcl::PointXYZ> samples;
    EXPECT_FALSE(pcl_decoration::sampleMeshSurface(mesh, count, 1, samples));
    EXPECT_TRUE(samples.empty());
    pcl::PointCloud<pcl::PointXYZL> cloud;
    pcl_decoration::InputCloudInfo info;
    EXPECT_FALSE(pcl_decoration::loadInputCloud(folder / "mesh.ply", cloud, info, count));
    EXPECT_FALSE(info.error.empty());
    EXPECT_TRUE(cloud.empty());
  }
}

TEST(Io, RealMeshLoadsAndSamples)
{
  // The scan sits beside the source tree (PCL_DECORATION_REAL_DATA_DIR, from CMake): missing data fails.
  const std::string path = std::string(PCL_DECORATION_REAL_DATA_DIR) + "/zenobia_right_forearm.ply";
  ASSERT_TRUE(fs::exists(path)) << path
                                << " is absent: the real scans belong in ../shared/data/real beside the "
                                   "source tree (or configure with -DPCL_DECORATION_REAL_DATA_DIR=<folder>)";
  pcl::PointCloud<pcl::PointXYZL> cloud;
  pcl_decoration::InputCloudInfo info;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(path, cloud, info, 20000, 1)) << info.error;
  EXPECT_TRUE(info.from_mesh);
  ASSERT_EQ(cloud.size(), 20000u);
  // Samples lie inside the box of the mesh's vertices, read independently with PCL, and fill it.
  pcl::PolygonMesh mesh;
  ASSERT_EQ(pcl::io::loadPLYFile(path, mesh), 0);
  EXPECT_GT(mesh.polygons.size(), 10000u);
  pcl::PointCloud<pcl::PointXYZ> vertices;
  pcl::fromPCLPointCloud2(mesh.cloud, vertices);
  Eigen::Array3f low = Eigen::Array3f::Constant(std::numeric_limits<float>::max()), high = -low;
  for (const auto& v : vertices)
    low = low.min(v.getArray3fMap()), high = high.max(v.getArray3fMap());
  Eigen::Array3f sample_low = Eigen::Array3f::Constant(std::numeric_limits<float>::max()), sample_high = -sample_low;
  for (const auto& p : cloud)
  {
    ASSERT_TRUE(pcl::isFinite(p));
    EXPECT_TRUE((p.getArray3fMap() >= low - 1e-6f).all() && (p.getArray3fMap() <= high + 1e-6f).all());
    sample_low = sample_low.min(p.getArray3fMap()), sample_high = sample_high.max(p.getArray3fMap());
  }
  EXPECT_TRUE(((sample_high - sample_low) > 0.9f * (high - low)).all());
}

TEST(Io, BadFilesFailCleanly)
{
  const TempFolder folder;
  expectLoadFails(folder / "missing.pcd");
  expectLoadFails(folder / "missing.ply");
  writeBytes(folder / "empty.pcd", "");
  writeBytes(folder / "empty.ply", "");
  expectLoadFails(folder / "empty.pcd");
  expectLoadFails(folder / "empty.ply");

  std::mt19937 generator(99);
  std::string garbage(4096, '\0');
  for (char& c : garbage)
    c = static_cast<char>(generator() & 0xff);
  writeBytes(folder / "garbage.pcd", garbage);
  writeBytes(folder / "garbage.ply", garbage);
  writeBytes(folder / "text.pcd", "this is not a point cloud\n");
  writeBytes(folder / "text.ply", "ply\nthis is not a header\n");
  expectLoadFails(folder / "garbage.pcd");
  expectLoadFails(folder / "garbage.ply");
  expectLoadFails(folder / "text.pcd");
  expectLoadFails(folder / "text.ply");

  // Truncated bodies of every format.
  const pcl::PointCloud<pcl::PointXYZL> cloud = randomLabelledCloud(1000, 4);
  pcl::io::savePCDFileASCII(folder / "a.pcd", cloud);
  pcl::io::savePCDFileBinary(folder / "b.pcd", cloud);
  pcl::io::savePCDFileBinaryCompressed(folder / "c.pcd", cloud);
  pcl::io::savePLYFileBinary(folder / "d.ply", cloud);
  pcl::io::savePLYFileASCII(folder / "e.ply", cloud);
  std::vector<Eigen::Vector3d> corners;
  pcl::io::savePLYFileBinary(folder / "f.ply", tetrahedron(corners));
  for (const std::string name : {"a.pcd", "b.pcd", "c.pcd", "d.ply", "e.ply", "f.ply"})
  {
    const std::string whole = readBytes(folder / name);
    const std::size_t keyword = std::min(whole.find("\nDATA "), whole.find("\nend_header"));
    ASSERT_NE(keyword, std::string::npos) << name;
    const std::size_t body = whole.find('\n', keyword + 1) + 1;
    writeBytes(folder / ("header_" + name), whole.substr(0, body));  // no body at all
    writeBytes(folder / ("half_" + name), whole.substr(0, (body + whole.size()) / 2));
    writeBytes(folder / ("short_" + name), whole.substr(0, whole.size() - 5));  // the last point cut
    for (const std::string prefix : {"header_", "half_", "short_"})
      expectLoadFails(folder / (prefix + name));
  }

  // Headers announcing far more than the file holds, or nothing.
  writeBytes(folder / "huge.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000000\n"
                                  "HEIGHT 1\nPOINTS 1000000000\nDATA binary\n0123456789");
  writeBytes(folder / "huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
                                  "property float y\nproperty float z\nend_header\n0123456789");
  writeBytes(folder / "zero.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\n"
                                  "HEIGHT 1\nPOINTS 0\nDATA ascii\n");
  writeBytes(folder / "zero.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                                  "property float z\nend_header\n");
  writeBytes(folder / "noxyz.pcd", "VERSION .7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\n"
                                   "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n");
  for (const std::string name : {"huge.pcd", "huge.ply", "zero.pcd", "zero.ply", "noxyz.pcd"})
    expectLoadFails(folder / name);

  // Not a file, not a known type.
  expectLoadFails(folder / "");
  writeBytes(folder / "cloud.las", "1 2 3\n");
  expectLoadFails(folder / "cloud.las");
}

// Text clouds as scanners and CloudCompare export them: x y z first, further columns ignored but
// for a label column a header names; a line that is not a point names its line.
TEST(Io, TextCloudsReadTheirColumns)
{
  const TempFolder folder;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  pcl_decoration::InputCloudInfo info;
  writeBytes(folder / "plain.xyz", "1 2 3\n\n4.5\t5e-1 -6 200 10 10\r\n");
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "plain.xyz", cloud, info)) << info.error;
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_FALSE(info.has_label);
  EXPECT_EQ(cloud[1].x, 4.5f);
  EXPECT_EQ(cloud[1].y, 0.5f);
  EXPECT_EQ(cloud[1].z, -6.f);
  EXPECT_EQ(cloud[1].label, 0u);

  writeBytes(folder / "labelled.txt", "# x y z intensity label\n0 0 0 0.7 2\n1 1 1 0.2 0\n");
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "labelled.txt", cloud, info)) << info.error;
  EXPECT_TRUE(info.has_label);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud[0].label, 2u);
  EXPECT_EQ(cloud[1].label, 0u);

  writeBytes(folder / "cc.asc", "//X,Y,Z,R,G,B,label\n1,2,3,255,0,0,1\n");
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "cc.asc", cloud, info)) << info.error;
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud[0].z, 3.f);
  EXPECT_EQ(cloud[0].label, 1u);

  writeBytes(folder / "bad.txt", "1 2 3\n4 five 6\n");
  EXPECT_FALSE(pcl_decoration::loadInputCloud(folder / "bad.txt", cloud, info));
  EXPECT_NE(info.error.find("line 2"), std::string::npos) << info.error;
  EXPECT_TRUE(cloud.empty());
  writeBytes(folder / "short.txt", "1 2\n");
  EXPECT_FALSE(pcl_decoration::loadInputCloud(folder / "short.txt", cloud, info));
  writeBytes(folder / "comments.txt", "# nothing but a comment\n\n");
  EXPECT_FALSE(pcl_decoration::loadInputCloud(folder / "comments.txt", cloud, info));
  writeBytes(folder / "nan.txt", "nan 0 0\n");
  EXPECT_FALSE(pcl_decoration::loadInputCloud(folder / "nan.txt", cloud, info));
}

// ---------------------------------------------------------------------------------------------
// Tool outputs: the format follows the path, the input is never overwritten, writes are all or
// nothing, and the viewers of the field see the label.

namespace
{
/** \brief Runs pcl_decoration_segment with \a arguments, its output into files of \a folder; the
 *  exit status. */
int
segmentTool(const std::string& arguments, const TempFolder& folder, const std::string& limits = "")
{
  return run("bash -c '" + limits + "exec " + toolPath("segment") + " " + arguments + "' >" + (folder / "log.txt") +
             " 2>" + (folder / "err.txt"));
}

/** \brief A small labelled arm written by the synth tool into \a folder as arm.pcd. */
std::string
smallArmFile(const TempFolder& folder)
{
  const std::string path = folder / "arm.pcd";
  EXPECT_EQ(run(toolPath("synth") + " " + path + " --points 3000 >/dev/null"), 0);
  return path;
}

/** \brief The names of the files in \a folder. */
std::set<std::string>
filesIn(const TempFolder& folder)
{
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(folder / "")))
    names.insert(entry.path().filename().string());
  return names;
}

/** \brief Column \a index (from 0) of every point line of a text file (lines not starting with a
 *  digit, a sign or a dot skipped), rounded to an integer. */
std::vector<std::uint32_t>
textColumn(const std::string& path, std::size_t index)
{
  std::vector<std::uint32_t> values;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && (std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '-' || line[0] == '.'))
    {
      std::istringstream words(line);
      std::string word;
      for (std::size_t k = 0; k <= index && words >> word; ++k)
        ;
      values.push_back(static_cast<std::uint32_t>(std::lround(std::stod(word))));
    }
  return values;
}

/** \brief The last column of every point line of a text file (lines not starting with a digit,
 *  a sign or a dot skipped). */
std::vector<std::uint32_t>
lastColumn(const std::string& path)
{
  std::vector<std::uint32_t> values;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && (std::isdigit(static_cast<unsigned char>(line[0])) || line[0] == '-' || line[0] == '.'))
      values.push_back(static_cast<std::uint32_t>(std::lround(std::stod(line.substr(line.find_last_of(' ') + 1)))));
  return values;
}
}  // namespace

TEST(ToolOutput, FormatsFollowTheExtension)
{
  const TempFolder folder;
  const std::string arm = smallArmFile(folder);
  ASSERT_EQ(segmentTool(arm + " " + (folder / "out.pcd"), folder), 0) << readBytes(folder / "err.txt");
  pcl::PointCloud<pcl::PointXYZL> reference, other;
  pcl_decoration::InputCloudInfo info;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "out.pcd", reference, info)) << info.error;
  EXPECT_TRUE(info.has_label);
  EXPECT_TRUE(std::any_of(reference.begin(), reference.end(), [](const pcl::PointXYZL& q) { return q.label > 0; }));
  // Every format reads back to the same points (text at 9 digits: a float exactly) and labels.
  for (const std::string name : {"out.ply", "out.txt", "out.xyz", "OUT.PLY"})
  {
    ASSERT_EQ(segmentTool(arm + " " + (folder / name), folder), 0) << name << ": " << readBytes(folder / "err.txt");
    ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / name, other, info)) << info.error;
    EXPECT_TRUE(info.has_label) << name;
    ASSERT_EQ(other.size(), reference.size()) << name;
    for (std::size_t i = 0; i < other.size(); ++i)
      ASSERT_TRUE(other[i].x == reference[i].x && other[i].y == reference[i].y && other[i].z == reference[i].z &&
                  other[i].label == reference[i].label)
          << name << ", point " << i;
  }
  const std::string ply = readBytes(folder / "out.ply");
  EXPECT_EQ(ply.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(ply.find("property uchar red\n"), std::string::npos);
  EXPECT_NE(ply.find("property float scalar_label\nend_header\n"), std::string::npos);
  EXPECT_EQ(readBytes(folder / "out.txt").rfind("# x y z label\n", 0), 0u);
  // Another extension is refused before any work: one line, no file.
  const auto before = filesIn(folder);
  EXPECT_EQ(segmentTool(arm + " " + (folder / "out.las"), folder), 2);
  const std::string message = readBytes(folder / "err.txt");
  EXPECT_NE(message.find("unknown extension"), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_EQ(filesIn(folder), before);
}

TEST(ToolOutput, HeightsAreTheDistancesAboveTheTrueBackground)
{
  // --heights writes each point's height above the base surface: on a synthetic arm, against the
  // generator's own distance of the point from the true background (the limb without decoration).
  // Under the sanitizers a third of the points: the same fields written, instrumented.
  const TempFolder folder;
  auto p = pcl_decoration::SyntheticLimbParameters::preset("arm");
  p.point_count = pcl_decoration_test::sanitized() ? 6000 : 18000;
  const pcl_decoration::SyntheticLimb limb(p);
  pcl::PointCloud<pcl::PointXYZL> input;
  limb.generate(input);
  const std::string arm = folder / "arm.pcd";
  ASSERT_EQ(pcl::io::savePCDFileBinary(arm, input), 0);
  ASSERT_EQ(segmentTool(arm + " " + (folder / "h.pcd") + " --heights", folder), 0) << readBytes(folder / "err.txt");
  ASSERT_EQ(segmentTool(arm + " " + (folder / "h.txt") + " --heights", folder), 0) << readBytes(folder / "err.txt");
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPCDFile(folder / "h.pcd", blob), 0);
  pcl::PointCloud<pcl::PointXYZL> labelled;
  pcl::fromPCLPointCloud2(blob, labelled);
  const auto height = std::find_if(blob.fields.begin(), blob.fields.end(),
                                   [](const pcl::PCLPointField& f) { return f.name == "height"; });
  ASSERT_NE(height, blob.fields.end());
  ASSERT_EQ(height->datatype, pcl::PCLPointField::FLOAT32);
  ASSERT_EQ(labelled.size(), input.size());
  // The text output: the same labels and heights, "x y z label height" (9 digits: a float exactly).
  EXPECT_EQ(readBytes(folder / "h.txt").rfind("# x y z label height\n", 0), 0u);
  std::ifstream text(folder / "h.txt");
  std::string line;
  std::getline(text, line);
  std::vector<double> error, decoration_error;
  for (std::size_t i = 0; i < labelled.size(); ++i)
  {
    float h;
    std::memcpy(&h, blob.data.data() + i * blob.point_step + height->offset, 4);
    ASSERT_TRUE(std::getline(text, line));
    std::istringstream columns(line);
    float x, y, z, h_text;
    std::uint32_t label;
    columns >> x >> y >> z >> label >> h_text;
    ASSERT_EQ(label, labelled[i].label) << i;
    ASSERT_EQ(h_text, h) << i;
    ASSERT_TRUE(std::isfinite(h)) << i;
    const double truth = limb.distanceToBackground(input[i].getVector3fMap().cast<double>());
    error.push_back(std::abs(h - truth) / p.radius);
    if (input[i].label != 0)
      decoration_error.push_back(error.back());
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  ASSERT_FALSE(decoration_error.empty());
  EXPECT_LT(median(error), 0.01) << "of R, all points";
  EXPECT_LT(median(decoration_error), 0.01) << "of R, the true decoration";
  // Without a base surface (--method template) there are no heights: one line, no file. (A mesh
  // OUTPUT's vertex heights: MeshInMeshOutLabelsTheMeshesOwnVerticesAndFaces.)
  EXPECT_EQ(segmentTool(arm + " " + (folder / "t.pcd") + " --heights --method template", folder), 2);
  const std::string message = readBytes(folder / "err.txt");
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_FALSE(fs::exists(folder / "t.pcd"));
}

TEST(ToolOutput, TheInputIsNeverOverwritten)
{
  const TempFolder folder;
  const std::string arm = smallArmFile(folder);
  const std::string bytes = readBytes(arm);
  fs::create_symlink(arm, folder / "link.pcd");
  for (const std::string& args : {arm + " " + arm, arm + " " + (folder / "link.pcd"), (folder / "link.pcd") + " " + arm,
                                  arm + " " + (folder / "out.pcd") + " --filled " + (folder / "out.pcd"),
                                  arm + " " + (folder / "out.pcd") + " --filled " + arm})
  {
    EXPECT_EQ(segmentTool(args, folder), 2) << args;
    const std::string message = readBytes(folder / "err.txt");
    EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
    EXPECT_EQ(readBytes(arm), bytes) << args;
    EXPECT_FALSE(fs::exists(folder / "out.pcd")) << args;
  }
}

// A cloud above --chunk-points is segmented in slabs (ChunkedDecorationSegmentation): every point
// written once, the labels near the one-run tool's; --parts, which needs one run's base surface,
// is refused then with one line and no file.
TEST(ToolOutput, ACloudAboveTheChunkPointsIsSegmentedInSlabs)
{
  const TempFolder folder;
  const std::string arm = folder / "arm.pcd", one = folder / "one.pcd", slabs = folder / "slabs.pcd";
  // Under the sanitizers half the points: the same runs, instrumented.
  const bool small = pcl_decoration_test::sanitized();
  const std::string most = small ? " --chunk-points 5000" : " --chunk-points 10000";
  ASSERT_EQ(run(toolPath("synth") + " " + arm + (small ? " --points 6000" : " --points 12000") + " >/dev/null"), 0);
  ASSERT_EQ(segmentTool(arm + " " + one, folder), 0) << readBytes(folder / "err.txt");
  ASSERT_EQ(segmentTool(arm + " " + slabs + most, folder), 0) << readBytes(folder / "err.txt");
  EXPECT_NE(readBytes(folder / "log.txt").find("2 slabs across"), std::string::npos) << readBytes(folder / "log.txt");
  pcl::PointCloud<pcl::PointXYZL> input, a, b;
  pcl_decoration::InputCloudInfo info;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(arm, input, info)) << info.error;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(one, a, info)) << info.error;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(slabs, b, info)) << info.error;
  ASSERT_EQ(b.size(), input.size());
  ASSERT_EQ(a.size(), input.size());
  std::size_t differ = 0, decoration = 0;
  for (std::size_t k = 0; k < b.size(); ++k)
  {
    EXPECT_EQ(b[k].getVector3fMap(), input[k].getVector3fMap());
    differ += (a[k].label != 0) != (b[k].label != 0);
    decoration += b[k].label != 0;
  }
  EXPECT_GT(decoration, 0u);
  EXPECT_LE(differ, b.size() / 100) << "labels that differ from one run";
  fs::remove(slabs);
  EXPECT_EQ(segmentTool(arm + " " + slabs + most + " --parts " + (folder / "parts"), folder), 1);
  const std::string message = readBytes(folder / "err.txt");
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_FALSE(fs::exists(slabs));
  EXPECT_FALSE(fs::exists(folder / "parts"));
}

// A write that fails (a file size limit; a second output that cannot be written) leaves the file
// already at the output path as it was, and no other file behind.
TEST(ToolOutput, AFailedWriteLeavesTheEarlierFile)
{
  const TempFolder folder;
  const std::string arm = smallArmFile(folder);
  const std::string out = folder / "out.pcd";
  writeBytes(out, "an earlier result\n");
  const auto before = filesIn(folder);
  EXPECT_NE(segmentTool(arm + " " + out, folder, "ulimit -f 16; "), 0);  // 8 KB: the output needs 48 KB
  EXPECT_EQ(readBytes(out), "an earlier result\n");
  auto after = filesIn(folder);
  after.erase("log.txt");
  after.erase("err.txt");
  EXPECT_EQ(after, before);
  const std::string message = readBytes(folder / "err.txt");
  EXPECT_NE(message.find("cannot write"), std::string::npos) << message;

  EXPECT_NE(segmentTool(arm + " " + out + " --filled " + (folder / "no_such_folder/filled.pcd"), folder), 0);
  EXPECT_EQ(readBytes(out), "an earlier result\n");
  after = filesIn(folder);
  after.erase("log.txt");
  after.erase("err.txt");
  EXPECT_EQ(after, before);

  // And when every file can be written, the earlier one is replaced.
  ASSERT_EQ(segmentTool(arm + " " + out, folder), 0) << readBytes(folder / "err.txt");
  pcl::PointCloud<pcl::PointXYZL> result;
  pcl_decoration::InputCloudInfo info;
  EXPECT_TRUE(pcl_decoration::loadInputCloud(out, result, info)) << info.error;
}

// A full disk (every write fails with ENOSPC), a kill in the middle of the file and a kill just
// before the rename (faults injected at the system calls by strace), and a folder the tool may not
// write in (run as an unprivileged user: root writes anywhere). Each leaves the earlier file as it
// was, byte for byte, and nothing under another name but, after a kill (nothing can clean up), the
// hidden temporary beside it.
TEST(ToolOutput, AFullDiskAReadOnlyFolderOrAKillLeaveTheEarlierFile)
{
  const TempFolder folder;
  const std::string arm = smallArmFile(folder);
  const std::string earlier = "an earlier result\n";
  const auto newNames = [](const std::set<std::string>& before, std::set<std::string> after) {
    for (const std::string& name : before)
      after.erase(name);
    return after;
  };
  struct Fault
  {
    std::string what, strace;
    int status;                        // the tool's exit status: 1 (its own error) or 137 (killed)
    std::vector<std::string> outputs;  // .txt and .ply: the tool's writers; .pcd: PCL's (mmap)
  };
  const std::string strace = "strace -f -o /dev/null ";
  const std::string renames = "rename,renameat,renameat2";
  for (const Fault& fault : {Fault{"disk full",
                                   strace + "-e trace=write,fallocate -e inject=write,fallocate:error=ENOSPC ",
                                   1,
                                   {"out.txt", "out.ply", "out.pcd"}},
                             Fault{"killed mid-write",
                                   strace + "-e trace=write -e inject=write:signal=KILL:when=2 ",
                                   137,
                                   {"out.txt", "out.ply"}},
                             Fault{"killed before the rename",
                                   strace + "-e trace=" + renames + " -e inject=" + renames + ":signal=KILL ",
                                   137,
                                   {"out.txt", "out.ply", "out.pcd"}}})
  {
    // Under the sanitizers: one format each (the same staging), and no full disk, since the
    // sanitizer runtime's own first write (a pipe probing memory, before main) fails then too.
    if (pcl_decoration_test::sanitized() && fault.status == 1)
      continue;
    for (const std::string& name : fault.outputs)
    {
      if (pcl_decoration_test::sanitized() && name != fault.outputs.front())
        continue;
      const std::string out = folder / name;
      writeBytes(out, earlier);
      const auto before = filesIn(folder);
      // LeakSanitizer stops the threads with ptrace, which strace holds: no leak check here.
      const int status = run("bash -c 'ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=0 exec " + fault.strace +
                             toolPath("segment") + " " + arm + " " + out + " -q' >/dev/null 2>" + (folder / "err.txt"));
      EXPECT_EQ(status, fault.status) << fault.what << ", " << name << ": " << readBytes(folder / "err.txt");
      EXPECT_EQ(readBytes(out), earlier) << fault.what << ", " << name;
      std::set<std::string> added = newNames(before, filesIn(folder));
      added.erase("err.txt");
      for (const std::string& file : added)
      {
        EXPECT_EQ(fault.status, 137) << fault.what << ", " << name << ": " << file << " left";
        EXPECT_EQ(file.rfind("." + name + ".", 0), 0u) << fault.what << ", " << name << ": " << file << " left";
        fs::remove(folder / file);
      }
    }
  }

  // A folder without write permission, with an earlier file in it.
  const std::string locked = folder / "locked";
  fs::create_directory(locked);
  writeBytes(locked + "/out.txt", earlier);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  const std::string user = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const int status = run("bash -c 'exec " + user + toolPath("segment") + " " + arm + " " + locked + "/out.txt -q' " +
                         ">/dev/null 2>" + (folder / "err.txt"));
  const std::string message = readBytes(folder / "err.txt");
  EXPECT_EQ(status, 1) << message;
  EXPECT_NE(message.find("cannot write"), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_EQ(readBytes(locked + "/out.txt"), earlier);
  EXPECT_EQ(std::distance(fs::directory_iterator(locked), fs::directory_iterator()), 1);
  fs::permissions(locked, fs::perms::owner_all, fs::perm_options::add);
}

// CloudCompare (command line, under a display) and Open3D (open3d.t.io) read the labelled PLY and
// the text file with the label as a field; the test command installs both (Debian's cloudcompare
// and python3-open3d).
TEST(ToolOutput, CloudCompareAndOpen3DSeeTheLabel)
{
  const TempFolder folder;
  const std::string arm = smallArmFile(folder);
  ASSERT_EQ(segmentTool(arm + " " + (folder / "out.ply"), folder), 0) << readBytes(folder / "err.txt");
  ASSERT_EQ(segmentTool(arm + " " + (folder / "out.txt"), folder), 0) << readBytes(folder / "err.txt");
  pcl::PointCloud<pcl::PointXYZL> reference;
  pcl_decoration::InputCloudInfo info;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "out.ply", reference, info)) << info.error;
  std::vector<std::uint32_t> labels;
  for (const auto& q : reference)
    labels.push_back(q.label);

  const std::string display = std::getenv("DISPLAY") ? "" : "xvfb-run -a ";
  for (const std::string name : {"out.ply", "out.txt"})
  {
    const std::string exported = folder / (name + ".asc");
    ASSERT_EQ(run(display + "CloudCompare -SILENT -AUTO_SAVE OFF -O " + (folder / name) +
                  " -C_EXPORT_FMT ASC -ADD_HEADER -SAVE_CLOUDS FILE " + exported + " >" + (folder / "cc.txt") +
                  " 2>&1"),
              0)
        << "CloudCompare (Debian package cloudcompare) failed or is missing: " << readBytes(folder / "cc.txt");
    const std::string header = readBytes(exported).substr(0, readBytes(exported).find('\n'));
    EXPECT_EQ(header, name == "out.ply" ? "//X Y Z R G B label" : "//X Y Z Scalar_field") << name;
    EXPECT_EQ(lastColumn(exported), labels) << name;
  }

  const std::string script = folder / "read.py", read = folder / "open3d.txt";
  writeBytes(script, "import sys, open3d\n"
                     "cloud = open3d.t.io.read_point_cloud(sys.argv[1])\n"
                     "for value in cloud.point['scalar_label'].numpy().ravel():\n"
                     "    print('%d' % value)\n");
  ASSERT_EQ(run("/usr/bin/python3 " + script + " " + (folder / "out.ply") + " >" + read + " 2>" + (folder / "py.txt")),
            0)
      << "Open3D (Debian package python3-open3d) failed or is missing: " << readBytes(folder / "py.txt");
  EXPECT_EQ(lastColumn(read), labels);
}

// ---------------------------------------------------------------------------------------------
// Mesh in, mesh out: the input mesh's own vertices and faces labelled.

namespace
{
/** \brief The labelled mesh the segment tool writes (tools::writeLabelledMesh), read by its own
 *  parser: each vertex x y z (float), r g b, scalar_label (float); each face a uchar count, int
 *  indices, r g b, scalar_label. */
struct LabelledMeshFile
{
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::vector<int>> faces;
  std::vector<std::uint32_t> vertex_labels, face_labels;
  std::map<std::string, std::vector<double>> vertex_properties;  ///< every vertex property by name
};

/** \brief A scalar PLY property type: its size and how its bytes read as a double. */
struct PlyScalar
{
  std::size_t size;
  double (*read)(const unsigned char*);
};

template <typename T>
double
readAs(const unsigned char* at)
{
  T value;
  std::memcpy(&value, at, sizeof(T));
  return static_cast<double>(value);
}

/** \brief Reads a binary little-endian PLY as writeLabelledMesh writes it: any scalar vertex
 *  properties (x y z and scalar_label among them), faces of a uchar-counted int list then red
 *  green blue and scalar_label. */
bool
readLabelledMeshFile(const std::string& path, LabelledMeshFile& mesh)
{
  static const std::map<std::string, PlyScalar> scalars = {
      {"char", {1, readAs<std::int8_t>}},   {"uchar", {1, readAs<std::uint8_t>}},
      {"short", {2, readAs<std::int16_t>}}, {"ushort", {2, readAs<std::uint16_t>}},
      {"int", {4, readAs<std::int32_t>}},   {"uint", {4, readAs<std::uint32_t>}},
      {"float", {4, readAs<float>}},        {"double", {8, readAs<double>}}};
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t vertices = 0, faces = 0;
  std::vector<std::pair<const PlyScalar*, std::string>> properties;  // (type, name) of the vertex
  bool in_vertex = false;
  while (std::getline(in, line) && line != "end_header")
  {
    std::istringstream words(line);
    std::string keyword, first, second;
    words >> keyword >> first >> second;
    if (keyword == "element")
    {
      in_vertex = first == "vertex";
      (in_vertex ? vertices : faces) = std::stoul(second);
    }
    else if (keyword == "property" && in_vertex)
    {
      if (!scalars.count(first))
        return false;
      properties.emplace_back(&scalars.at(first), second);
    }
  }
  const auto read = [&in](void* data, std::size_t size) {
    return static_cast<bool>(in.read(static_cast<char*>(data), static_cast<std::streamsize>(size)));
  };
  unsigned char record[8];
  for (std::size_t i = 0; i < vertices; ++i)
    for (const auto& [type, name] : properties)
    {
      if (!read(record, type->size))
        return false;
      mesh.vertex_properties[name].push_back(type->read(record));
    }
  auto& p = mesh.vertex_properties;
  if (vertices == 0 || !p.count("x") || !p.count("y") || !p.count("z") || !p.count("scalar_label"))
    return false;
  for (std::size_t i = 0; i < vertices; ++i)
  {
    mesh.vertices.emplace_back(float(p["x"][i]), float(p["y"][i]), float(p["z"][i]));
    mesh.vertex_labels.push_back(static_cast<std::uint32_t>(p["scalar_label"][i]));
  }
  for (std::size_t f = 0; f < faces; ++f)
  {
    unsigned char count, rgb[3];
    float label;
    if (!read(&count, 1))
      return false;
    std::vector<int> corners(count);
    if (!read(corners.data(), 4 * std::size_t(count)) || !read(rgb, 3) || !read(&label, 4))
      return false;
    mesh.faces.push_back(corners);
    mesh.face_labels.push_back(static_cast<std::uint32_t>(label));
  }
  return in.peek() == std::char_traits<char>::eof();
}
}  // namespace

TEST(ToolOutput, MeshInMeshOutLabelsTheMeshesOwnVerticesAndFaces)
{
  // The arm preset meshed on its analytic surface: a grid in (s, theta), each vertex with the
  // generator's label there, each face with the label at its middle (its truth).
  const SyntheticLimbParameters arm = SyntheticLimbParameters::preset("arm");
  const SyntheticLimb limb(arm);
  // Under the sanitizers (sanitized()) a quarter of the grid and of the sample: the same transfer
  // and writer, each run a whole instrumented one.
  const bool small = pcl_decoration_test::sanitized();
  const int rings = small ? 200 : 400, around = small ? 128 : 256;
  const std::string samples_option = small ? " --mesh-points 25000" : "";
  const double length = limb.centrelineLength(), step = 2. * M_PI / around;
  // Each vertex also has a colour and a normal of its own (arbitrary values), which the mesh
  // OUTPUT must carry.
  pcl::PointCloud<pcl::PointXYZRGBNormal> grid;
  std::vector<std::uint32_t> vertex_truth, face_truth;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < around; ++j)
    {
      const double s = length * (i + 0.5) / rings;
      const Eigen::Vector3d p = limb.surfacePoint(s, j * step);
      pcl::PointXYZRGBNormal v;
      v.getVector3fMap() = p.cast<float>();
      v.r = static_cast<std::uint8_t>(i % 256);
      v.g = static_cast<std::uint8_t>(j % 256);
      v.b = 77;
      v.normal_x = 0.25f * float(i % 4);
      v.normal_y = -0.5f;
      v.normal_z = 1.f / float(1 + j % 8);
      grid.push_back(v);
      vertex_truth.push_back(limb.labelAt(s, j * step));
    }
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2(grid, mesh.cloud);
  // Two triangles per grid cell; a face's truth is the label at the mean (s, theta) of its corners.
  const auto s_of = [&](int i) { return length * (i + 0.5) / rings; };
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < around; ++j)
      for (const std::array<std::pair<int, int>, 3>& corners :
           {std::array<std::pair<int, int>, 3>{{{i, j}, {i + 1, j}, {i + 1, j + 1}}},
            std::array<std::pair<int, int>, 3>{{{i, j}, {i + 1, j + 1}, {i, j + 1}}}})
      {
        pcl::Vertices face;
        double s = 0., theta = 0.;
        for (const auto& [a, b] : corners)
        {
          face.vertices.push_back(a * around + b % around);
          s += s_of(a) / 3.;
          theta += b * step / 3.;
        }
        mesh.polygons.push_back(face);
        face_truth.push_back(limb.labelAt(s, theta));
      }
  const TempFolder folder;
  const std::string in = folder / "arm_mesh.ply";
  ASSERT_EQ(pcl::io::savePLYFileBinary(in, mesh), 0);

  // The samples the segmentation ran on (OUTPUT .pcd), scored against the true surface's labels.
  ASSERT_EQ(segmentTool(in + " " + (folder / "samples.pcd") + samples_option, folder), 0)
      << readBytes(folder / "err.txt");
  pcl::PointCloud<pcl::PointXYZL> samples;
  pcl_decoration::InputCloudInfo info;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "samples.pcd", samples, info)) << info.error;
  std::vector<std::uint32_t> sample_truth, sample_labels;
  for (const auto& q : samples)
  {
    sample_truth.push_back(limb.nearestSurfacePoint(q.getVector3fMap().cast<double>()).label);
    sample_labels.push_back(q.label);
  }
  const double cloud_er = pcl_decoration::evaluateLabels(sample_truth, sample_labels).ER;

  // The mesh back (OUTPUT .ply): the same vertices and faces in the same order, each labelled,
  // each vertex with its own colour and normal and its height above the base surface.
  ASSERT_EQ(segmentTool(in + " " + (folder / "out.ply") + samples_option + " --heights --parts " + (folder / "parts"),
                        folder),
            0)
      << readBytes(folder / "err.txt");
  LabelledMeshFile out;
  ASSERT_TRUE(readLabelledMeshFile(folder / "out.ply", out));
  ASSERT_EQ(out.vertices.size(), grid.size());
  ASSERT_EQ(out.faces.size(), mesh.polygons.size());
  auto& properties = out.vertex_properties;
  for (const char* name : {"red", "green", "blue", "nx", "ny", "nz", "height"})
    ASSERT_EQ(properties[name].size(), grid.size()) << name;
  std::vector<double> height_error;
  for (std::size_t k = 0; k < grid.size(); ++k)
  {
    ASSERT_EQ(out.vertices[k], grid[k].getVector3fMap()) << "vertex " << k;
    ASSERT_EQ(properties["red"][k], grid[k].r) << k;
    ASSERT_EQ(properties["green"][k], grid[k].g) << k;
    ASSERT_EQ(properties["blue"][k], grid[k].b) << k;
    ASSERT_EQ(properties["nx"][k], grid[k].normal_x) << k;
    ASSERT_EQ(properties["ny"][k], grid[k].normal_y) << k;
    ASSERT_EQ(properties["nz"][k], grid[k].normal_z) << k;
    const double truth = limb.distanceToBackground(grid[k].getVector3fMap().cast<double>());
    if (std::isfinite(properties["height"][k]))
      height_error.push_back(std::abs(properties["height"][k] - truth) / arm.radius);
  }
  // Every vertex has a sample, and so a height (the base surface spans the whole arm); the sample's
  // is the vertex's to within the samples' spacing.
  ASSERT_EQ(height_error.size(), grid.size());
  std::nth_element(height_error.begin(), height_error.begin() + height_error.size() / 2, height_error.end());
  std::printf("vertex heights: median difference from the truth %.4f R\n", height_error[height_error.size() / 2]);
  EXPECT_LT(height_error[height_error.size() / 2], 0.01) << "of R, the vertices' median";
  for (std::size_t f = 0; f < mesh.polygons.size(); ++f)
    ASSERT_EQ(out.faces[f], std::vector<int>(mesh.polygons[f].vertices.begin(), mesh.polygons[f].vertices.end()));
  const double vertex_er = pcl_decoration::evaluateLabels(vertex_truth, out.vertex_labels).ER;
  const double face_er = pcl_decoration::evaluateLabels(face_truth, out.face_labels).ER;
  std::printf("ER: samples %.4f, mesh vertices %.4f, mesh faces %.4f\n", cloud_er, vertex_er, face_er);
  EXPECT_LE(vertex_er, cloud_er + 0.01) << "samples " << cloud_er;
  EXPECT_LE(face_er, cloud_er + 0.01) << "samples " << cloud_er;
  EXPECT_LT(cloud_er, 0.15);

  // The viewers of the field see the labelled mesh: CloudCompare the vertices' scalar field
  // "label", Open3D the vertex scalar_label and the mesh with a colour per vertex.
  const std::string display = std::getenv("DISPLAY") ? "" : "xvfb-run -a ";
  const std::string exported = folder / "vertices.asc";
  ASSERT_EQ(run(display + "CloudCompare -SILENT -AUTO_SAVE OFF -O " + (folder / "out.ply") +
                " -EXTRACT_VERTICES -C_EXPORT_FMT ASC -ADD_HEADER -SAVE_CLOUDS FILE " + exported + " >" +
                (folder / "cc.txt") + " 2>&1"),
            0)
      << "CloudCompare (Debian package cloudcompare) failed or is missing: " << readBytes(folder / "cc.txt");
  EXPECT_EQ(readBytes(exported).substr(0, readBytes(exported).find('\n')), "//X Y Z R G B label Nx Ny Nz");
  EXPECT_EQ(textColumn(exported, 6), out.vertex_labels);
  const std::string script = folder / "read.py", read = folder / "open3d.txt";
  writeBytes(script, "import sys, open3d\n"
                     "mesh = open3d.io.read_triangle_mesh(sys.argv[1])\n"
                     "assert mesh.has_vertex_colors() and len(mesh.triangles) == int(sys.argv[2])\n"
                     "for value in open3d.t.io.read_point_cloud(sys.argv[1]).point['scalar_label'].numpy().ravel():\n"
                     "    print('%d' % value)\n");
  ASSERT_EQ(run("/usr/bin/python3 " + script + " " + (folder / "out.ply") + " " + std::to_string(out.faces.size()) +
                " >" + read + " 2>" + (folder / "py.txt")),
            0)
      << "Open3D (Debian package python3-open3d) failed or is missing: " << readBytes(folder / "py.txt");
  EXPECT_EQ(lastColumn(read), out.vertex_labels);

  // Each part's own faces of the scan beside its solid: the faces labelled k, no other.
  const std::uint32_t parts = *std::max_element(out.face_labels.begin(), out.face_labels.end());
  ASSERT_GE(parts, 1u);
  for (std::uint32_t k = 1; k <= parts; ++k)
  {
    char name[32];
    std::snprintf(name, sizeof(name), "part_%03u_scan.ply", k);
    LabelledMeshFile part;
    ASSERT_TRUE(readLabelledMeshFile(folder / ("parts/" + std::string(name)), part)) << name;
    EXPECT_EQ(part.faces.size(), std::size_t(std::count(out.face_labels.begin(), out.face_labels.end(), k)));
    EXPECT_TRUE(std::all_of(part.face_labels.begin(), part.face_labels.end(), [k](std::uint32_t l) { return l == k; }));
  }
}

TEST(ToolOutput, TheInputsOwnFieldsAreKeptBesideTheLabel)
{
  // A small arm with colours (a packed uint32 rgb, as some writers give it), normals, an intensity
  // and an old label: every field comes back in the PCD and PLY outputs, value for value, with the
  // label replaced by the same labels as for the bare x y z.
  const TempFolder folder;
  const std::string arm = smallArmFile(folder);
  pcl::PointCloud<pcl::PointXYZL> xyz;
  pcl_decoration::InputCloudInfo info;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(arm, xyz, info)) << info.error;
  std::string text = "VERSION 0.7\nFIELDS x y z rgb normal_x normal_y normal_z intensity label\n"
                     "SIZE 4 4 4 4 4 4 4 4 4\nTYPE F F F U F F F F U\nCOUNT 1 1 1 1 1 1 1 1 1\nWIDTH " +
                     std::to_string(xyz.size()) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
                     std::to_string(xyz.size()) + "\nDATA ascii\n";
  char line[256];
  for (std::size_t k = 0; k < xyz.size(); ++k)
  {
    const std::uint32_t rgb = std::uint32_t(k % 251) << 16 | std::uint32_t(k % 13) << 8 | 200u;
    std::snprintf(line, sizeof(line), "%.9g %.9g %.9g %u %.9g %.9g %.9g %.9g 7\n", xyz[k].x, xyz[k].y, xyz[k].z, rgb,
                  0.25 + k % 3, -0.5, 1., 0.125 * double(k), 7u);
    text += line;
  }
  writeBytes(folder / "rich.pcd", text);
  ASSERT_EQ(segmentTool(arm + " " + (folder / "bare.pcd"), folder), 0) << readBytes(folder / "err.txt");
  ASSERT_EQ(segmentTool((folder / "rich.pcd") + " " + (folder / "rich_out.pcd"), folder), 0)
      << readBytes(folder / "err.txt");
  ASSERT_EQ(segmentTool((folder / "rich.pcd") + " " + (folder / "rich_out.ply"), folder), 0)
      << readBytes(folder / "err.txt");
  pcl::PointCloud<pcl::PointXYZL> bare;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "bare.pcd", bare, info)) << info.error;

  pcl::PointCloud<pcl::PointXYZRGBNormal> input, pcd, ply;
  pcl::PointCloud<pcl::PointXYZI> input_i, pcd_i, ply_i;
  pcl::PointCloud<pcl::PointXYZL> pcd_l;
  ASSERT_EQ(pcl::io::loadPCDFile(folder / "rich.pcd", input), 0);
  ASSERT_EQ(pcl::io::loadPCDFile(folder / "rich.pcd", input_i), 0);
  ASSERT_EQ(pcl::io::loadPCDFile(folder / "rich_out.pcd", pcd), 0);
  ASSERT_EQ(pcl::io::loadPCDFile(folder / "rich_out.pcd", pcd_i), 0);
  ASSERT_EQ(pcl::io::loadPCDFile(folder / "rich_out.pcd", pcd_l), 0);
  ASSERT_EQ(pcl::io::loadPLYFile(folder / "rich_out.ply", ply), 0);
  ASSERT_EQ(pcl::io::loadPLYFile(folder / "rich_out.ply", ply_i), 0);
  pcl::PointCloud<pcl::PointXYZL> ply_l;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "rich_out.ply", ply_l, info)) << info.error;
  ASSERT_EQ(pcd.size(), input.size());
  ASSERT_EQ(ply.size(), input.size());
  ASSERT_EQ(bare.size(), input.size());
  for (std::size_t k = 0; k < input.size(); ++k)
  {
    for (const auto* out : {&pcd, &ply})
    {
      ASSERT_EQ((*out)[k].getVector3fMap(), input[k].getVector3fMap()) << k;
      ASSERT_EQ((*out)[k].rgb, input[k].rgb) << k;
      ASSERT_EQ((*out)[k].getNormalVector3fMap(), input[k].getNormalVector3fMap()) << k;
    }
    ASSERT_EQ(pcd_i[k].intensity, input_i[k].intensity) << k;
    ASSERT_EQ(ply_i[k].intensity, input_i[k].intensity) << k;
    ASSERT_EQ(pcd_l[k].label, bare[k].label) << k;
    ASSERT_EQ(ply_l[k].label, bare[k].label) << k;
  }

  // A text OUTPUT has them as columns (the colour as red green blue in 0-255), the label last.
  ASSERT_EQ(segmentTool((folder / "rich.pcd") + " " + (folder / "rich_out.txt"), folder), 0)
      << readBytes(folder / "err.txt");
  const std::string text_out = readBytes(folder / "rich_out.txt");
  EXPECT_EQ(text_out.substr(0, text_out.find('\n')),
            "# x y z red green blue normal_x normal_y normal_z intensity label");
  std::istringstream lines(text_out.substr(text_out.find('\n') + 1));
  for (std::size_t k = 0; k < input.size(); ++k)
  {
    std::string row;
    ASSERT_TRUE(std::getline(lines, row)) << k;
    std::istringstream words(row);
    std::vector<double> v;
    for (double value; words >> value;)
      v.push_back(value);
    ASSERT_EQ(v.size(), 11u) << row;
    ASSERT_EQ(Eigen::Vector3f(float(v[0]), float(v[1]), float(v[2])), input[k].getVector3fMap()) << row;
    ASSERT_EQ(Eigen::Vector3d(v[3], v[4], v[5]), Eigen::Vector3d(input[k].r, input[k].g, input[k].b)) << row;
    ASSERT_EQ(Eigen::Vector3f(float(v[6]), float(v[7]), float(v[8])), input[k].getNormalVector3fMap()) << row;
    ASSERT_EQ(float(v[9]), input_i[k].intensity) << row;
    ASSERT_EQ(v[10], double(bare[k].label)) << row;
  }
  // Read back as a text INPUT, the columns come out again byte for byte (x y z the same floats,
  // so the same labels), and a PCD OUTPUT of it keeps them as fields.
  ASSERT_EQ(segmentTool((folder / "rich_out.txt") + " " + (folder / "again.txt"), folder), 0)
      << readBytes(folder / "err.txt");
  EXPECT_EQ(readBytes(folder / "again.txt"), text_out);
  ASSERT_EQ(segmentTool((folder / "rich_out.txt") + " " + (folder / "from_text.pcd"), folder), 0)
      << readBytes(folder / "err.txt");
  pcl::PointCloud<pcl::PointXYZL> from_text;
  ASSERT_TRUE(pcl_decoration::loadInputCloud(folder / "from_text.pcd", from_text, info)) << info.error;
  ASSERT_TRUE(info.fields);
  const int intensity = pcl::getFieldIndex(*info.fields, "intensity");
  ASSERT_GE(intensity, 0);
  ASSERT_EQ(info.fields->fields[intensity].datatype, pcl::PCLPointField::FLOAT64);
  ASSERT_EQ(from_text.size(), input.size());
  for (std::size_t k = 0; k < input.size(); ++k)
  {
    double value = 0.;
    std::memcpy(&value, info.fields->data.data() + k * info.fields->point_step + info.fields->fields[intensity].offset,
                8);
    ASSERT_EQ(value, input_i[k].intensity) << k;
    ASSERT_EQ(from_text[k].label, bare[k].label) << k;
  }

  // CloudCompare sees the colours, the normals, the intensity and the label.
  const std::string display = std::getenv("DISPLAY") ? "" : "xvfb-run -a ";
  const std::string exported = folder / "rich.asc";
  ASSERT_EQ(run(display + "CloudCompare -SILENT -AUTO_SAVE OFF -O " + (folder / "rich_out.ply") +
                " -C_EXPORT_FMT ASC -ADD_HEADER -SAVE_CLOUDS FILE " + exported + " >" + (folder / "cc.txt") + " 2>&1"),
            0)
      << "CloudCompare (Debian package cloudcompare) failed or is missing: " << readBytes(folder / "cc.txt");
  EXPECT_EQ(readBytes(exported).substr(0, readBytes(exported).find('\n')), "//X Y Z R G B intensity label Nx Ny Nz");
}

TEST(ToolOutput, ProgressOnStderrWhenAskedOrOnATerminal)
{
  // --progress: every stage's name on stderr as it starts, in the pipeline's order, and the same
  // output file; stderr not a terminal (as here): nothing; on a terminal (script(1) gives one):
  // the stages unless -q.
  const TempFolder folder;
  const std::string arm = smallArmFile(folder);
  ASSERT_EQ(segmentTool(arm + " " + (folder / "quiet.pcd"), folder), 0) << readBytes(folder / "err.txt");
  EXPECT_EQ(readBytes(folder / "err.txt"), "");
  ASSERT_EQ(segmentTool(arm + " " + (folder / "shown.pcd") + " --progress", folder), 0);
  const std::string shown = readBytes(folder / "err.txt");
  EXPECT_EQ(readBytes(folder / "shown.pcd"), readBytes(folder / "quiet.pcd"));
  std::size_t at = 0;
  for (const std::string stage :
       {"] medial axis\n", "] rings and strips\n", "] differentiation graphs\n", "] template\n", "] base surface\n",
        "] height refinement\n", "] parts\n", "] writing "})
  {
    const std::size_t found = shown.find(stage, at);
    ASSERT_NE(found, std::string::npos) << stage << " in\n" << shown;
    at = found;
  }
  ASSERT_EQ(segmentTool(arm + " " + (folder / "q.pcd") + " --progress -q", folder), 0);
  EXPECT_EQ(readBytes(folder / "err.txt"), "");

  const auto onTerminal = [&](const std::string& options) {
    const std::string typescript = folder / "typescript.txt";
    EXPECT_EQ(run("script -qec \"" + toolPath("segment") + " " + arm + " " + (folder / "t.pcd") + options + "\" " +
                  typescript + " >/dev/null 2>&1"),
              0);
    return readBytes(typescript);
  };
  EXPECT_NE(onTerminal("").find("] height refinement"), std::string::npos);
  EXPECT_EQ(onTerminal(" -q").find("] height refinement"), std::string::npos);
}

TEST(ToolOutput, AFolderOfScansThroughGnuParallel)
{
  // The README's recipe for a folder of scans: GNU parallel runs one tool per file; a bad file
  // fails alone (parallel's exit status counts the failed jobs), the others are written.
  const TempFolder folder;
  const std::string arm = smallArmFile(folder);
  fs::create_directories(folder / "scans");
  fs::create_directories(folder / "out");
  fs::copy_file(arm, folder / "scans/a.pcd");
  fs::copy_file(arm, folder / "scans/b.pcd");
  writeBytes(folder / "scans/broken.pcd", "not a cloud\n");
  const int status = run("cd " + (folder / "") + " && parallel -j 2 " + toolPath("segment") +
                         " {} out/{/.}.ply ::: scans/*.pcd >" + (folder / "parallel.txt") + " 2>&1");
  EXPECT_EQ(status, 1) << "GNU parallel (Debian package parallel): " << readBytes(folder / "parallel.txt");
  std::set<std::string> written;
  for (const auto& entry : fs::directory_iterator(fs::path(folder / "out")))
    written.insert(entry.path().filename().string());
  EXPECT_EQ(written, (std::set<std::string>{"a.ply", "b.ply"}));
  EXPECT_EQ(readBytes(folder / "out/a.ply"), readBytes(folder / "out/b.ply"));
  EXPECT_NE(readBytes(folder / "parallel.txt").find("broken.pcd"), std::string::npos);
}
