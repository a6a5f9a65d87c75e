/**
 * \file robustness_support.h
 * \brief What test_robustness.cpp, test_robustness_tools.cpp and test_invariants.cpp share: the
 *        bad and awkward clouds of issue 9 (empty, one point, NaN, Inf, duplicates, a plane, a
 *        sphere, two tubes, far from the origin, tiny and huge scales, ...), a straight stand-in
 *        axis for clouds with none, and the partition checks that every index lands exactly once.
 *
 * \code
 *   for (const auto& c : pcl_decoration_test::awkwardClouds ())
 *     run (c.name, c.cloud);                          // every class, every case
 *   pcl_decoration_test::expectPartition (decoration, background, all_indices, "plane");
 * \endcode
 */

#pragma once

#include "test_support.h"

#include <pcl_decoration/parameter_table.h>
#include <pcl_decoration/point_types.h>
#include <pcl_decoration/synthetic_limb.h>

#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/PointIndices.h>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace pcl_decoration_test
{
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using AxisCloud = pcl::PointCloud<pcl_decoration::AxisPoint>;

/** A named input cloud; \a limb_like: a decorated limb a sensible run must segment without error. */
struct AwkwardCloud
{
  std::string name;
  Cloud::Ptr cloud;
  bool limb_like = false;
  bool hopeless = false;  ///< fewer than ten distinct finite points: every stage must refuse it
};

/** The fields of the parameter struct \a P of one \a kind, from the library's table
 *  (pcl_decoration::parameterTable): the parameter sweeps try every field the stage checks. */
template <typename P>
std::vector<const pcl_decoration::ParameterField<P>*>
fieldsOf(typename pcl_decoration::ParameterField<P>::Kind kind)
{
  std::vector<const pcl_decoration::ParameterField<P>*> fields;
  for (const auto& field : pcl_decoration::parameterTable<P>())
    if (field.kind == kind)
      fields.push_back(&field);
  return fields;
}

/** The options of \a P's table that take a value, as "<prefix><option>": what a tool that
 *  registers the table must accept or refuse cleanly. */
template <typename P>
std::vector<std::string>
valueOptions(const std::string& prefix)
{
  std::vector<std::string> options;
  for (const auto& field : pcl_decoration::parameterTable<P>())
    if (!field.option.empty() && field.kind != pcl_decoration::ParameterField<P>::Kind::Switch)
      options.push_back(prefix + field.option);
  return options;
}

/** A small decorated arm (the "arm" preset at \a points points, seed 3), labelled. */
inline pcl::PointCloud<pcl::PointXYZL>
smallArm(std::size_t points = 12000, std::uint32_t seed = 3)
{
  auto p = pcl_decoration::SyntheticLimbParameters::preset("arm");
  p.point_count = points;
  p.seed = seed;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  pcl_decoration::SyntheticLimb(p).generate(cloud);
  return cloud;
}

inline Cloud::Ptr
xyz(const pcl::PointCloud<pcl::PointXYZL>& labelled)
{
  Cloud::Ptr cloud(new Cloud);
  pcl::copyPointCloud(labelled, *cloud);
  return cloud;
}

/** \a cloud moved by \a motion (applied in double precision, stored as float). */
inline Cloud::Ptr
transformed(const Cloud& cloud, const Eigen::Affine3d& motion)
{
  Cloud::Ptr out(new Cloud(cloud));
  for (auto& p : *out)
  {
    const Eigen::Vector3d q = motion * p.getVector3fMap().cast<double>();
    p.x = static_cast<float>(q.x());
    p.y = static_cast<float>(q.y());
    p.z = static_cast<float>(q.z());
  }
  return out;
}

/** Points on the cylinder of radius \a r around the segment from \a a to \a b (noise \a noise). */
inline void
addTube(Cloud& cloud, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, std::size_t n, std::mt19937& rng,
        double noise = 0.)
{
  std::uniform_real_distribution<double> unit(0., 1.);
  std::normal_distribution<double> gauss(0., 1.);
  const Eigen::Vector3d t = (b - a).normalized();
  const Eigen::Vector3d u = t.unitOrthogonal(), v = t.cross(u);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double s = unit(rng), phi = 2. * M_PI * unit(rng), rr = r + noise * gauss(rng);
    const Eigen::Vector3d p = a + s * (b - a) + rr * (std::cos(phi) * u + std::sin(phi) * v);
    cloud.push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
  }
}

