/**
 * \file limb_graft.cpp
 * \brief Decorations grafted onto a bare limb mesh, sampled as a labelled scan (limb_graft.h).
 */

#include <pcl_decoration/limb_graft.h>

#include <pcl_decoration/bspline_surface.h>
#include <pcl_decoration/evaluation.h>
#include "detail/limb_decoration_shapes.h"
#include "detail/synthetic_limb_surface.h"
#include <pcl_decoration/medial_axis_estimation.h>

#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pcl_decoration
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2. * kPi;
const char* const kWho = "LimbGraft";
/** The chart's sample has a fixed seed: the chart does not move with the cloud's seed. Candidates
 *  probed for the largest area stretch: this many per chart sample. */
constexpr std::uint32_t kChartSeed = 1;
constexpr std::size_t kProbeFactor = 4;
/** The probe's largest stretch is raised by this factor: the steepest flanks are narrow, and a
 *  candidate above the bound would be kept with probability 1, below its share. */
constexpr double kStretchMargin = 1.1;
/** Seed streams: pools of the output, pools of the floor's dense sample, the noise, the probe. */
constexpr std::uint32_t kOutputStreams = 1, kDenseStreams = 1000000, kNoiseStream = 2000000, kProbeStream = 3000000;
/** Candidates per pool at most (about 70 MB with their mesh samples). */
constexpr std::size_t kMaximumPool = std::size_t(1) << 20;
/** Step of the central differences of the height, in units of R (and radians). */
constexpr double kDifferenceStep = 1e-5;

void
require(bool condition, const std::string& message)
{
  if (!condition)
    throw std::invalid_argument(std::string(kWho) + ": " + message);
}

/** A seed for stream \a stream of \a seed (std::seed_seq's mixing is fixed by the standard). */
std::uint32_t
streamSeed(std::uint32_t seed, std::uint32_t stream)
{
  std::seed_seq sequence{seed, stream, 0x67a4u};
  std::uint32_t out = 0;
  sequence.generate(&out, &out + 1);
  return out;
}

/** One displaced surface point: its position, label and the area stretch of the displacement. */
struct GraftPoint
{
  Eigen::Vector3d position;
  std::uint32_t label = 0;
  double stretch = 1.;
};

void
checkParameters(const LimbGraftParameters& p)
{
  require(p.point_count >= 1 && p.point_count <= 100000000u, "point_count must lie in [1, 1e8]");
  require(std::isfinite(p.noise) && p.noise >= 0. && p.noise <= 1., "noise must lie in [0, 1] radii");
  require(std::isfinite(p.end_margin) && p.end_margin >= 0. && p.end_margin <= 100.,
          "end_margin must lie in [0, 100] radii");
  require(p.dense_factor >= 1 && p.dense_factor <= 100, "dense_factor must lie in [1, 100]");
  require(p.chart_samples >= 1000 && p.chart_samples <= 10000000u, "chart_samples must lie in [1000, 1e7]");
}
}  // namespace

// ---------------------------------------------------------------------------------------------
LimbGraftParameters
LimbGraftParameters::standard()
{
  LimbGraftParameters p;
  BandDecoration plain_band;
  plain_band.position = 0.1;
  plain_band.width = 0.6;
  plain_band.height = 0.12;
  plain_band.bevel = 0.12;
  BandDecoration open_band;
  open_band.position = 0.9;
  open_band.width = 0.8;
  open_band.height = 0.15;
  open_band.bevel = 0.15;
  open_band.ornament_amplitude = 0.3;
  open_band.ornament_count = 8;
  open_band.gap = 0.8;
  open_band.gap_center = kPi;
  p.bands = {plain_band, open_band};
  StrandDecoration cord;  // one turn of a helix
  cord.paths = {{Eigen::Vector2d(0.3, 0.), Eigen::Vector2d(0.55, kTwoPi)}};
  cord.width = 0.2;
  cord.height = 0.1;
  p.strands = {cord};
  BeadRowDecoration beads;  // a ring
  beads.path = {Eigen::Vector2d(0.7, 0.), Eigen::Vector2d(0.7, kTwoPi)};
  beads.count = 12;
  beads.bead_radius = 0.15;
  beads.height = 0.12;
  p.bead_rows = {beads};
  return p;
}

