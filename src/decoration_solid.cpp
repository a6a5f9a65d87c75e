#include <pcl_decoration/impl/decoration_solid.hpp>
#include "detail/instantiate.h"
#include <pcl_decoration/impl/unit_hash.h>

#include <pcl/conversions.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_decoration
{
ParameterTable<DecorationSolidParameters>
parameterFields(const DecorationSolidParameters*)
{
  using P = DecorationSolidParameters;
  return {
      numberField("cell_size", "", "", &P::cell_size, finiteIn(atLeast(0)), "side of the height-field cells",
                  "about 6 part points per cell"),
      numberField("rim_cells", "", "", &P::rim_cells, between(0, 1000), "cells around the part for its flank's foot"),
      numberField("min_thickness", "", "", &P::min_thickness, finiteIn(atLeast(0)), "the solid's thinnest", "2e-4 R")};
}

namespace
{
constexpr double kTwoPi = 2. * M_PI;

using detail::unitHash;

/** \brief A grid of cells over the chart: rows along s from s0, columns around theta (periodic). */
struct CellGrid
{
  double s0 = 0., ds = 1., dtheta = 1.;
  long rows = 0, cols = 0;

  long
  wrap(long j) const
  {
    return ((j % cols) + cols) % cols;
  }
  long
  index(long i, long j) const
  {
    return i * cols + wrap(j);
  }
  /** \brief Cell of (s, theta), -1 outside the rows. */
  long
  cellOf(double s, double theta) const
  {
    const long i = static_cast<long>(std::floor((s - s0) / ds));
    if (i < 0 || i >= rows)
      return -1;
    return index(i, static_cast<long>(std::floor(theta / dtheta)));
  }
};

/** \brief One step of the 3 x 3 dilation (\a grow true) or erosion of \a set (outside the rows: empty). */
std::vector<char>
morph(const CellGrid& g, const std::vector<char>& set, bool grow)
{
  std::vector<char> out(set.size(), 0);
  for (long i = 0; i < g.rows; ++i)
    for (long j = 0; j < g.cols; ++j)
    {
      bool any = false, all = true;
      for (long a = i - 1; a <= i + 1; ++a)
        for (long b = j - 1; b <= j + 1; ++b)
        {
          const bool in = a >= 0 && a < g.rows && set[g.index(a, b)];
          any = any || in;
          all = all && in;
        }
      out[g.index(i, j)] = grow ? any : all;
    }
  return out;
}

/** \brief Joins cells that touch only at a corner (adds one of the other two cells of the 2 x 2
 *  block) until none do: then every grid node has one fan of cells and the mesh is manifold. */
void
joinCorners(const CellGrid& g, std::vector<char>& set)
{
  for (bool changed = true; changed;)
  {
    changed = false;
    for (long i = 0; i + 1 < g.rows; ++i)
      for (long j = 0; j < g.cols; ++j)
      {
        const long a = g.index(i, j), b = g.index(i + 1, j), c = g.index(i + 1, j + 1), d = g.index(i, j + 1);
        if ((set[a] && set[c] && !set[b] && !set[d]) || (set[b] && set[d] && !set[a] && !set[c]))
        {
          set[set[a] ? b : a] = 1;
          changed = true;
        }
      }
  }
}

/** \brief Median of \a values (reordered). */
double
median(std::vector<double>& values)
{
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

/** \brief The mesh under construction: vertices with accumulated normals, triangles. */
struct MeshBuilder
{
  pcl::PointCloud<pcl::PointNormal> vertices;
  std::vector<Eigen::Vector3d> normal_sums;
  std::vector<pcl::Vertices> triangles;
  std::vector<char> wall;  ///< per triangle: on a rim wall
  bool flip = false;       ///< the chart's (s, theta) order winds inwards: reverse every triangle

  std::uint32_t
  add(const Eigen::Vector3d& p)
  {
    pcl::PointNormal v;
    v.getVector3fMap() = p.cast<float>();
    v.getNormalVector3fMap() = Eigen::Vector3f::Zero();
    v.curvature = 0.f;
    vertices.push_back(v);
    normal_sums.emplace_back(Eigen::Vector3d::Zero());
    return static_cast<std::uint32_t>(vertices.size() - 1);
  }
  /** \brief Triangle a, b, c counter-clockwise in the chart (reversed when flip). */
  void
  triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, bool on_wall)
  {
    if (flip)
      std::swap(b, c);
    pcl::Vertices t;
    t.vertices = {static_cast<pcl::index_t>(a), static_cast<pcl::index_t>(b), static_cast<pcl::index_t>(c)};
    triangles.push_back(t);
    wall.push_back(on_wall);
    const auto at = [&](std::uint32_t v) { return Eigen::Vector3d(vertices[v].getVector3fMap().cast<double>()); };
    const Eigen::Vector3d n = (at(b) - at(a)).cross(at(c) - at(a));
    for (const std::uint32_t v : {a, b, c})
      normal_sums[v] += n;
  }
  /** \brief Quad p, q, r, t counter-clockwise in the chart as two triangles. */
  void
  quad(std::uint32_t p, std::uint32_t q, std::uint32_t r, std::uint32_t t, bool on_wall = false)
  {
    triangle(p, q, r, on_wall);
    triangle(p, r, t, on_wall);
  }
};

/** \brief Everything the solid's steps share. */
struct SolidBuilder
{
  const BSplineSurface& surface;
  CellGrid grid;
  std::vector<char> footprint;      ///< per cell
  std::vector<double> cell_height;  ///< per cell
  std::vector<double> node_height;  ///< per node (rows + 1) x cols
  std::vector<long> top, bottom;    ///< vertex per node, -1 unused
  MeshBuilder mesh;

  double
  nodeS(long i) const
  {
    return grid.s0 + static_cast<double>(i) * grid.ds;
  }
  double
  nodeTheta(long j) const
  {
    return static_cast<double>(grid.wrap(j)) * grid.dtheta;
  }
  long
  node(long i, long j) const
  {
    return i * grid.cols + grid.wrap(j);
  }
  bool
  inside(long i, long j) const
  {
    return i >= 0 && i < grid.rows && footprint[grid.index(i, j)];
  }

  /** \brief The point at height \a h above the base along the radial direction at (s, theta). */
  Eigen::Vector3d
  lifted(double s, double theta, double h) const
  {
    Eigen::Matrix3d frame;
    const Eigen::Vector3d c = surface.centre(s, frame);
    return c + (surface.radius(s, theta) + h) * (std::cos(theta) * frame.col(1) + std::sin(theta) * frame.col(2));
  }
  double
  cellArea(long i, long j) const
  {
    const double s = nodeS(i) + 0.5 * grid.ds, t = nodeTheta(j) + 0.5 * grid.dtheta;
    const Eigen::Vector3d ps = lifted(s + 0.5 * grid.ds, t, 0.) - lifted(s - 0.5 * grid.ds, t, 0.);
    const Eigen::Vector3d pt = lifted(s, t + 0.5 * grid.dtheta, 0.) - lifted(s, t - 0.5 * grid.dtheta, 0.);
    return ps.cross(pt).norm();
  }

  /** \brief The cell of each used part point (\a point_cell), the part's own cells (\a part_cells)
   *  and the heights of the points in each cell (\a samples). */
  void samplePart(const Eigen::Matrix3Xd& part_chart, const std::vector<Eigen::Index>& used,
                  std::vector<long>& point_cell, std::vector<char>& part_cells,
                  std::vector<std::vector<double>>& samples) const;
  /** \brief The footprint: the part's cells, closed, widened by \a rim_cells, corners joined. */
  void footprintOf(const std::vector<char>& part_cells, int rim_cells);
  /** \brief Adds to \a samples the heights of the surrounding points over the footprint, up to
   *  \a top_height (a surrounding point higher than the part's highest is a stray, not its flank). */
  void sampleFlank(const Eigen::Matrix3Xd& around_chart, double top_height,
                   std::vector<std::vector<double>>& samples) const;
  void heights(const std::vector<std::vector<double>>& samples, double min_thickness);
  void vertices();
  void faces();
  /** \brief The area of every footprint cell (\a area) and the footprint's measures in \a info;
   *  returns the area of the part's own cells. */
  double measureFootprint(const std::vector<char>& part_cells, std::vector<double>& area,
                          DecorationSolidInfo& info) const;
  /** \brief The unit normal of the top of cell \a c, outwards. */
  Eigen::Vector3f topNormal(long c) const;
  /** \brief The part's points with the normal of their cell's top. */
  void topPoints(const Eigen::Matrix3Xd& part, const std::vector<Eigen::Index>& used,
                 const std::vector<long>& point_cell, pcl::PointCloud<pcl::PointNormal>& cloud) const;
  /** \brief Base-surface points under the footprint at \a density, normals into the limb. */
  void basePoints(const std::vector<double>& area, double density, pcl::PointCloud<pcl::PointNormal>& cloud) const;
  /** \brief Points on the walls (the rim) at \a density. */
  void rimPoints(double density, pcl::PointCloud<pcl::PointNormal>& cloud) const;
  /** \brief The solid's points: the part's own on top, base-surface points under the footprint and
   *  points on the rim, at the part's \a density (their counts in \a info). */
  void solidPoints(const Eigen::Matrix3Xd& part, const std::vector<Eigen::Index>& used,
                   const std::vector<long>& point_cell, const std::vector<double>& area, double density,
                   pcl::PointCloud<pcl::PointNormal>& cloud, DecorationSolidInfo& info) const;
  /** \brief The mesh into \a out, with area-weighted vertex normals (the triangles are moved). */
  void finishMesh(pcl::PolygonMesh& out);
};

void
SolidBuilder::heights(const std::vector<std::vector<double>>& samples, double min_thickness)
{
  const long cells = grid.rows * grid.cols;
  cell_height.assign(cells, std::numeric_limits<double>::quiet_NaN());
  for (long c = 0; c < cells; ++c)
    if (footprint[c] && !samples[c].empty())
    {
      std::vector<double> values = samples[c];
      cell_height[c] = std::max(0., median(values));
    }
  // Cells without points: the mean of their measured neighbours, spreading inwards; 0 where none.
  for (bool changed = true; changed;)
  {
    changed = false;
    std::vector<double> next = cell_height;
    for (long i = 0; i < grid.rows; ++i)
      for (long j = 0; j < grid.cols; ++j)
      {
        const long c = grid.index(i, j);
        if (!footprint[c] || std::isfinite(cell_height[c]))
          continue;
        double sum = 0.;
        int count = 0;
        for (const auto& [a, b] : {std::pair<long, long>{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}})
          if (inside(a, b) && std::isfinite(cell_height[grid.index(a, b)]))
          {
            sum += cell_height[grid.index(a, b)];
            ++count;
          }
        if (count > 0)
        {
          next[c] = sum / count;
          changed = true;
        }
      }
    cell_height.swap(next);
  }
  for (long c = 0; c < cells; ++c)
    if (footprint[c] && !std::isfinite(cell_height[c]))
      cell_height[c] = 0.;
  // Nodes: the mean of their footprint cells.
  node_height.assign((grid.rows + 1) * grid.cols, std::numeric_limits<double>::quiet_NaN());
  for (long i = 0; i <= grid.rows; ++i)
    for (long j = 0; j < grid.cols; ++j)
    {
      double sum = 0.;
      int count = 0;
      for (const auto& [a, b] : {std::pair<long, long>{i - 1, j - 1}, {i - 1, j}, {i, j - 1}, {i, j}})
        if (inside(a, b))
        {
          sum += cell_height[grid.index(a, b)];
          ++count;
        }
      if (count > 0)
        node_height[node(i, j)] = std::max(min_thickness, sum / count);
    }
}

void
SolidBuilder::vertices()
{
  const long nodes = (grid.rows + 1) * grid.cols;
  top.assign(nodes, -1);
  bottom.assign(nodes, -1);
  // Orientation: does the chart's (s, theta) order wind outwards (d/ds x d/dtheta along the radius)?
  const double s = nodeS(grid.rows / 2), d = 1e-3 * grid.ds, e = 1e-3 * grid.dtheta;
  const Eigen::Vector3d ps = lifted(s + d, 0., 0.) - lifted(s - d, 0., 0.);
  const Eigen::Vector3d pt = lifted(s, e, 0.) - lifted(s, -e, 0.);
  Eigen::Matrix3d frame;
  mesh.flip = ps.cross(pt).dot(lifted(s, 0., 0.) - surface.centre(s, frame)) < 0.;
  for (long i = 0; i <= grid.rows; ++i)
    for (long j = 0; j < grid.cols; ++j)
    {
      const long n = node(i, j);
      if (!std::isfinite(node_height[n]))
        continue;
      top[n] = mesh.add(lifted(nodeS(i), nodeTheta(j), node_height[n]));
      bottom[n] = mesh.add(lifted(nodeS(i), nodeTheta(j), 0.));
    }
}

void
SolidBuilder::faces()
{
  for (long i = 0; i < grid.rows; ++i)
    for (long j = 0; j < grid.cols; ++j)
    {
      if (!footprint[grid.index(i, j)])
        continue;
      // Corners counter-clockwise in the chart, and the cell across each edge.
      const long corner[4] = {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)};
      const std::pair<long, long> across[4] = {{i, j - 1}, {i + 1, j}, {i, j + 1}, {i - 1, j}};
      const auto t = [&](int k) { return static_cast<std::uint32_t>(top[corner[k]]); };
      const auto b = [&](int k) { return static_cast<std::uint32_t>(bottom[corner[k]]); };
      mesh.quad(t(0), t(1), t(2), t(3));
      mesh.quad(b(0), b(3), b(2), b(1));
      for (int k = 0; k < 4; ++k)
        if (!inside(across[k].first, across[k].second))
        {
          const int p = k, q = (k + 1) % 4;
          mesh.quad(b(p), b(q), t(q), t(p), true);
        }
    }
}
void
SolidBuilder::samplePart(const Eigen::Matrix3Xd& part_chart, const std::vector<Eigen::Index>& used,
                         std::vector<long>& point_cell, std::vector<char>& part_cells,
                         std::vector<std::vector<double>>& samples) const
{
  const long cells = grid.rows * grid.cols;
  samples.assign(cells, {});
  part_cells.assign(cells, 0);
  point_cell.resize(used.size());
  for (std::size_t u = 0; u < used.size(); ++u)
  {
    const Eigen::Index k = used[u];
    point_cell[u] = grid.cellOf(part_chart(0, k), part_chart(1, k));
    part_cells[point_cell[u]] = 1;
    samples[point_cell[u]].push_back(part_chart(2, k));
  }
}

void
SolidBuilder::footprintOf(const std::vector<char>& part_cells, int rim_cells)
{
  footprint = morph(grid, morph(grid, part_cells, true), false);
  for (long c = 0; c < grid.rows * grid.cols; ++c)
    footprint[c] = footprint[c] || part_cells[c];
  for (int r = 0; r < rim_cells; ++r)
    footprint = morph(grid, footprint, true);
  joinCorners(grid, footprint);
}

void
SolidBuilder::sampleFlank(const Eigen::Matrix3Xd& around_chart, double top_height,
                          std::vector<std::vector<double>>& samples) const
{
  for (Eigen::Index k = 0; k < around_chart.cols(); ++k)
    if (around_chart.col(k).allFinite() && around_chart(2, k) <= top_height)
    {
      const long c = grid.cellOf(around_chart(0, k), around_chart(1, k));
      if (c >= 0 && footprint[c])
        samples[c].push_back(around_chart(2, k));
    }
}

double
SolidBuilder::measureFootprint(const std::vector<char>& part_cells, std::vector<double>& area,
                               DecorationSolidInfo& info) const
{
  double part_area = 0.;
  area.assign(grid.rows * grid.cols, 0.);
  for (long i = 0; i < grid.rows; ++i)
    for (long j = 0; j < grid.cols; ++j)
    {
      const long c = grid.index(i, j);
      if (!footprint[c])
        continue;
      area[c] = cellArea(i, j);
      info.footprint_area += area[c];
      part_area += part_cells[c] ? area[c] : 0.;
      info.max_height = std::max(info.max_height, cell_height[c]);
      ++info.cells;
    }
  return part_area;
}

Eigen::Vector3f
SolidBuilder::topNormal(long c) const
{
  const auto& v = mesh.vertices;
  const long i = c / grid.cols, j = c % grid.cols;
  const Eigen::Vector3f d1 = v[top[node(i + 1, j + 1)]].getVector3fMap() - v[top[node(i, j)]].getVector3fMap();
  const Eigen::Vector3f d2 = v[top[node(i, j + 1)]].getVector3fMap() - v[top[node(i + 1, j)]].getVector3fMap();
  const Eigen::Vector3f n = d1.cross(d2).normalized();
  return mesh.flip ? Eigen::Vector3f(-n) : n;
}

void
SolidBuilder::topPoints(const Eigen::Matrix3Xd& part, const std::vector<Eigen::Index>& used,
                        const std::vector<long>& point_cell, pcl::PointCloud<pcl::PointNormal>& cloud) const
{
  for (std::size_t u = 0; u < used.size(); ++u)
  {
    pcl::PointNormal q;
    q.getVector3fMap() = part.col(used[u]).cast<float>();
    q.getNormalVector3fMap() = topNormal(point_cell[u]);
    q.curvature = 0.f;
    cloud.push_back(q);
  }
}

void
SolidBuilder::basePoints(const std::vector<double>& area, double density,
                         pcl::PointCloud<pcl::PointNormal>& cloud) const
{
  double carry = 0.;
  for (long c = 0; c < grid.rows * grid.cols; ++c)
  {
    if (!footprint[c])
      continue;
    const double expected = density * area[c] + carry;
    const long count = std::max(0L, static_cast<long>(std::floor(expected + 0.5)));
    carry = expected - static_cast<double>(count);
    for (long k = 0; k < count; ++k)
    {
      const double s = grid.s0 + (static_cast<double>(c / grid.cols) + unitHash(c, 2 * k)) * grid.ds;
      const double theta = (static_cast<double>(c % grid.cols) + unitHash(c, 2 * k + 1)) * grid.dtheta;
      pcl::PointNormal q;
      q.getVector3fMap() = surface.point(s, theta).cast<float>();
      q.getNormalVector3fMap() = -surface.normal(s, theta).cast<float>();
      q.curvature = 0.f;
      cloud.push_back(q);
    }
  }
}

void
SolidBuilder::rimPoints(double density, pcl::PointCloud<pcl::PointNormal>& cloud) const
{
  const auto& v = mesh.vertices;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
  {
    const auto& tri = mesh.triangles[t].vertices;
    const Eigen::Vector3d a = v[tri[0]].getVector3fMap().cast<double>(),
                          e1 = v[tri[1]].getVector3fMap().cast<double>() - a,
                          e2 = v[tri[2]].getVector3fMap().cast<double>() - a;
    const Eigen::Vector3d n = e1.cross(e2);
    if (!mesh.wall[t] || !(n.norm() > 0.))
      continue;
    const double expected = 0.5 * n.norm() * density;
    const long count = static_cast<long>(std::floor(expected + unitHash(t, 1u << 20)));
    for (long k = 0; k < count; ++k)
    {
      double x = unitHash(t, 2 * k), y = unitHash(t, 2 * k + 1);
      if (x + y > 1.)
      {
        x = 1. - x;
        y = 1. - y;
      }
      pcl::PointNormal q;
      q.getVector3fMap() = (a + x * e1 + y * e2).cast<float>();
      q.getNormalVector3fMap() = n.normalized().cast<float>();
      q.curvature = 0.f;
      cloud.push_back(q);
    }
  }
}

void
SolidBuilder::solidPoints(const Eigen::Matrix3Xd& part, const std::vector<Eigen::Index>& used,
                          const std::vector<long>& point_cell, const std::vector<double>& area, double density,
                          pcl::PointCloud<pcl::PointNormal>& cloud, DecorationSolidInfo& info) const
{
  topPoints(part, used, point_cell, cloud);
  info.top_points = cloud.size();
  basePoints(area, density, cloud);
  info.base_points = cloud.size() - info.top_points;
  rimPoints(density, cloud);
  info.rim_points = cloud.size() - info.top_points - info.base_points;
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
}

void
SolidBuilder::finishMesh(pcl::PolygonMesh& out)
{
  auto& v = mesh.vertices;
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k].getNormalVector3fMap() = mesh.normal_sums[k].normalized().cast<float>();
  v.width = static_cast<std::uint32_t>(v.size());
  v.height = 1;
  pcl::toPCLPointCloud2(v, out.cloud);
  out.polygons = std::move(mesh.triangles);
}

