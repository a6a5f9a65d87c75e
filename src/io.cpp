/**
 * \file io.cpp
 * \brief Loading the tools' inputs: PCD / PLY / text point clouds and PLY / OBJ / STL triangle
 *        meshes (sampled by area). Each file is checked first (its header against its size:
 *        file_headers.cpp), then read by PCL, or by the readers in detail/ for text, OBJ and STL.
 */

#include <pcl_decoration/io.h>

#include "detail/cloud_formats.h"
#include "detail/mesh_formats.h"

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

namespace pcl_decoration
{
namespace
{
/** \brief Reads field \a field (first element) of point \a index of \a cloud as a double. */
double
fieldValue(const pcl::PCLPointCloud2& cloud, const pcl::PCLPointField& field, std::size_t index)
{
  const std::size_t row = index / cloud.width, column = index % cloud.width;
  const std::uint8_t* at = cloud.data.data() + row * cloud.row_step + column * cloud.point_step + field.offset;
  auto read = [at](auto value) {
    std::memcpy(&value, at, sizeof(value));
    return static_cast<double>(value);
  };
  switch (field.datatype)
  {
  case pcl::PCLPointField::INT8: return read(std::int8_t());
  case pcl::PCLPointField::UINT8: return read(std::uint8_t());
  case pcl::PCLPointField::INT16: return read(std::int16_t());
  case pcl::PCLPointField::UINT16: return read(std::uint16_t());
  case pcl::PCLPointField::INT32: return read(std::int32_t());
  case pcl::PCLPointField::UINT32: return read(std::uint32_t());
  case pcl::PCLPointField::INT64: return read(std::int64_t());
  case pcl::PCLPointField::UINT64: return read(std::uint64_t());
  case pcl::PCLPointField::FLOAT32: return read(float());
  case pcl::PCLPointField::FLOAT64: return read(double());
  default: return std::numeric_limits<double>::quiet_NaN();
  }
}

/** \brief The field named \a name, or nullptr. */
const pcl::PCLPointField*
findField(const pcl::PCLPointCloud2& cloud, const std::string& name)
{
  const int index = pcl::getFieldIndex(cloud, name);
  return index < 0 ? nullptr : &cloud.fields[index];
}

/** \brief True when the binary blob really holds width x height points with fields inside them. */
bool
consistentBlob(const pcl::PCLPointCloud2& cloud)
{
  const std::uint64_t points = std::uint64_t(cloud.width) * cloud.height;
  if (points == 0 || cloud.point_step == 0 ||
      std::uint64_t(cloud.row_step) < std::uint64_t(cloud.width) * cloud.point_step ||
      cloud.data.size() < std::uint64_t(cloud.row_step) * cloud.height)
    return false;
  return std::all_of(cloud.fields.begin(), cloud.fields.end(), [&cloud](const pcl::PCLPointField& f) {
    return f.offset + pcl::getFieldSize(f.datatype) <= cloud.point_step;
  });
}

/** \brief x y z (and the label when present) of a blob into \a cloud, same points, same order. */
bool
blobToLabelledCloud(const pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointXYZL>& cloud, bool& has_label,
                    std::string& error)
{
  const pcl::PCLPointField* x = findField(blob, "x");
  const pcl::PCLPointField* y = findField(blob, "y");
  const pcl::PCLPointField* z = findField(blob, "z");
  // "label" (PCD, PCL's PLY), else "scalar_label" (the tools' PLY, CloudCompare's scalar field "label").
  const pcl::PCLPointField* label = findField(blob, "label");
  if (!label)
    label = findField(blob, "scalar_label");
  if (!x || !y || !z)
  {
    error = "the file has no x, y and z fields";
    return false;
  }
  if (!consistentBlob(blob))
  {
    error = "the file's point data is inconsistent with its header";
    return false;
  }
  has_label = label != nullptr;
  const std::size_t n = std::size_t(blob.width) * blob.height;
  cloud.resize(n);
  cloud.width = blob.width;
  cloud.height = blob.height;
  cloud.is_dense = true;
  for (std::size_t i = 0; i < n; ++i)
  {
    pcl::PointXYZL& p = cloud[i];
    p.x = static_cast<float>(fieldValue(blob, *x, i));
    p.y = static_cast<float>(fieldValue(blob, *y, i));
    p.z = static_cast<float>(fieldValue(blob, *z, i));
    const double l = label ? fieldValue(blob, *label, i) : 0.;
    p.label = detail::labelOf(l);
    cloud.is_dense = cloud.is_dense && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }
  return true;
}

/** \brief Runs a PCL reader silenced (its warnings about the camera element PCL writes into its
 *  own PLY files, its several lines on a malformed body: the caller reports one line instead).
 *  Catches whatever it throws. */
template <typename Reader>
int
quietRead(Reader read, std::string& error)
{
  const pcl::console::VERBOSITY_LEVEL level = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  int result = -1;
  try
  {
    result = read();
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  catch (...)
  {
    error = "unknown exception";
  }
  pcl::console::setVerbosityLevel(level);
  return result;
}

/** \brief A uniform double in [0, 1) from 53 random bits (the same on every platform). */
double
unitUniform(std::mt19937& generator)
{
  const std::uint64_t high = generator() >> 5, low = generator() >> 6;
  return (static_cast<double>(high) * 67108864.0 + static_cast<double>(low)) / 9007199254740992.0;
}
}  // namespace

bool
extractMeshTriangles(const pcl::PolygonMesh& mesh, MeshTriangles& out)
{
  out = MeshTriangles();
  const pcl::PCLPointField* fx = findField(mesh.cloud, "x");
  const pcl::PCLPointField* fy = findField(mesh.cloud, "y");
  const pcl::PCLPointField* fz = findField(mesh.cloud, "z");
  if (!fx || !fy || !fz || !consistentBlob(mesh.cloud))
  {
    PCL_ERROR("[pcl_decoration::extractMeshTriangles] the mesh has no valid x y z vertices.\n");
    return false;
  }
  const std::size_t vertex_count = std::size_t(mesh.cloud.width) * mesh.cloud.height;
  out.vertices.resize(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i)
    out.vertices[i] =
        Eigen::Vector3d(fieldValue(mesh.cloud, *fx, i), fieldValue(mesh.cloud, *fy, i), fieldValue(mesh.cloud, *fz, i));

  // Triangles (polygons as fans) with their areas; degenerate or invalid ones are left out.
  double total_area = 0.;
  for (const pcl::Vertices& polygon : mesh.polygons)
  {
    const auto& v = polygon.vertices;
    const bool valid = v.size() >= 3 && std::all_of(v.begin(), v.end(), [vertex_count](pcl::index_t index) {
                         return index >= 0 && static_cast<std::size_t>(index) < vertex_count;
                       });
    if (!valid)
      continue;
    for (std::size_t k = 1; k + 1 < v.size(); ++k)
    {
      const Eigen::Vector3d& a = out.vertices[v[0]];
      const double area = 0.5 * (out.vertices[v[k]] - a).cross(out.vertices[v[k + 1]] - a).norm();
      if (!(area > 0.) || !std::isfinite(area))
        continue;
      total_area += area;
      out.triangles.emplace_back(v[0], v[k], v[k + 1]);
      out.cumulative_area.push_back(total_area);
    }
  }
  return true;
}

void
sampleMeshTriangles(const MeshTriangles& mesh, std::size_t count, std::uint32_t seed,
                    std::vector<MeshSurfacePoint>& samples)
{
  samples.resize(count);
  std::mt19937 generator(seed);
  const double total_area = mesh.area();
  for (std::size_t i = 0; i < count; ++i)
  {
    const double r = unitUniform(generator) * total_area;
    const std::size_t t = std::min<std::size_t>(
        std::upper_bound(mesh.cumulative_area.begin(), mesh.cumulative_area.end(), r) - mesh.cumulative_area.begin(),
        mesh.triangles.size() - 1);
    // Uniform on the triangle: sqrt of the first variate for the distance from corner a.
    const double s = std::sqrt(unitUniform(generator)), u = unitUniform(generator);
    samples[i].triangle = t;
    samples[i].weights = Eigen::Vector3d(1. - s, s * (1. - u), s * u);
  }
}

bool
sampleMeshSurface(const pcl::PolygonMesh& mesh, std::size_t count, std::uint32_t seed,
                  pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  cloud.clear();
  MeshTriangles triangles;
  if (!extractMeshTriangles(mesh, triangles))
    return false;
  if (triangles.triangles.empty() || count == 0 || count > std::numeric_limits<std::uint32_t>::max())
  {
    PCL_ERROR("[pcl_decoration::sampleMeshSurface] %s.\n", triangles.triangles.empty()
                                                               ? "the mesh has no usable triangle"
                                                               : "the number of points must be in 1..2^32-1");
    return false;
  }

  std::vector<MeshSurfacePoint> samples;
  try
  {
    cloud.resize(count);
    sampleMeshTriangles(triangles, count, seed, samples);
  }
  catch (const std::exception&)  // bad_alloc, length_error
  {
    PCL_ERROR("[pcl_decoration::sampleMeshSurface] cannot allocate %zu points.\n", count);
    cloud.clear();
    return false;
  }
  for (std::size_t i = 0; i < count; ++i)
    cloud[i].getVector3fMap() = meshSurfacePosition(triangles, samples[i]).cast<float>();
  cloud.width = static_cast<std::uint32_t>(count);
  cloud.height = 1;
  cloud.is_dense = true;
  return true;
}

namespace
{
/** \brief The checks every input file passes first: it exists, is a regular, non-empty, readable file. */
bool
checkInputFile(const std::string& path, std::uint64_t& file_size, std::string& error)
{
  std::error_code ec;
  const std::filesystem::path file(path);
  if (!std::filesystem::exists(file, ec))
    error = "no such file";
  else if (!std::filesystem::is_regular_file(file, ec))
    error = "not a regular file";
  else
  {
    file_size = std::filesystem::file_size(file, ec);
    if (ec)
      error = "cannot read the file size: " + ec.message();
    else if (file_size == 0)
      error = "empty file";
    else if (!std::ifstream(path, std::ios::binary))
      error = "cannot open the file";
  }
  return error.empty();
}

/** \brief A PLY file of \a file_size bytes whose header was checked first (see the file's comment). */
bool
readPly(const std::string& path, std::uint64_t file_size, pcl::PolygonMesh& mesh, bool& has_faces, std::string& error)
{
  std::uint64_t vertices = 0;
  if (!detail::checkPlyHeader(path, file_size, vertices, has_faces, error))
    return false;
  pcl::PLYReader reader;
  if (quietRead([&] { return reader.read(path, mesh); }, error) < 0 ||
      std::uint64_t(mesh.cloud.width) * mesh.cloud.height != vertices)
  {
    error = "truncated or malformed PLY file" + (error.empty() ? std::string() : ": " + error);
    return false;
  }
  return true;
}

/** \brief loadInputCloud without its guard against exceptions (bad_alloc on absurd sizes). */
bool
loadInputCloudUnguarded(const std::string& path, pcl::PointCloud<pcl::PointXYZL>& cloud, InputCloudInfo& info,
                        std::size_t mesh_samples, std::uint32_t seed)
{
  auto fail = [&](const std::string& message) {
    info.error = path + ": " + message;
    cloud.clear();
    return false;
  };

  std::uint64_t file_size = 0;
  std::string error;
  if (!checkInputFile(path, file_size, error))
    return fail(error);

  const std::string extension = detail::lowerCase(std::filesystem::path(path).extension().string());
  if (extension == ".pcd")
  {
    std::uint64_t points = 0;
    if (!detail::checkPcdHeader(path, file_size, points, error))
      return fail(error);
    pcl::PCLPointCloud2 blob;
    pcl::PCDReader reader;
    // PCL's ASCII reader returns what it could read of a truncated file: count the points.
    if (quietRead([&] { return reader.read(path, blob); }, error) < 0 ||
        std::uint64_t(blob.width) * blob.height != points)
      return fail("truncated or malformed PCD file" + (error.empty() ? std::string() : ": " + error));
    if (!blobToLabelledCloud(blob, cloud, info.has_label, error))
      return fail(error);
    info.fields = std::make_shared<const pcl::PCLPointCloud2>(std::move(blob));
    return true;
  }
  if (extension == ".ply" || extension == ".obj" || extension == ".stl")
  {
    bool has_faces = false;
    pcl::PolygonMesh mesh;
    const bool read = extension == ".ply"   ? readPly(path, file_size, mesh, has_faces, error)
                      : extension == ".obj" ? detail::readObjMesh(path, mesh, error)
                                            : detail::readStlMesh(path, file_size, mesh, error);
    if (!read)
      return fail(error);
    if (has_faces || !mesh.polygons.empty())
    {
      if (mesh_samples == 0)
        return fail("a mesh needs a positive number of surface samples");
      pcl::PointCloud<pcl::PointXYZ> samples;
      // Silenced: its PCL_ERROR would be a second line on the tool's stderr (info.error says it).
      if (quietRead([&] { return sampleMeshSurface(mesh, mesh_samples, seed, samples) ? 0 : -1; }, error) < 0)
        return fail("the mesh has no usable triangle");
      pcl::copyPointCloud(samples, cloud);  // labels 0
      info.from_mesh = true;
      info.mesh = std::make_shared<const pcl::PolygonMesh>(std::move(mesh));
      return true;
    }
    if (!blobToLabelledCloud(mesh.cloud, cloud, info.has_label, error))  // a PLY or OBJ of vertices only
      return fail(error);
    if (extension == ".ply")
      info.fields = std::make_shared<const pcl::PCLPointCloud2>(std::move(mesh.cloud));
    return true;
  }
  if (extension == ".txt" || extension == ".xyz" || extension == ".asc")
  {
    if (!detail::readTextCloud(path, cloud, info.has_label, info.fields, error))
      return fail(error);
    return true;
  }
  return fail("unknown file type '" + extension + "' (expected .pcd, .ply, .obj, .stl, .txt, .xyz or .asc)");
}
}  // namespace

std::uint32_t
appendPointField(pcl::PCLPointCloud2& cloud, const std::string& name, std::uint8_t datatype, std::uint32_t& offset)
{
  pcl::PCLPointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = datatype;
  f.count = 1;
  cloud.fields.push_back(f);
  offset += static_cast<std::uint32_t>(pcl::getFieldSize(datatype));
  return f.offset;
}

bool
loadInputCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZL>& cloud, InputCloudInfo& info,
               std::size_t mesh_samples, std::uint32_t seed)
{
  cloud.clear();
  info = InputCloudInfo();
  try
  {
    return loadInputCloudUnguarded(path, cloud, info, mesh_samples, seed);
  }
  catch (const std::exception& e)
  {
    info = InputCloudInfo();
    info.error = path + ": " + e.what();
  }
  cloud.clear();
  return false;
}

bool
loadInputMesh(const std::string& path, pcl::PolygonMesh& mesh, std::string& error)
{
  mesh = pcl::PolygonMesh();
  error.clear();
  try
  {
    std::uint64_t file_size = 0;
    bool has_faces = false;
    const bool readable = checkInputFile(path, file_size, error);
    const std::string extension = detail::lowerCase(std::filesystem::path(path).extension().string());
    if (readable && extension != ".ply" && extension != ".obj" && extension != ".stl")
      error = "a mesh must be a .ply, .obj or .stl file";
    else if (readable && extension == ".ply" && readPly(path, file_size, mesh, has_faces, error) && !has_faces &&
             mesh.polygons.empty())
      error = "the PLY file has no faces (a point cloud, not a mesh)";
    else if (readable && extension == ".obj" && detail::readObjMesh(path, mesh, error) && mesh.polygons.empty())
      error = "the OBJ file has no faces (a point cloud, not a mesh)";
    else if (readable && extension == ".stl")
      detail::readStlMesh(path, file_size, mesh, error);
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  if (error.empty())
    return true;
  error = path + ": " + error;
  mesh = pcl::PolygonMesh();
  return false;
}
namespace detail
{
std::uint32_t
labelOf(double value)
{
  return std::isfinite(value) && value > 0. && value <= double(std::numeric_limits<std::uint32_t>::max())
             ? static_cast<std::uint32_t>(value)
             : 0u;
}
}  // namespace detail
}  // namespace pcl_decoration