LimbGraftParameters
LimbGraftParameters::plain()
{
  return LimbGraftParameters();
}

// ---------------------------------------------------------------------------------------------
struct LimbGraft::Model
{
  MeshTriangles mesh;
  std::vector<Eigen::Vector3d> vertex_normals;  ///< area-weighted sums of the normals of the faces at each position
  pcl::PointCloud<AxisPoint> axis;
  BSplineSurface chart;  ///< the axis alone: its projection gives (s, theta, r)
  std::vector<double> axis_s, axis_radius;
  double mean_radius = 0., span_start = 0., span_end = 0.;
  detail::DecorationShapes decorations;
  double max_stretch = 1.;

  /** \brief R(s): the axis' radius, linearly interpolated by arc length, constant beyond the ends. */
  double
  localRadius(double s) const
  {
    const auto upper = std::upper_bound(axis_s.begin(), axis_s.end(), s);
    if (upper == axis_s.begin())
      return axis_radius.front();
    if (upper == axis_s.end())
      return axis_radius.back();
    const std::size_t i = static_cast<std::size_t>(upper - axis_s.begin());
    const double t = (s - axis_s[i - 1]) / (axis_s[i] - axis_s[i - 1]);
    return (1. - t) * axis_radius[i - 1] + t * axis_radius[i];
  }

  /** \brief The decorations at axis arc length s (output units) and angle theta: height in output units. */
  detail::DecorationValue
  value(double s, double theta) const
  {
    const double local = localRadius(s);
    detail::DecorationValue v = decorations.evaluate((s - span_start) / mean_radius, theta, local / mean_radius);
    v.height *= local;
    return v;
  }

  /** \brief Unit normal at a surface point, turned away from the axis (\a radial). */
  Eigen::Vector3d
  normal(const MeshSurfacePoint& sample, const Eigen::Vector3d& radial) const
  {
    const Eigen::Vector3i& t = mesh.triangles[sample.triangle];
    Eigen::Vector3d n = sample.weights[0] * vertex_normals[t[0]].normalized() +
                        sample.weights[1] * vertex_normals[t[1]].normalized() +
                        sample.weights[2] * vertex_normals[t[2]].normalized();
    if (!(n.norm() > 1e-6) || !n.allFinite())  // opposite vertex normals: the face's own
      n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    n.normalize();
    return n.dot(radial) < 0. ? -n : n;
  }

  GraftPoint
  displace(const MeshSurfacePoint& sample) const
  {
    GraftPoint g;
    const Eigen::Vector3d p = meshSurfacePosition(mesh, sample);
    g.position = p;
    const Eigen::Vector3d c = chart.project(p);
    if (!c.allFinite())
      return g;
    const detail::DecorationValue v = value(c[0], c[1]);
    g.label = v.label;
    if (!(v.height > 0.))
      return g;
    Eigen::Matrix3d frame;
    const Eigen::Vector3d q = p - chart.centre(c[0], frame);
    const Eigen::Vector3d radial = q - q.dot(frame.col(0)) * frame.col(0);
    g.position = p + v.height * normal(sample, radial);
    // Area stretch of the displacement on a tube of radius r: (1 + h / r) around, and the slope.
    const double r = std::max(c[2], 1e-3 * mean_radius);
    const double ds = kDifferenceStep * mean_radius, dt = kDifferenceStep;
    const double slope_s = (value(c[0] + ds, c[1]).height - value(c[0] - ds, c[1]).height) / (2. * ds);
    const double slope_t = (value(c[0], c[1] + dt).height - value(c[0], c[1] - dt).height) / (2. * dt * r);
    g.stretch = (1. + v.height / r) * std::sqrt(1. + slope_s * slope_s + slope_t * slope_t);
    return g;
  }