/** \brief The cell grid of side \a cell over the part's extent [\a s_lo, \a s_hi] along s, with a
 *  margin of rim_cells + 2 cells at both ends, on a surface of \a radius. */
CellGrid
cellGrid(double cell, double s_lo, double s_hi, double radius, int rim_cells)
{
  CellGrid g;
  const long margin = rim_cells + 2;
  g.ds = cell;
  g.s0 = s_lo - margin * cell;
  g.rows = static_cast<long>(std::ceil((s_hi - s_lo) / cell)) + 2 * margin;
  g.cols = std::max(3L, std::lround(kTwoPi * radius / cell));
  g.dtheta = kTwoPi / static_cast<double>(g.cols);
  return g;
}

/** \brief The part points with finite chart coordinates. */
std::vector<Eigen::Index>
finiteColumns(const Eigen::Matrix3Xd& part_chart)
{
  std::vector<Eigen::Index> used;
  for (Eigen::Index k = 0; k < part_chart.cols(); ++k)
    if (part_chart.col(k).allFinite())
      used.push_back(k);
  return used;
}

}  // namespace

namespace detail
{
bool
buildDecorationSolid(const BSplineSurface& surface, const Eigen::Matrix3Xd& part, const Eigen::Matrix3Xd& part_chart,
                     const Eigen::Matrix3Xd& around_chart, const DecorationSolidParameters& parameters,
                     pcl::PointCloud<pcl::PointNormal>& cloud, pcl::PolygonMesh& mesh, DecorationSolidInfo& info,
                     std::string& error)
{
  cloud.clear();
  mesh = pcl::PolygonMesh();
  info = DecorationSolidInfo();
  const DecorationSolidParameters& p = parameters;
  error = firstOutOfRange(parameterTable<DecorationSolidParameters>(), p);
  if (!error.empty())
    return false;
  if (surface.empty())
  {
    error = "no base surface";
    return false;
  }
  const std::vector<Eigen::Index> used = finiteColumns(part_chart);
  if (used.size() < 3)
  {
    error = "too few part points (" + std::to_string(used.size()) + ")";
    return false;
  }
  double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo, top_height = 0.;
  for (const Eigen::Index k : used)
  {
    s_lo = std::min(s_lo, part_chart(0, k));
    s_hi = std::max(s_hi, part_chart(0, k));
    top_height = std::max(top_height, part_chart(2, k));
  }
  const double radius = surface.getRadius() > 0. ? surface.getRadius() : surface.radius(0.5 * (s_lo + s_hi), 0.);
  if (!(radius > 0.))
  {
    error = "the base surface has no positive radius";
    return false;
  }
  // Cell size: about 6 part points per cell, the density from a first grid of R / 20 cells.
  double cell = p.cell_size;
  if (cell == 0.)
  {
    const CellGrid first = cellGrid(radius / 20., s_lo, s_hi, radius, p.rim_cells);
    std::vector<char> hit(first.rows * first.cols, 0);
    for (const Eigen::Index k : used)
      if (const long c = first.cellOf(part_chart(0, k), part_chart(1, k)); c >= 0)  // (the grid spans the part)
        hit[c] = 1;
    const double occupied = static_cast<double>(std::count(hit.begin(), hit.end(), 1));
    cell = std::sqrt(6. * occupied / static_cast<double>(used.size())) * radius / 20.;
  }
  SolidBuilder b{surface, cellGrid(cell, s_lo, s_hi, radius, p.rim_cells), {}, {}, {}, {}, {}, {}};
  if (static_cast<double>(b.grid.rows) * static_cast<double>(b.grid.cols) > 5e7)
  {
    error = "the cells are too small for the part's extent (more than 5e7 cells)";
    return false;
  }
  std::vector<std::vector<double>> samples;
  std::vector<char> part_cells;
  std::vector<long> point_cell;
  b.samplePart(part_chart, used, point_cell, part_cells, samples);
  b.footprintOf(part_cells, p.rim_cells);
  b.sampleFlank(around_chart, top_height, samples);
  b.heights(samples, p.min_thickness > 0. ? p.min_thickness : 2e-4 * radius);
  b.vertices();
  b.faces();
  // Areas: the footprint's, and the part's own cells' (for the density of the backside points).
  std::vector<double> area;
  const double part_area = b.measureFootprint(part_cells, area, info);
  info.cell_size = cell;
  const double density = static_cast<double>(used.size()) / std::max(part_area, 1e-300);
  b.solidPoints(part, used, point_cell, area, density, cloud, info);
  b.finishMesh(mesh);
  return true;
}
}  // namespace detail
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::DecorationSolid)
