/**
 * \file make_seed_corpus.cpp
 * \brief Writes the seed corpus of segment_fuzzer into a folder: small synthetic limbs from the
 *        generator (pcl_decoration::SyntheticLimb, fixed seeds) in every encoding the loader reads
 *        (PCD ascii, binary and binary_compressed; PLY ascii and binary), an organized PCD with NaN
 *        holes, and a small PLY triangle mesh of a tube with a raised band and a few degenerate
 *        faces. Nothing is committed: scripts/fuzz.sh runs this at fuzzing time.
 *
 *   make_seed_corpus OUT_FOLDER
 */

#include <pcl_decoration/synthetic_limb.h>

#include <pcl/PolygonMesh.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>

namespace
{
pcl::PointCloud<pcl::PointXYZL>
limb(const std::string& preset, std::size_t points, std::uint32_t seed)
{
  auto p = pcl_decoration::SyntheticLimbParameters::preset(preset);
  p.point_count = points;
  p.seed = seed;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  pcl_decoration::SyntheticLimb(p).generate(cloud);
  return cloud;
}

/** A tube of radius 4 and length 30 with a raised band, as rings x sectors quads split in two
 *  triangles, plus three degenerate faces (repeated vertices, a zero-area sliver). */
pcl::PolygonMesh
tubeMesh(int rings, int sectors)
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sectors; ++j)
    {
      const double z = 30. * i / (rings - 1), phi = 2. * M_PI * j / sectors;
      const double r = 4. + (std::abs(z - 15.) < 2. ? 0.6 : 0.);
      vertices.push_back(pcl::PointXYZ(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)));
    }
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2(vertices, mesh.cloud);
  const auto at = [sectors](int i, int j) { return static_cast<pcl::index_t>(i * sectors + (j % sectors)); };
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < sectors; ++j)
    {
      pcl::Vertices a, b;
      a.vertices = {at(i, j), at(i + 1, j), at(i + 1, j + 1)};
      b.vertices = {at(i, j), at(i + 1, j + 1), at(i, j + 1)};
      mesh.polygons.push_back(a);
      mesh.polygons.push_back(b);
    }
  for (const auto& f : {std::vector<pcl::index_t>{0, 0, 1}, {2, 2, 2}, {0, 1, 2}})
  {
    pcl::Vertices v;
    v.vertices = f;
    mesh.polygons.push_back(v);
  }
  return mesh;
}
/** \brief \a mesh as OBJ text ("v", then "f" lines, 1-based), or 0 on success as PCL's savers. */
int
saveObj(const std::string& path, const pcl::PolygonMesh& mesh)
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  pcl::fromPCLPointCloud2(mesh.cloud, vertices);
  std::ofstream out(path);
  out.precision(9);
  for (const auto& v : vertices)
    out << "v " << v.x << " " << v.y << " " << v.z << "\n";
  for (const pcl::Vertices& f : mesh.polygons)
  {
    out << "f";
    for (const pcl::index_t v : f.vertices)
      out << " " << v + 1;
    out << "\n";
  }
  return out ? 0 : 1;
}

/** \brief \a mesh's triangles as STL: binary (header "binary stl", so that the fuzzer names it
 *  .stl) or ASCII ("solid"); 0 on success. */
int
saveStl(const std::string& path, const pcl::PolygonMesh& mesh, bool binary)
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  pcl::fromPCLPointCloud2(mesh.cloud, vertices);
  std::ofstream out(path, std::ios::binary);
  std::string header = "binary stl";
  header.resize(80, ' ');
  const std::uint32_t count = static_cast<std::uint32_t>(mesh.polygons.size());
  if (binary)
  {
    out << header;
    out.write(reinterpret_cast<const char*>(&count), 4);
  }
  else
    out << "solid seed\n";
  for (const pcl::Vertices& f : mesh.polygons)
  {
    const float normal[3] = {0.f, 0.f, 0.f};
    if (binary)
      out.write(reinterpret_cast<const char*>(normal), 12);
    else
      out << "facet normal 0 0 0\nouter loop\n";
    for (std::size_t c = 0; c < 3; ++c)
    {
      const pcl::PointXYZ& v = vertices[f.vertices[std::min(c, f.vertices.size() - 1)]];
      if (binary)
        out.write(reinterpret_cast<const char*>(v.data), 12);
      else
        out << "vertex " << v.x << " " << v.y << " " << v.z << "\n";
    }
    if (binary)
      out.write("\0\0", 2);
    else
      out << "endloop\nendfacet\n";
  }
  if (!binary)
    out << "endsolid seed\n";
  return out ? 0 : 1;
}
}  // namespace

int
main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: make_seed_corpus OUT_FOLDER\n";
    return 2;
  }
  const std::filesystem::path folder(argv[1]);
  std::filesystem::create_directories(folder);
  const auto path = [&folder](const std::string& name) { return (folder / name).string(); };
  int failures = 0;
  const auto ok = [&failures](int result) { failures += result != 0; };

  const pcl::PointCloud<pcl::PointXYZL> arm = limb("arm", 1500, 1), plain = limb("plain", 1000, 2),
                                        beads = limb("beads", 1500, 3);
  ok(pcl::io::savePCDFileASCII(path("arm_ascii.pcd"), arm));
  ok(pcl::io::savePCDFileBinary(path("arm_binary.pcd"), arm));
  ok(pcl::io::savePCDFileBinaryCompressed(path("arm_compressed.pcd"), arm));
  ok(pcl::io::savePCDFileBinary(path("plain_binary.pcd"), plain));
  ok(pcl::io::savePLYFileASCII(path("beads_ascii.ply"), beads));
  ok(pcl::io::savePLYFileBinary(path("plain_binary.ply"), plain));
  {
    pcl::PointCloud<pcl::PointXYZ> organized;
    pcl::copyPointCloud(arm, organized);
    organized.resize(1500);
    for (std::size_t k = 0; k < organized.size(); k += 9)
      organized[k].x = organized[k].y = organized[k].z = std::numeric_limits<float>::quiet_NaN();
    organized.width = 50;
    organized.height = 30;
    organized.is_dense = false;
    ok(pcl::io::savePCDFileASCII(path("organized_nan_ascii.pcd"), organized));
  }
  ok(pcl::io::savePLYFile(path("tube_mesh_ascii.ply"), tubeMesh(24, 16)));
  ok(pcl::io::savePLYFileBinary(path("tube_mesh_binary.ply"), tubeMesh(12, 10)));
  ok(saveObj(path("tube_mesh.obj"), tubeMesh(12, 10)));
  ok(saveStl(path("tube_mesh_binary.stl"), tubeMesh(12, 10), true));
  ok(saveStl(path("tube_mesh_ascii.stl"), tubeMesh(10, 8), false));
  if (failures > 0)
  {
    std::cerr << "make_seed_corpus: " << failures << " files could not be written to " << folder << "\n";
    return 1;
  }
  std::cout << "make_seed_corpus: 12 seed files in " << folder << "\n";
  return 0;
}