  /** \brief The points of \a count candidates drawn by area with \a seed (not accepted yet). */
  void
  candidates(std::size_t count, std::uint32_t seed, std::vector<GraftPoint>& out) const
  {
    std::vector<MeshSurfacePoint> samples;
    sampleMeshTriangles(mesh, count, seed, samples);
    out.resize(count);
    const long size = static_cast<long>(count);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < size; ++i)
      out[i] = displace(samples[i]);
  }

  /** \brief \a count points uniform on the displaced surface: pools of candidates (pool k from
   *  stream first_stream + k), each kept with probability stretch / max_stretch. */
  void
  sample(std::size_t count, std::uint32_t seed, std::uint32_t first_stream, std::vector<GraftPoint>& out) const
  {
    out.clear();
    out.reserve(count);
    std::vector<GraftPoint> pool;
    for (std::uint32_t k = 0; out.size() < count; ++k)
    {
      const std::size_t remaining = count - out.size();
      const std::size_t size = std::min<std::size_t>(
          static_cast<std::size_t>(static_cast<double>(remaining) * max_stretch * 1.1) + 1024, kMaximumPool);
      candidates(size, streamSeed(seed, first_stream + k), pool);
      detail::LimbRandom accept(seed, first_stream + k);
      for (const GraftPoint& g : pool)
        if (accept.uniform() * max_stretch < g.stretch && out.size() < count)
          out.push_back(g);
    }
  }
};

// ---------------------------------------------------------------------------------------------
LimbGraft::LimbGraft(const pcl::PolygonMesh& mesh, const LimbGraftParameters& parameters) : parameters_(parameters)
{
  checkParameters(parameters_);
  auto model = std::make_shared<Model>();
  require(extractMeshTriangles(mesh, model->mesh) && !model->mesh.triangles.empty(), "the mesh has no usable triangle");
  // Vertex normals: the faces' cross products (twice their area times their normal) summed over
  // every face at the vertex's position. Vertices at the same position count as one: exports
  // that give each face its own corners (STL, many FBX and PLY files) would otherwise get face
  // normals, and the displaced faces would part along every edge.
  const auto& v = model->mesh.vertices;
  std::vector<std::size_t> same(v.size());
  std::map<std::array<double, 3>, std::size_t> first;
  for (std::size_t i = 0; i < v.size(); ++i)
    same[i] = first.emplace(std::array<double, 3>{v[i].x(), v[i].y(), v[i].z()}, i).first->second;
  std::vector<Eigen::Vector3d> sums(v.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& t : model->mesh.triangles)
  {
    const Eigen::Vector3d n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    for (int k = 0; k < 3; ++k)
      sums[same[t[k]]] += n;
  }
  model->vertex_normals.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    model->vertex_normals[i] = sums[same[i]];

  // The chart: the library's own axis of an area-uniform sample, and its projection.
  std::vector<MeshSurfacePoint> samples;
  sampleMeshTriangles(model->mesh, parameters_.chart_samples, kChartSeed, samples);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    (*cloud)[i].getVector3fMap() = meshSurfacePosition(model->mesh, samples[i]).cast<float>();
  MedialAxisEstimation<pcl::PointXYZ> estimation;
  estimation.setInputCloud(cloud);
  estimation.compute(model->axis);
  require(model->axis.size() >= 2, "the mesh is not a limb (no medial axis: " + estimation.getErrorMessage() + ")");
  require(model->chart.setAxis(model->axis), "the mesh is not a limb (its medial axis is degenerate)");

  double s = 0., radius_sum = 0.;
  for (std::size_t i = 0; i < model->axis.size(); ++i)
  {
    if (i > 0)
      s += (model->axis[i].getVector3fMap().cast<double>() - model->axis[i - 1].getVector3fMap().cast<double>()).norm();
    const double r = model->axis[i].radius;
    require(std::isfinite(r) && r > 0., "the mesh is not a limb (its axis has no positive radius)");
    if (i > 0 && !(s > model->axis_s.back()))
      continue;  // repeated sample: no interval to interpolate over
    model->axis_s.push_back(s);
    model->axis_radius.push_back(r);
    radius_sum += r;
  }
  const double R = radius_sum / static_cast<double>(model->axis_s.size());
  model->mean_radius = R;
  model->span_start = parameters_.end_margin * R;
  model->span_end = s - parameters_.end_margin * R;
  if (!(model->span_end - model->span_start >= R))
  {
    std::ostringstream message;
    message << std::setprecision(3) << "the mesh is not a limb long enough for the grafts: its axis is " << s / R
            << " radii long, and the decorations need 1 radius between the end margins of " << parameters_.end_margin;
    throw std::invalid_argument(std::string(kWho) + ": " + message.str());
  }

  // The decorations in the chart: s in units of R from the span's start, metric R(s) / R around.
  const double length = (model->span_end - model->span_start) / R;
  const double min_metric = *std::min_element(model->axis_radius.begin(), model->axis_radius.end()) / R;
  const Model& m = *model;
  const auto metric = [&m](double chart_s) {
    return m.localRadius(m.span_start + chart_s * m.mean_radius) / m.mean_radius;
  };
  for (const BandDecoration& band : parameters_.bands)
    model->decorations.bands.push_back(detail::makeBandShape(band, length, kWho));
  for (const StrandDecoration& strand : parameters_.strands)
    model->decorations.strands.push_back(detail::makeStrandShape(strand, length, min_metric, kWho));
  for (const BeadRowDecoration& row : parameters_.bead_rows)
    model->decorations.bead_rows.push_back(detail::makeBeadRowShape(row, length, metric, kWho));

  if (model->decorations.size() > 0)
  {
    std::vector<GraftPoint> probe;
    model->candidates(kProbeFactor * parameters_.chart_samples, streamSeed(kChartSeed, kProbeStream), probe);
    double largest = 1.;
    for (const GraftPoint& g : probe)
      largest = std::max(largest, g.stretch);
    model->max_stretch = kStretchMargin * largest;
  }
  model_ = std::move(model);
}