/** Every awkward input of issue 9 as a point cloud (the file cases are in the file tests). */
inline std::vector<AwkwardCloud>
awkwardClouds()
{
  std::vector<AwkwardCloud> cases;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(-1., 1.);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const auto add = [&cases](const std::string& name, const Cloud::Ptr& cloud, bool limb_like = false,
                            bool hopeless = false) {
    cloud->width = static_cast<std::uint32_t>(cloud->size());
    cloud->height = 1;
    cloud->is_dense = std::all_of(cloud->begin(), cloud->end(), [](const pcl::PointXYZ& p) {
      return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    });
    cases.push_back({name, cloud, limb_like, hopeless});
  };
  // Under the sanitizers (sanitized()) the arm and the shapes of thousands of points are a third
  // as big: each cloud goes through every stage and the tools, a whole instrumented run each, and
  // a third of the points take the same code (the arm's 2666 still give an axis, profiles, a base
  // surface and parts). The Release run keeps the full sizes.
  const std::size_t shrink = sanitized() ? 3 : 1;
  const Cloud::Ptr arm = xyz(smallArm(8000 / shrink));

  add("empty", Cloud::Ptr(new Cloud), false, true);
  {
    Cloud::Ptr c(new Cloud);
    c->push_back(pcl::PointXYZ(1.f, 2.f, 3.f));
    add("one_point", c, false, true);
  }
  {
    Cloud::Ptr c(new Cloud);
    c->push_back(pcl::PointXYZ(0.f, 0.f, 0.f));
    c->push_back(pcl::PointXYZ(1.f, 0.f, 0.f));
    c->push_back(pcl::PointXYZ(0.f, 1.f, 0.f));
    add("three_points", c, false, true);
  }
  {
    Cloud::Ptr c(new Cloud);
    c->resize(500, pcl::PointXYZ(nan, nan, nan));
    add("all_nan", c, false, true);
  }
  {
    Cloud::Ptr c(new Cloud);
    for (int k = 0; k < 500; ++k)
      c->push_back(k % 2 ? pcl::PointXYZ(inf, 0.f, 0.f) : pcl::PointXYZ(0.f, -inf, nan));
    add("all_inf", c, false, true);
  }
  {
    Cloud::Ptr c(new Cloud(*arm));
    for (std::size_t k = 0; k < c->size(); k += 7)
      (*c)[k].x = (k % 2) ? nan : inf;
    add("mixed_nan", c, true);
  }
  {
    Cloud::Ptr c(new Cloud);
    c->resize(3000, pcl::PointXYZ(1.f, 1.f, 1.f));
    add("one_point_repeated", c, false, true);
  }
  {
    Cloud::Ptr c(new Cloud(*arm));
    c->insert(c->end(), arm->begin(), arm->end());
    add("every_point_twice", c, true);
  }
  {
    Cloud::Ptr c(new Cloud);
    for (int k = 0; k < 3000; ++k)
      c->push_back(pcl::PointXYZ(0.01f * k, 0.02f * k, -0.005f * k));
    add("collinear", c);
  }
  {
    Cloud::Ptr c(new Cloud);
    for (std::size_t k = 0; k < 6000 / shrink; ++k)
      c->push_back(pcl::PointXYZ(float(10. * unit(rng)), float(3. * unit(rng)), float(1e-3 * unit(rng))));
    add("plane", c);
  }
  {
    Cloud::Ptr c(new Cloud);
    for (std::size_t k = 0; k < 6000 / shrink; ++k)
    {
      Eigen::Vector3d p(unit(rng), unit(rng), unit(rng));
      if (p.norm() < 1e-3)
        continue;
      p = 5. * p.normalized();
      c->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
    }
    add("sphere", c);
  }
  {
    Cloud::Ptr c(new Cloud);
    for (std::size_t k = 0; k < 6000 / shrink; ++k)
    {
      Eigen::Vector3d p(unit(rng), unit(rng), unit(rng));
      const int axis = static_cast<int>(k % 3);
      p[axis] = (k / 3) % 2 ? 1. : -1.;
      p *= 4.;
      c->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
    }
    add("cube", c);
  }
  {
    Cloud::Ptr c(new Cloud);
    addTube(*c, {0., 0., 0.}, {0., 0., 30.}, 3., 6000 / shrink, rng, 0.03);
    addTube(*c, {40., 0., 0.}, {40., 0., 30.}, 3., 6000 / shrink, rng, 0.03);
    add("two_disjoint_tubes", c);
  }
  add("far_from_origin", transformed(*arm, Eigen::Affine3d(Eigen::Translation3d(1e6, -1e6, 1e6))), true);
  {
    // Found by the fuzzer: a fifth of the points at coordinates up to 1e30 (squared distances
    // overflow a float).
    Cloud::Ptr c(new Cloud(*arm));
    std::uniform_real_distribution<double> exponent(-30., 30.);
    for (std::size_t k = 0; k < c->size(); k += 5)
      (*c)[k].y = float((k % 2 ? 1. : -1.) * std::pow(10., exponent(rng)));
    add("coordinates_up_to_1e30", c);
  }
  add("scale_1e-3", transformed(*arm, Eigen::Affine3d(Eigen::Scaling(1e-3))), true);
  add("scale_1e4", transformed(*arm, Eigen::Affine3d(Eigen::Scaling(1e4))), true);
  {
    // An organized cloud (a range image of the arm: 100 x 80, under the sanitizers 33 x 80) with
    // holes, as with keepOrganized.
    const std::uint32_t width = static_cast<std::uint32_t>(100 / shrink), height = 80;
    Cloud::Ptr c(new Cloud(*arm));
    c->resize(std::size_t(width) * height);
    for (std::size_t k = 0; k < c->size(); k += 11)
      (*c)[k] = pcl::PointXYZ(nan, nan, nan);
    cases.push_back({"organized_with_nan", c, true, false});
    c->width = width;
    c->height = height;
    c->is_dense = false;
  }
  {
    // The overflow the fuzzer found: a line with a hair of thickness, its radius 1e-12 of its
    // length, asked the axis' centring for 1e13 slabs (more than an int counts). Its own seed: the
    // clouds above keep theirs.
    std::mt19937 hair_rng(10);
    Cloud::Ptr c(new Cloud);
    for (int k = 0; k < 3000; ++k)
      c->push_back(
          pcl::PointXYZ(float(10. * unit(hair_rng)), float(1e-12 * unit(hair_rng)), float(1e-12 * unit(hair_rng))));
    add("hair_thin_line", c);
  }
  return cases;
}

