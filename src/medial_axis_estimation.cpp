#include <pcl_decoration/cross_section_centring.h>
#include "detail/instantiate.h"
#include <pcl_decoration/l1_medial_skeleton.h>
#include <pcl_decoration/level_set_skeleton.h>
#include <pcl_decoration/medial_axis_estimation.h>

#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>

namespace pcl_decoration
{
namespace
{
using Clock = std::chrono::steady_clock;
/** A cloud that is not elongated is a short tube when its normals' smallest second moment is below
 *  this fraction of the middle one (measured on 1-2.5 R tubes: 0.01-0.03 plain; 0.17-0.30 with a
 *  band 0.15 R high, whose edges' walls face along the axis, 0.56 at 1 R; a sphere, a cube: about 1). */
constexpr double kShortTubeNormalRatio = 0.4;

double
secondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/** \brief Stable LSD radix sort of \a items by their keys (all at most \a max_key), 11 bits a pass. */
void
radixSortByKey(std::vector<std::pair<std::uint64_t, std::uint32_t>>& items, std::uint64_t max_key)
{
  constexpr int bits = 11;
  constexpr std::size_t digits = std::size_t(1) << bits;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> sorted(items.size());
  for (int shift = 0; shift < 64 && (max_key >> shift) > 0; shift += bits)
  {
    std::vector<std::size_t> start(digits + 1, 0);
    for (const auto& item : items)
      ++start[((item.first >> shift) & (digits - 1)) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    for (const auto& item : items)
      sorted[start[(item.first >> shift) & (digits - 1)]++] = item;
    items.swap(sorted);
  }
}

/** \brief Voxel keys of the points for a voxel size, sorted by (key, index): the key orders the voxels
 *  by their cell coordinates (x, y, z) lexicographically, at most 2^21 cells per axis. */
std::vector<std::pair<std::uint64_t, std::uint32_t>>
voxelKeys(const Eigen::Matrix3Xf& p, const Eigen::Vector3f& origin, float voxel)
{
  const Eigen::Array3Xf cells = ((p.colwise() - origin) / voxel).array().floor().min(2097151.f);
  const Eigen::Array3f extent = cells.rowwise().maxCoeff() + 1.f;
  const auto across = static_cast<std::uint64_t>(extent(1)), deep = static_cast<std::uint64_t>(extent(2));
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(p.cols());
  for (Eigen::Index i = 0; i < p.cols(); ++i)
    keys[i] = {(static_cast<std::uint64_t>(cells(0, i)) * across + static_cast<std::uint64_t>(cells(1, i))) * deep +
                   static_cast<std::uint64_t>(cells(2, i)),
               static_cast<std::uint32_t>(i)};
  radixSortByKey(keys, static_cast<std::uint64_t>(extent(0)) * across * deep - 1);  // built in index order: stable
  return keys;
}

std::size_t
occupiedVoxels(const std::vector<std::pair<std::uint64_t, std::uint32_t>>& keys)
{
  std::size_t count = keys.empty() ? 0 : 1;
  for (std::size_t i = 1; i < keys.size(); ++i)
    count += keys[i].first != keys[i - 1].first;
  return count;
}

/** \brief A voxel-evened copy of about \a target points: voxel centroids of a voxel size chosen so
 *  that about \a target voxels are occupied (of an evenly strided subset of at most 20 x target
 *  points); voxels with fewer than a fifth of the median occupancy (isolated strays) are dropped. */
pcl::PointCloud<pcl::PointXYZ>::Ptr
voxelEvenedCopy(const pcl::PointCloud<pcl::PointXYZ>& cloud, int target)
{
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / (20 * static_cast<std::size_t>(target)));
  const Eigen::Index n = static_cast<Eigen::Index>((cloud.size() + stride - 1) / stride);
  Eigen::Matrix3Xf p(3, n);
  for (Eigen::Index i = 0; i < n; ++i)
    p.col(i) = cloud[i * stride].getVector3fMap();
  const Eigen::Vector3f origin = p.rowwise().minCoeff();
  const float diagonal = (p.rowwise().maxCoeff() - origin).norm();
  // On a surface the occupied voxel count goes as 1 / voxel^2.
  float voxel = std::max(diagonal / std::sqrt(static_cast<float>(target)), diagonal / 2e6f);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys;
  for (int round = 0; round < 3; ++round)
  {
    keys = voxelKeys(p, origin, voxel);
    const float ratio = static_cast<float>(occupiedVoxels(keys)) / static_cast<float>(target);
    if (round == 2 || std::abs(ratio - 1.f) < 0.15f)
      break;
    voxel = std::max(voxel * std::sqrt(ratio), diagonal / 2e6f);
  }
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // [begin, end) of each voxel in keys
  for (std::size_t i = 0; i < keys.size();)
  {
    std::size_t j = i;
    while (j < keys.size() && keys[j].first == keys[i].first)
      ++j;
    runs.emplace_back(i, j);
    i = j;
  }
  std::vector<std::size_t> occupancy;
  for (const auto& run : runs)
    occupancy.push_back(run.second - run.first);
  std::nth_element(occupancy.begin(), occupancy.begin() + occupancy.size() / 2, occupancy.end());
  const std::size_t minimum = std::max<std::size_t>(1, occupancy[occupancy.size() / 2] / 5);
  pcl::PointCloud<pcl::PointXYZ>::Ptr evened(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& run : runs)
  {
    if (run.second - run.first < minimum)
      continue;
    // Summed in double: exact for the few float points of a voxel, so the centroid does not
    // depend on the points' order.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = run.first; k < run.second; ++k)
      sum += p.col(keys[k].second).cast<double>();
    const Eigen::Vector3f centroid = (sum / static_cast<double>(run.second - run.first)).cast<float>();
    evened->push_back(pcl::PointXYZ(centroid.x(), centroid.y(), centroid.z()));
  }
  return evened;
}

/** \brief The axis direction of a tube from its surface normals, which all lie across its axis: the
 *  eigenvector of the smallest eigenvalue of the normals' second moment (the normals are those of
 *  the plane fitted to each point's kTubeNormalNeighbours nearest, on the voxel-evened copy).
 *  \a ratio is that eigenvalue over the middle one: near 0 for a tube of any length, near 1 for a
 *  sphere, a cube or a blob, whose normals point every way. */
Eigen::Vector3f
tubeDirection(const pcl::PointCloud<pcl::PointXYZ>::Ptr& evened, double& ratio)
{
  constexpr int kTubeNormalNeighbours = 16;
  ratio = 1.;
  if (evened->size() <= static_cast<std::size_t>(kTubeNormalNeighbours))
    return Eigen::Vector3f::UnitX();
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(evened);
  const Eigen::Matrix3Xf q = evened->getMatrixXfMap(3, 4, 0);
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  pcl::Indices nearest;
  std::vector<float> distances;
  for (std::size_t i = 0; i < evened->size(); ++i)
  {
    tree.nearestKSearch(static_cast<pcl::index_t>(i), kTubeNormalNeighbours, nearest, distances);
    Eigen::Matrix3Xd local(3, static_cast<Eigen::Index>(nearest.size()));
    for (std::size_t k = 0; k < nearest.size(); ++k)
      local.col(static_cast<Eigen::Index>(k)) = q.col(nearest[k]).cast<double>();
    local.colwise() -= local.rowwise().mean();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> plane(local * local.transpose());
    const Eigen::Vector3d normal = plane.eigenvectors().col(0);
    if (normal.allFinite())
      moment += normal * normal.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(moment);
  const Eigen::Vector3d mu = eig.eigenvalues();  // ascending
  if (mu(1) > 0.)
    ratio = mu(0) / mu(1);
  return eig.eigenvectors().col(0).cast<float>();
}

/** \brief The principal axis of the cloud as one branch, between the projection's percentiles. */
MedialBranch
principalAxisBranch(const Eigen::Matrix3Xf& p, const Eigen::Vector3f& direction, float percentile)
{
  std::vector<float> s(p.cols());
  Eigen::Map<Eigen::VectorXf>(s.data(), p.cols()) = p.transpose() * direction;
  const std::size_t k_lo = static_cast<std::size_t>((1.f - percentile) * static_cast<float>(s.size() - 1));
  const std::size_t k_hi = static_cast<std::size_t>(percentile * static_cast<float>(s.size() - 1));
  std::nth_element(s.begin(), s.begin() + k_lo, s.end());
  const float lo = s[k_lo];
  std::nth_element(s.begin(), s.begin() + k_hi, s.end());
  const float hi = s[k_hi];
  MedialBranch branch;
  for (int k = 0; k <= 16; ++k)
    branch.points.push_back((lo + (hi - lo) * static_cast<float>(k) / 16.f) * direction);
  return branch;
}

/** \brief An axis branch as AxisPoints: resampled every \a step, with frames, radius and arc length. */
pcl::PointCloud<AxisPoint>
toAxisCloud(const MedialBranch& branch, float step, int frame_neighbours)
{
  const MedialBranch resampled = resampleBranch(branch, step);
  std::vector<Eigen::Vector3f> tangents, normals, binormals;
  computeAxisFrames(resampled.points, frame_neighbours, tangents, normals, binormals);
  const Eigen::VectorXf arc = arcLengths(resampled.points);
  pcl::PointCloud<AxisPoint> cloud;
  cloud.resize(resampled.points.size());
  for (std::size_t i = 0; i < resampled.points.size(); ++i)
  {
    AxisPoint& sample = cloud[i];
    sample.getVector3fMap() = resampled.points[i];
    Eigen::Map<Eigen::Vector3f>(sample.tangent) = tangents[i];
    Eigen::Map<Eigen::Vector3f>(sample.normal) = normals[i];
    Eigen::Map<Eigen::Vector3f>(sample.binormal) = binormals[i];
    sample.radius = resampled.radii.empty() ? 0.f : resampled.radii[i];
    sample.arc_length = arc(i);
  }
  return cloud;
}

}  // namespace

/** Upper bounds too: a huge count would allocate or loop without end (2^31 centring passes), an
 *  infinite length has no meaning. */
ParameterTable<MedialAxisParameters>
parameterFields(const MedialAxisParameters*)
{
  using P = MedialAxisParameters;
  using M = MedialAxisMethod;
  return {
      choiceField<P, M>("method", "method", "M", &P::method,
                        {{"centred", M::Centred}, {"l1", M::L1Skeleton}, {"pca", M::PcaCentred}},
                        "l1: the paper's L1 skeleton; centred: the skeleton, then cross-section\n"
                        "centring; pca: centring from the principal axis"),
      numberField("step", "step", "S", &P::step, finiteIn(atLeast(0)), "arc length between axis samples", "0.1 R"),
      numberField("frame_neighbours", "frame-neighbours", "K", &P::frame_neighbours, between(1, 1000),
                  "normals averaged for N_i"),
      numberField("working_point_count", "working-points", "N", &P::working_point_count, between(100, 1e7),
                  "voxel-evened copy for the skeleton"),
      numberField("min_elongation", "min-elongation", "E", &P::min_elongation, atLeast(1),
                  "smallest ratio of the two largest PCA eigenvalues"),
      numberField("sample_count", "samples", "N", &P::sample_count, between(10, 1e5), "skeleton samples"),
      numberField("repulsion", "repulsion", "MU", &P::repulsion, between(0, 0.5, false, true),
                  "skeleton repulsion, in [0, 0.5)"),
      numberField("initial_neighbourhood", "h0", "H", &P::initial_neighbourhood, finiteIn(atLeast(0)),
                  "skeleton initial neighbourhood", "2 d_bb / cbrt |Q|"),
      numberField("neighbourhood_growth", "growth", "G", &P::neighbourhood_growth, finiteIn(above(0)),
                  "h growth per stage, a fraction of h0"),
      numberField("linearity", "linearity", "S", &P::linearity, between(0, 1, true), "sigma of a sample on a curve"),
      numberField("linear_fraction", "linear-fraction", "F", &P::linear_fraction, between(0, 1, true),
                  "fraction of linear samples that stops the skeleton"),
      numberField("max_stages", "max-stages", "N", &P::max_stages, between(1, 1000), "skeleton stages at most"),
      numberField("max_iterations", "max-iterations", "N", &P::max_iterations, between(1, 1000),
                  "skeleton iterations per stage at most"),
      numberField("convergence_tolerance", "tolerance", "T", &P::convergence_tolerance, above(0),
                  "a stage ends when no sample moves T h0"),
      numberField("twig_length", "twig-length", "L", &P::twig_length, finiteIn(atLeast(0)),
                  "skeleton twigs pruned at forks", "2 R"),
      numberField("centring_passes", "centring-passes", "N", &P::centring_passes, between(0, 100),
                  "cross-section centring passes"),
      numberField("slab_thickness", "slab", "T", &P::slab_thickness, finiteIn(atLeast(0)), "centring slab thickness",
                  "0.5 R, a short limb's length / 8;\nat least the axis length * 100 / N"),
      numberField("smoothing_bandwidth", "bandwidth", "B", &P::smoothing_bandwidth, finiteIn(atLeast(0)),
                  "smoothing of the centres along the axis", "R"),
      numberField("end_percentile", "end-percentile", "P", &P::end_percentile, between(0.5, 1, true),
                  "percentile of the projection the free ends reach"),
      numberField("trim_threshold", "trim", "T", &P::trim_threshold, above(0),
                  "circle-fit trimming, robust deviations"),
      switchField<P>("angular_weighting", "no-angular-weighting", &P::angular_weighting, false,
                     "fit the sections without inverse angular density weights"),
      numberField("fork_margin", "fork-margin", "L", &P::fork_margin, finiteIn(atLeast(0)),
                  "length next to a fork left unrefined", "2 R")};
}

namespace
{
std::string
describe(const char* what, double value)
{
  std::ostringstream line;
  line << what << value;
  return line.str();
}
/** \brief The limb's shape from its second moments: whether \a p is elongated, and the direction
 *  its axis runs (the principal direction; a short tube's from its normals, on the evened copy it
 *  leaves in \a evened), pointing to the positive side of its largest coordinate. False, with
 *  \a error, for a cloud that has no limb axis (coincident points, a plane, a blob). */
bool
limbShape(const pcl::PointCloud<pcl::PointXYZ>& cloud, const Eigen::Matrix3Xf& p,
          const MedialAxisParameters& parameters, bool& elongated, Eigen::Vector3f& direction,
          pcl::PointCloud<pcl::PointXYZ>::Ptr& evened, MedialAxisStatistics& statistics, std::string& error)
{
  // Squared distances must fit a float (3.4e38): far beyond any scan in any unit.
  const float extent = (p.rowwise().maxCoeff() - p.rowwise().minCoeff()).maxCoeff();
  if (!(extent <= 1e15f))
  {
    error = describe("the cloud's extent is too large for single-precision distances: ", extent);
    return false;
  }
  // Second moments in double, a block of columns at a time (a whole double copy of a large cloud
  // would cost more in fresh pages than the sums themselves).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (Eigen::Index first = 0; first < p.cols(); first += 4096)
  {
    const Eigen::Matrix3Xd block = p.middleCols(first, std::min<Eigen::Index>(4096, p.cols() - first)).cast<double>();
    covariance.noalias() += block * block.transpose();
  }
  covariance /= static_cast<double>(p.cols());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
  if (!(lambda(2) > 0.))
  {
    error = "all points coincide";
    return false;
  }
  if (lambda(0) < 1e-4 * lambda(1))
  {
    error = "the cloud is planar: no tube around an axis";
    return false;
  }
  // A limb up to about 3 radii long is not elongated (an open tube of length L and radius R:
  // eigenvalues L^2 / 12 and R^2 / 2; 3 R measured 1.3), but its normals still say where its axis runs.
  elongated = lambda(2) >= parameters.min_elongation * lambda(1);
  direction = eig.eigenvectors().col(2).cast<float>();
  if (!elongated)
  {
    evened = voxelEvenedCopy(cloud, parameters.working_point_count);
    double ratio;
    direction = tubeDirection(evened, ratio);
    if (!(ratio < kShortTubeNormalRatio))
    {
      error = describe("the cloud is neither elongated nor a short tube (a sphere or blob has no limb axis): "
                       "eigenvalue ratio ",
                       lambda(2) / lambda(1)) +
              describe(", normals' ratio ", ratio);
      return false;
    }
    statistics.short_limb = true;
    statistics.working_points = evened->size();
  }
  Eigen::Index largest;
  direction.cwiseAbs().maxCoeff(&largest);
  if (direction(largest) < 0.f)
    direction = -direction;
  return true;
}

/** \brief The branches of an elongated cloud's skeleton (L1MedialSkeleton on the evened copy it
 *  leaves in \a evened), or, for a cloud that forks, its limbs from the level sets
 *  (LevelSetSkeleton); none where the skeleton found nothing usable (the caller then starts from
 *  the principal axis). False, with \a error, only where the method is the pure L1 skeleton. */
bool
skeletonBranches(const pcl::PointCloud<pcl::PointXYZ>& cloud, const MedialAxisParameters& parameters,
                 const pcl::search::Search<pcl::PointXYZ>::Ptr& search, pcl::PointCloud<pcl::PointXYZ>::Ptr& evened,
                 std::vector<MedialBranch>& axis, MedialAxisStatistics& statistics, std::string& error)
{
  evened = voxelEvenedCopy(cloud, parameters.working_point_count);
  statistics.working_points = evened->size();
  L1MedialSkeleton skeleton;
  skeleton.setInputCloud(evened);
  skeleton.setSearchMethod(search);
  skeleton.setParameters(parameters);
  const bool found = skeleton.compute(axis);
  statistics.samples = skeleton.getSamples().size();
  statistics.stages = skeleton.getStageCount();
  statistics.iterations = skeleton.getIterationCount();
  float longest = 0.f;
  for (const MedialBranch& branch : axis)
    longest = std::max(longest, branch.length());
  if (!found || !(longest > skeleton.getSkeletonRadius()))
  {
    axis.clear();
    if (parameters.method == MedialAxisMethod::L1Skeleton)
    {
      error = "the L1-medial skeleton found no branch";
      return false;
    }
    statistics.pca_fallback = true;
  }
  // A forked cloud (a Y): its limbs from the level sets of the geodesic distance instead, where
  // the skeleton's samples contract into the junction (docs/design.md §6.9).
  if (parameters.method == MedialAxisMethod::Centred)
  {
    LevelSetSkeleton level_sets;
    level_sets.setInputCloud(evened);
    level_sets.setSearchMethod(search);
    level_sets.setTwigLength(parameters.twig_length);
    std::vector<MedialBranch> limbs;
    if (level_sets.compute(limbs))
    {
      axis = std::move(limbs);
      statistics.limbs = axis.size();
      statistics.pca_fallback = false;
    }
  }
  return true;
}

/** \brief Centres the branches of \a axis over every point of \a cloud (for the pure L1 axis
 *  only its radii and the extension to the ends). False, with \a error, where too few of the
 *  cross-sections are tube-like. */
bool
centreBranches(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const MedialAxisParameters& parameters,
               std::vector<MedialBranch>& axis, MedialAxisStatistics& statistics, std::string& error)
{
  const Clock::time_point start = Clock::now();
  CrossSectionCentring centring;
  centring.setInputCloud(cloud);
  MedialAxisParameters centring_parameters = parameters;
  if (parameters.method == MedialAxisMethod::L1Skeleton)
    centring_parameters.centring_passes = 0;
  // A short limb's default slabs are an eighth of it (0.5 R would leave too few fitted slabs
  // between its free ends).
  if (!(parameters.slab_thickness > 0.f) && statistics.short_limb)
    centring_parameters.slab_thickness = axis.front().length() / 8.f;
  centring.setParameters(centring_parameters);
  const bool centred = centring.compute(axis);
  statistics.centring_passes = centring.getPassCount();
  statistics.centring_seconds = secondsSince(start);
  statistics.radius = centring.getMeanRadius();
  statistics.valid_slab_fraction = centring.getValidSlabFraction();
  if (!centred)
    error = describe("no tube-like cross-sections around the axis: fraction of valid slabs ",
                     centring.getValidSlabFraction());
  return centred;
}

/** \brief The centred branches as axis clouds, each oriented along \a direction and sampled at
 *  the step (given, or 0.1 R); \a principal the longest. False, with \a error, where the longest
 *  is shorter than 2 radii (1 for a short limb). */
bool
sampleBranches(std::vector<MedialBranch>& axis, const Eigen::Vector3f& direction,
               const MedialAxisParameters& parameters, const MedialAxisStatistics& statistics,
               std::vector<pcl::PointCloud<AxisPoint>>& branches, int& principal, std::string& error)
{
  const float radius = statistics.radius;
  float longest = 0.f;
  for (std::size_t b = 0; b < axis.size(); ++b)
    if (axis[b].length() > longest)
    {
      longest = axis[b].length();
      principal = static_cast<int>(b);
    }
  // An elongated cloud's axis spans 2 radii at least; a short tube's (its normals vouch for it) one.
  const float shortest = statistics.short_limb ? 1.f : 2.f;
  if (!(longest >= shortest * radius))
  {
    error = describe(statistics.short_limb ? "the axis is shorter than 1 radius: length / radius "
                                           : "the axis is shorter than 2 radii: length / radius ",
                     longest / radius);
    principal = -1;
    return false;
  }
  // A step of at least 1e-5 of the longest branch (at most 10^5 samples): a tiny given step, or the
  // default's 0.1 R of a cloud almost on a line, would ask for more samples than memory holds.
  const float step = std::max(parameters.step > 0.f ? parameters.step : 0.1f * radius, 1e-5f * longest);
  for (MedialBranch& branch : axis)
  {
    if ((branch.points.back() - branch.points.front()).dot(direction) < 0.f)
    {
      std::reverse(branch.points.begin(), branch.points.end());
      std::reverse(branch.radii.begin(), branch.radii.end());
      std::swap(branch.start_at_fork, branch.end_at_fork);
    }
    branches.push_back(toAxisCloud(branch, step, parameters.frame_neighbours));
  }
  return true;
}
}  // namespace

namespace detail
{
bool
estimateMedialAxis(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const MedialAxisParameters& parameters,
                   const pcl::search::Search<pcl::PointXYZ>::Ptr& search,
                   std::vector<pcl::PointCloud<AxisPoint>>& branches, int& principal, MedialAxisStatistics& statistics,
                   std::string& error)
{
  const Clock::time_point start = Clock::now();
  branches.clear();
  principal = -1;
  statistics = MedialAxisStatistics();
  statistics.points = cloud->size();
  error = firstOutOfRange(parameters);
  if (!error.empty())
    return false;
  if (cloud->size() < 10)
  {
    error = describe("fewer than 10 finite points: ", static_cast<double>(cloud->size()));
    return false;
  }
  const Eigen::Matrix3Xf p = cloud->getMatrixXfMap(3, 4, 0);
  bool elongated = false;
  Eigen::Vector3f direction;
  pcl::PointCloud<pcl::PointXYZ>::Ptr evened;
  if (!limbShape(*cloud, p, parameters, elongated, direction, evened, statistics, error))
    return false;
  // The skeleton, or the principal axis; then the centring, and the samples.
  std::vector<MedialBranch> axis;
  if (parameters.method != MedialAxisMethod::PcaCentred && elongated)
  {
    if (!skeletonBranches(*cloud, parameters, search, evened, axis, statistics, error))
      return false;
    statistics.skeleton_seconds = secondsSince(start);
  }
  if (axis.empty())
    axis.push_back(principalAxisBranch(p, direction, parameters.end_percentile));
  if (!centreBranches(cloud, parameters, axis, statistics, error) ||
      !sampleBranches(axis, direction, parameters, statistics, branches, principal, error))
    return false;
  statistics.total_seconds = secondsSince(start);
  return true;
}
}  // namespace detail
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::MedialAxisEstimation)