const pcl::PointCloud<AxisPoint>&
LimbGraft::axis() const
{
  return model_->axis;
}

double
LimbGraft::meanRadius() const
{
  return model_->mean_radius;
}

Eigen::Vector2d
LimbGraft::decoratedSpan() const
{
  return Eigen::Vector2d(model_->span_start, model_->span_end);
}

std::size_t
LimbGraft::partCount() const
{
  return model_->decorations.size();
}

double
LimbGraft::maximumStretch() const
{
  return model_->max_stretch;
}

void
LimbGraft::generate(pcl::PointCloud<pcl::PointXYZL>& cloud) const
{
  std::vector<GraftPoint> points;
  model_->sample(parameters_.point_count, parameters_.seed, kOutputStreams, points);
  detail::LimbRandom noise(parameters_.seed, kNoiseStream);
  const double sigma = parameters_.noise * model_->mean_radius;
  cloud.clear();
  cloud.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const double x = noise.normal(), y = noise.normal(), z = noise.normal();
    cloud[i].getVector3fMap() = (points[i].position + sigma * Eigen::Vector3d(x, y, z)).cast<float>();
    cloud[i].label = points[i].label;
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
}

double
LimbGraft::labellingFloor(const pcl::PointCloud<pcl::PointXYZL>& cloud) const
{
  if (cloud.empty())
    return 0.;
  std::vector<GraftPoint> dense;
  model_->sample(std::min<std::size_t>(cloud.size() * parameters_.dense_factor, 20000000u), parameters_.seed,
                 kDenseStreams, dense);
  auto dense_cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  dense_cloud->resize(dense.size());
  for (std::size_t i = 0; i < dense.size(); ++i)
    (*dense_cloud)[i].getVector3fMap() = dense[i].position.cast<float>();
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(dense_cloud);

  std::vector<std::uint32_t> truth(cloud.size()), nearest(cloud.size(), 0);
  const long size = static_cast<long>(cloud.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < size; ++i)
  {
    truth[i] = cloud[i].label;
    pcl::PointXYZ q;
    q.getVector3fMap() = cloud[i].getVector3fMap();
    pcl::Indices index(1);
    std::vector<float> distance(1);
    if (pcl::isFinite(q) && tree.nearestKSearch(q, 1, index, distance) == 1)
      nearest[i] = dense[index[0]].label;
    else
      nearest[i] = truth[i];  // a non-finite point is no evidence either way
  }
  return evaluateLabels(truth, nearest).ER;
}
}  // namespace pcl_decoration