/** A straight axis of \a samples samples along the principal direction of the finite points of
 *  \a cloud (or along z at the origin when it has none), frames orthonormal, radius unknown (NaN):
 *  the axis a caller may give a stage when the estimation refused the cloud. */
inline AxisCloud::Ptr
straightAxis(const Cloud& cloud, int samples = 21)
{
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const auto& p : cloud)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
    {
      mean += p.getVector3fMap().cast<double>();
      ++n;
    }
  Eigen::Vector3d dir = Eigen::Vector3d::UnitZ();
  double lo = -1., hi = 1.;
  if (n > 0)
  {
    mean /= double(n);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : cloud)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      {
        const Eigen::Vector3d d = p.getVector3fMap().cast<double>() - mean;
        cov += d * d.transpose();
      }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    if (eig.eigenvalues()(2) > 0.)
      dir = eig.eigenvectors().col(2);
    lo = std::numeric_limits<double>::max();
    hi = -lo;
    for (const auto& p : cloud)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      {
        const double s = (p.getVector3fMap().cast<double>() - mean).dot(dir);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
    if (!(hi > lo))
    {
      lo -= 1.;
      hi += 1.;
    }
  }
  const Eigen::Vector3d normal = dir.unitOrthogonal(), binormal = normal.cross(dir);
  AxisCloud::Ptr axis(new AxisCloud);
  for (int i = 0; i < samples; ++i)
  {
    const double s = lo + (hi - lo) * i / (samples - 1);
    const Eigen::Vector3d c = mean + s * dir;
    pcl_decoration::AxisPoint a;
    a.x = float(c.x());
    a.y = float(c.y());
    a.z = float(c.z());
    for (int k = 0; k < 3; ++k)
    {
      a.tangent[k] = float(dir[k]);
      a.normal[k] = float(normal[k]);
      a.binormal[k] = float(binormal[k]);
    }
    a.radius = std::numeric_limits<float>::quiet_NaN();
    a.arc_length = float(s - lo);
    axis->push_back(a);
  }
  return axis;
}

/** The indices 0..n-1. */
inline pcl::Indices
allIndices(std::size_t n)
{
  pcl::Indices indices(n);
  for (std::size_t k = 0; k < n; ++k)
    indices[k] = static_cast<pcl::index_t>(k);
  return indices;
}

/** \a a and \a b are disjoint, hold no index twice, and together are exactly \a all. */
inline void
expectPartition(const pcl::Indices& a, const pcl::Indices& b, const pcl::Indices& all, const std::string& what)
{
  pcl::Indices both(a);
  both.insert(both.end(), b.begin(), b.end());
  std::sort(both.begin(), both.end());
  pcl::Indices expected(all);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(std::adjacent_find(both.begin(), both.end()), both.end()) << what << ": an index twice";
  EXPECT_EQ(both, expected) << what << ": decoration + background is not the input";
}

/** Parts of a pipeline: disjoint, each index once, each a valid index of a finite point. */
inline void
expectValidParts(const std::vector<pcl::PointIndices>& parts, const Cloud& cloud, const std::string& what)
{
  std::vector<int> seen(cloud.size(), 0);
  for (const auto& part : parts)
  {
    EXPECT_FALSE(part.indices.empty()) << what;
    for (const auto i : part.indices)
    {
      ASSERT_GE(i, 0) << what;
      ASSERT_LT(static_cast<std::size_t>(i), cloud.size()) << what;
      ++seen[i];
      const auto& p = cloud[i];
      EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << what << ": part point " << i;
    }
  }
  EXPECT_EQ(std::count_if(seen.begin(), seen.end(), [](int s) { return s > 1; }), 0)
      << what << ": a point in two parts";
}
inline void
writeText(const std::string& path, const std::string& text)
{
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string
readText(const std::string& path)
{
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

/** Every bad file of issue 9 in \a folder, by name; all must be refused by loadInputCloud. */
inline std::vector<std::string>
writeBadFiles(const TempFolder& folder)
{
  std::vector<std::string> files;
  const auto add = [&](const std::string& name, const std::string& text) {
    writeText(folder / name, text);
    files.push_back(folder / name);
  };
  const pcl::PointCloud<pcl::PointXYZL> arm = smallArm(3000);
  pcl::io::savePCDFileASCII(folder / "good_ascii.pcd", arm);
  pcl::io::savePCDFileBinary(folder / "good_binary.pcd", arm);
  pcl::io::savePCDFileBinaryCompressed(folder / "good_compressed.pcd", arm);
  pcl::io::savePLYFileASCII(folder / "good_ascii.ply", arm);
  pcl::io::savePLYFileBinary(folder / "good_binary.ply", arm);
  const std::string ascii = readText(folder / "good_ascii.pcd"), binary = readText(folder / "good_binary.pcd"),
                    compressed = readText(folder / "good_compressed.pcd"),
                    ply_ascii = readText(folder / "good_ascii.ply"), ply_binary = readText(folder / "good_binary.ply");

  files.push_back(folder / "missing.pcd");
  files.push_back(folder / "missing.ply");
  add("empty.pcd", "");
  add("empty.ply", "");
  add("blank.pcd", "\n\n  \n");
  add("garbage.pcd", std::string("\x7f"
                                 "ELF\x02\x01\x01\0\0\0garbage\xff\xfe",
                                 20) +
                         std::string(4000, '\xaa'));
  add("garbage.ply", "ply\nthis is not a header\n");
  add("text.pcd", "hello world\n1 2 3\n");
  add("header_only.pcd", ascii.substr(0, ascii.find("DATA ascii\n") + 11));
  add("truncated_ascii.pcd", ascii.substr(0, ascii.size() / 2));
  add("truncated_ascii_midline.pcd", ascii.substr(0, ascii.size() - 7));
  add("truncated_binary.pcd", binary.substr(0, binary.size() - 100));
  add("truncated_compressed.pcd", compressed.substr(0, compressed.size() / 2));
  {
    std::string corrupt = compressed;  // the compressed sizes say more than there is
    const std::size_t body = corrupt.find("DATA binary_compressed\n") + 23;
    for (std::size_t k = body; k < body + 8 && k < corrupt.size(); ++k)
      corrupt[k] = '\x7f';
    add("corrupt_compressed.pcd", corrupt);
  }
  {
    std::string scrambled = compressed;  // the LZF stream itself is garbage
    const std::size_t body = compressed.find("DATA binary_compressed\n") + 23 + 8;
    for (std::size_t k = body; k < scrambled.size(); ++k)
      scrambled[k] = static_cast<char>((k * 131) & 0xff);
    add("scrambled_compressed.pcd", scrambled);
  }
  add("huge_header.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000000\n"
                         "HEIGHT 1000000000\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1000000000000000000\nDATA binary\n");
  add("overflow_header.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4294967296\n"
                             "HEIGHT 4294967296\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA binary\n" +
                                 std::string(64, '\0'));
  add("bad_size.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 3 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                      "POINTS 2\nDATA ascii\n1 2 3\n4 5 6\n");
  add("huge_count.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 4000000000\nWIDTH 1\n"
                        "HEIGHT 1\nPOINTS 1\nDATA binary\n" +
                            std::string(64, '\0'));
  add("no_xyz.pcd", "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                    "POINTS 2\nDATA ascii\n1 2 3\n4 5 6\n");
  add("zero_points.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
                         "POINTS 0\nDATA ascii\n");
  add("words_for_numbers.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                               "POINTS 2\nDATA ascii\none two three\nfour five six\n");
  add("unknown_data.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
                          "POINTS 1\nDATA zip\n1 2 3\n");
  add("no_vertices.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                         "property float z\nend_header\n");
  add("no_vertex_element.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                               "end_header\n3 0 1 2\n");
  add("no_format.ply",
      "ply\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n");
  add("no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                           "property float z\n1 2 3\n");
  add("truncated_ascii.ply", ply_ascii.substr(0, ply_ascii.size() / 2));
  add("truncated_binary.ply", ply_binary.substr(0, ply_binary.size() - 50));
  add("huge_vertex_count.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 99999999999\nproperty float x\n"
                               "property float y\nproperty float z\nend_header\n" +
                                   std::string(120, '\0'));
  add("words_for_numbers.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                               "property float z\nend_header\na b c\nd e f\ng h i\n");
  const std::string mesh_header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 3\nproperty list uchar int vertex_indices\nend_header\n";
  add("degenerate_faces.ply", mesh_header + "0 0 0\n1 1 1\n2 2 2\n0 0 0\n3 0 1 2\n3 0 0 3\n3 1 1 1\n");
  add("out_of_range_faces.ply", mesh_header + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 7\n3 -1 2 3\n3 0 1 99999\n");
  add("nan_vertices_mesh.ply", mesh_header + "nan nan nan\n1 0 0\n0 1 0\ninf 0 1\n3 0 1 2\n3 1 2 3\n3 0 2 3\n");
  add("short_faces.ply", mesh_header + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 1\n1 2\n0\n");
  add("huge_face_count.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 4000000000\nproperty list uchar int vertex_indices\n"
                             "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  add("bad_corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
  add("truncated_binary.stl", std::string(80, ' ') + std::string("\x02\0\0\0", 4) + std::string(60, '\0'));
  add("short_facet.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n");
  add("unknown_extension.las", "1 2 3\n4 5 6\n");
  add("words.txt", "x y z\nfoo bar baz\n");              // a text cloud with no point line
  add("short_line.xyz", "1 2 3\n4 5\n");                 // a line of two numbers
  add("comments_only.asc", "# x y z label\n//X Y Z\n");  // no point at all
  std::filesystem::create_directories(folder / "directory.pcd");
  files.push_back(folder / "directory.pcd");
  return files;
}
}  // namespace pcl_decoration_test
