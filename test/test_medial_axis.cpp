// Tests of MedialAxisEstimation (paper §3.1, docs/design.md §2): accuracy against the true centreline of
// synthetic limbs, frames, branches, scale freedom, determinism and bad input.
#include <pcl_decoration/medial_axis_estimation.h>
#include <pcl_decoration/synthetic_limb.h>

#include <gtest/gtest.h>

#include "test_support.h"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <random>

namespace
{
using pcl_decoration::AxisPoint;
using pcl_decoration::MedialAxisEstimation;
using pcl_decoration::MedialAxisMethod;
using AxisCloud = pcl::PointCloud<AxisPoint>;

/** \brief Distance from \a p to the polyline \a line, and the arc length of the foot point. */
std::pair<double, double>
distanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& line)
{
  double best = std::numeric_limits<double>::max(), best_s = 0., s = 0.;
  for (std::size_t k = 0; k + 1 < line.size(); ++k)
  {
    const Eigen::Vector3d d = line[k + 1] - line[k];
    const double len = d.norm();
    const double t = len > 0. ? std::clamp((p - line[k]).dot(d) / (len * len), 0., 1.) : 0.;
    const double dist = (p - (line[k] + t * d)).norm();
    if (dist < best)
    {
      best = dist;
      best_s = s + t * len;
    }
    s += len;
  }
  return {best, best_s};
}

/** \brief Figures of an estimated axis against a true centreline. */
struct AxisFigures
{
  double mean = 0., max = 0.;    // distance to the true centreline, in mean radii
  double coverage = 0.;          // fraction of the true length covered
  double max_turn_degrees = 0.;  // largest rotation between consecutive frames
  double radius_error = 0.;      // mean |radius - true radius| / true mean radius
  std::size_t samples = 0;
};

AxisFigures
measure(const AxisCloud& axis, const std::vector<Eigen::Vector3d>& truth, const std::vector<double>& true_radius,
        double mean_radius)
{
  AxisFigures f;
  f.samples = axis.size();
  if (axis.empty())
    return f;
  double true_length = 0.;
  for (std::size_t k = 1; k < truth.size(); ++k)
    true_length += (truth[k] - truth[k - 1]).norm();
  double s_min = std::numeric_limits<double>::max(), s_max = -s_min;
  for (std::size_t i = 0; i < axis.size(); ++i)
  {
    const auto [d, s] = distanceToPolyline(axis[i].getVector3fMap().cast<double>(), truth);
    f.mean += d;
    f.max = std::max(f.max, d);
    s_min = std::min(s_min, s);
    s_max = std::max(s_max, s);
    const std::size_t k =
        std::min(truth.size() - 1, static_cast<std::size_t>(s / true_length * (truth.size() - 1) + 0.5));
    f.radius_error += std::abs(axis[i].radius - true_radius[k]);
    if (i > 0)
    {
      Eigen::Matrix3d a, b;
      a << Eigen::Map<const Eigen::Vector3f>(axis[i - 1].tangent).cast<double>(),
          Eigen::Map<const Eigen::Vector3f>(axis[i - 1].normal).cast<double>(),
          Eigen::Map<const Eigen::Vector3f>(axis[i - 1].binormal).cast<double>();
      b << Eigen::Map<const Eigen::Vector3f>(axis[i].tangent).cast<double>(),
          Eigen::Map<const Eigen::Vector3f>(axis[i].normal).cast<double>(),
          Eigen::Map<const Eigen::Vector3f>(axis[i].binormal).cast<double>();
      const double angle = Eigen::AngleAxisd(Eigen::Matrix3d(a.transpose() * b)).angle();
      f.max_turn_degrees = std::max(f.max_turn_degrees, angle * 180. / M_PI);
    }
  }
  f.mean /= static_cast<double>(axis.size()) * mean_radius;
  f.max /= mean_radius;
  f.radius_error /= static_cast<double>(axis.size()) * mean_radius;
  f.coverage = (s_max - s_min) / true_length;
  return f;
}

/** \brief A straight tube of radius \a r from \a a to \a b, points uniform on its side (seeded). */
void
addTube(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, std::size_t count, double noise,
        std::mt19937& rng, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  const Eigen::Vector3d t = (b - a).normalized();
  const Eigen::Vector3d n = t.unitOrthogonal(), m = t.cross(n);
  std::uniform_real_distribution<double> unit(0., 1.);
  std::normal_distribution<double> gauss(0., noise);
  for (std::size_t i = 0; i < count; ++i)
  {
    const double s = unit(rng), theta = 2. * M_PI * unit(rng);
    const Eigen::Vector3d p = a + s * (b - a) + (r + gauss(rng)) * (std::cos(theta) * n + std::sin(theta) * m);
    cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
}

/** \brief A generator limb and its true centreline. */
struct Limb
{
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZL>};
  std::vector<Eigen::Vector3d> truth;
  std::vector<double> radius;
  double mean_radius = 0.;
};

Limb
makeLimb(pcl_decoration::SyntheticLimbParameters parameters)
{
  parameters.point_count = pcl_decoration_test::sanitizedPointCount(parameters.point_count);
  Limb limb;
  const pcl_decoration::SyntheticLimb generator(parameters);
  generator.generate(*limb.cloud);
  AxisCloud centreline;
  generator.centreline(centreline);
  for (const AxisPoint& c : centreline)
  {
    limb.truth.push_back(c.getVector3fMap().cast<double>());
    limb.radius.push_back(c.radius);
  }
  limb.mean_radius = generator.meanRadius();
  return limb;
}

/** \brief The test conditions of the issue: 1 % noise, 0.5 % strays, one-sided density, decorations. */
pcl_decoration::SyntheticLimbParameters
hardConditions(const std::string& preset, const std::string& units, std::uint32_t seed)
{
  pcl_decoration::SyntheticLimbParameters parameters = pcl_decoration::SyntheticLimbParameters::preset(preset);
  parameters.units = units;
  parameters.noise = 0.01;
  parameters.stray_fraction = 0.005;
  parameters.density_variation = std::max(parameters.density_variation, 0.5);
  parameters.seed = seed;
  return parameters;
}

AxisCloud
runAxis(const pcl::PointCloud<pcl::PointXYZL>::Ptr& cloud, MedialAxisMethod method,
        MedialAxisEstimation<pcl::PointXYZL>* estimator = nullptr)
{
  MedialAxisEstimation<pcl::PointXYZL> local;
  MedialAxisEstimation<pcl::PointXYZL>& mae = estimator ? *estimator : local;
  mae.setInputCloud(cloud);
  pcl_decoration::MedialAxisParameters parameters = mae.getParameters();
  parameters.method = method;
  mae.setParameters(parameters);
  AxisCloud axis;
  mae.compute(axis);
  return axis;
}

void
printFigures(const std::string& name, const AxisFigures& f)
{
  std::printf("  %-34s samples %4zu  mean %.4f R  max %.4f R  coverage %.3f  max turn %5.2f deg  radius err %.4f R\n",
              name.c_str(), f.samples, f.mean, f.max, f.coverage, f.max_turn_degrees, f.radius_error);
}

struct Case
{
  const char* preset;
  const char* units;
  double bend;     // < 0: keep the preset's
  double ellipse;  // < 0: keep the preset's
};
}  // namespace

// The accuracy bars of the issue on generator limbs in cm, mm and m: bent, straight, elliptic,
// decorated, with noise, strays and one-sided density; the pure L1 axis printed beside.
TEST(MedialAxis, AccuracyOnGeneratorLimbs)
{
  // Under the sanitizers the first three (cm, mm and m) only.
  const std::vector<Case> cases = pcl_decoration_test::sweepCases<Case>({{"arm", "cm", -1., -1.},
                                                                         {"arm", "mm", 0., -1.},
                                                                         {"thin_bands", "m", -1., -1.},
                                                                         {"beads", "mm", 0.6, -1.},
                                                                         {"elliptic", "cm", -1., -1.},
                                                                         {"elliptic", "m", 0., 0.6},
                                                                         {"plain", "mm", 1.0, -1.}},
                                                                        3);
  std::uint32_t seed = 11;
  for (const Case& c : cases)
  {
    pcl_decoration::SyntheticLimbParameters parameters = hardConditions(c.preset, c.units, seed++);
    if (c.bend >= 0.)
      parameters.bend = c.bend;
    if (c.ellipse >= 0.)
      parameters.ellipse_ratio = c.ellipse;
    const Limb limb = makeLimb(parameters);
    const std::string name = std::string(c.preset) + " " + c.units + " bend " +
                             std::to_string(parameters.bend).substr(0, 4) + " ellipse " +
                             std::to_string(parameters.ellipse_ratio).substr(0, 4);
    const AxisFigures centred =
        measure(runAxis(limb.cloud, MedialAxisMethod::Centred), limb.truth, limb.radius, limb.mean_radius);
    const AxisFigures l1 =
        measure(runAxis(limb.cloud, MedialAxisMethod::L1Skeleton), limb.truth, limb.radius, limb.mean_radius);
    std::printf("%s\n", name.c_str());
    printFigures("default (L1 + centring)", centred);
    printFigures("pure L1 (paper)", l1);
    EXPECT_LE(centred.mean, 0.04) << name;
    EXPECT_LE(centred.max, 0.15) << name;
    EXPECT_GE(centred.coverage, 0.95) << name;
    EXPECT_LE(centred.max_turn_degrees, 20.) << name;
    EXPECT_LE(centred.radius_error, 0.05) << name;
  }
}

// The principal-axis start reaches the same bars on a bent limb.
TEST(MedialAxis, PcaStartOnBentLimb)
{
  pcl_decoration::SyntheticLimbParameters parameters = hardConditions("arm", "cm", 5);
  const Limb limb = makeLimb(parameters);
  const AxisFigures f =
      measure(runAxis(limb.cloud, MedialAxisMethod::PcaCentred), limb.truth, limb.radius, limb.mean_radius);
  printFigures("PCA + centring, arm cm", f);
  EXPECT_LE(f.mean, 0.04);
  EXPECT_LE(f.max, 0.15);
  EXPECT_GE(f.coverage, 0.95);
  EXPECT_LE(f.max_turn_degrees, 20.);
}

// A limb 1.5-3 R long is not elongated (an open tube's eigenvalues L^2 / 12 and R^2 / 2): the
// axis runs along the direction all its normals lie across, centred in slabs an eighth of its length.
TEST(MedialAxis, ShortLimbAxisFromTheNormals)
{
  std::uint32_t seed = 41;
  for (const double length : {1.5, 2., 3.})
    for (const bool band : {false, true})
    {
      pcl_decoration::SyntheticLimbParameters parameters = hardConditions("plain", "cm", seed++);
      parameters.length = length;
      parameters.bend = 0.;
      parameters.stray_fraction = 0.;
      if (band)
      {
        pcl_decoration::BandDecoration ring;
        ring.width = 0.4;
        ring.height = 0.15;
        ring.bevel = 0.05;
        parameters.bands = {ring};
      }
      const std::string name = "length " + std::to_string(length).substr(0, 3) + (band ? " R, a band" : " R");
      const Limb limb = makeLimb(parameters);
      MedialAxisEstimation<pcl::PointXYZL> mae;
      const AxisFigures f =
          measure(runAxis(limb.cloud, MedialAxisMethod::Centred, &mae), limb.truth, limb.radius, limb.mean_radius);
      printFigures(name, f);
      ASSERT_TRUE(mae.getErrorMessage().empty()) << name << ": " << mae.getErrorMessage();
      EXPECT_TRUE(mae.getStatistics().short_limb) << name;
      EXPECT_LE(f.mean, 0.04) << name;
      EXPECT_LE(f.max, 0.15) << name;
      EXPECT_GE(f.coverage, 0.9) << name;
      // The band's 0.15 R over 40 % of the length lifts the measured radius (plain: 0.004-0.006).
      EXPECT_LE(f.radius_error, band ? 0.06 : 0.02) << name;
    }
  // An elongated limb takes the skeleton's way.
  MedialAxisEstimation<pcl::PointXYZL> mae;
  runAxis(makeLimb(hardConditions("arm", "cm", 47)).cloud, MedialAxisMethod::Centred, &mae);
  EXPECT_FALSE(mae.getStatistics().short_limb);
}

// Samples are equally spaced (the step), arc lengths add up, frames are orthonormal and B = N x T.
TEST(MedialAxis, SamplesAndFrames)
{
  const Limb limb = makeLimb(hardConditions("arm", "cm", 3));
  MedialAxisEstimation<pcl::PointXYZL> mae;
  const float step = static_cast<float>(0.2 * limb.mean_radius);
  pcl_decoration::MedialAxisParameters parameters;
  parameters.step = step;
  mae.setParameters(parameters);
  const AxisCloud axis = runAxis(limb.cloud, MedialAxisMethod::Centred, &mae);
  ASSERT_GT(axis.size(), 10u);
  for (std::size_t i = 0; i < axis.size(); ++i)
  {
    const Eigen::Vector3f t(axis[i].tangent), n(axis[i].normal), b(axis[i].binormal);
    EXPECT_NEAR(t.norm(), 1.f, 1e-4f);
    EXPECT_NEAR(n.norm(), 1.f, 1e-4f);
    EXPECT_NEAR(t.dot(n), 0.f, 1e-4f);
    EXPECT_LT((b - n.cross(t)).norm(), 1e-4f);
    EXPECT_GT(axis[i].radius, 0.5 * limb.mean_radius);
    if (i > 0)
    {
      const float gap = (axis[i].getVector3fMap() - axis[i - 1].getVector3fMap()).norm();
      EXPECT_NEAR(gap, step, 0.1f * step);
      EXPECT_NEAR(axis[i].arc_length - axis[i - 1].arc_length, gap, 1e-3f * step);
      // The tangent follows the polyline.
      EXPECT_GT(t.dot((axis[i].getVector3fMap() - axis[i - 1].getVector3fMap()).normalized()), 0.99f);
    }
  }
  EXPECT_FLOAT_EQ(axis[0].arc_length, 0.f);
}

// Same input, same output, whatever the thread count (the parallel loops are independent per sample).
TEST(MedialAxis, Deterministic)
{
  const Limb limb = makeLimb(hardConditions("beads", "mm", 7));
  const AxisCloud a = runAxis(limb.cloud, MedialAxisMethod::Centred);
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(threads > 1 ? 1 : 2);
#endif
  const AxisCloud b = runAxis(limb.cloud, MedialAxisMethod::Centred);
#ifdef _OPENMP
  omp_set_num_threads(threads);
#endif
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(a[i].getVector3fMap(), b[i].getVector3fMap());
    EXPECT_EQ(a[i].radius, b[i].radius);
  }
}

// The same limb in m and in mm gives the same axis up to the scale (defaults derive from the cloud).
TEST(MedialAxis, ScaleFree)
{
  pcl_decoration::SyntheticLimbParameters parameters = hardConditions("arm", "m", 9);
  const Limb metres = makeLimb(parameters);
  parameters.units = "mm";
  const Limb millimetres = makeLimb(parameters);
  const AxisCloud a = runAxis(metres.cloud, MedialAxisMethod::Centred);
  const AxisCloud b = runAxis(millimetres.cloud, MedialAxisMethod::Centred);
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_LT((a[i].getVector3fMap() * 1000.f - b[i].getVector3fMap()).norm(), 0.01 * millimetres.mean_radius);
}

// Indices select the points used; non-finite points are skipped.
TEST(MedialAxis, IndicesAndNaN)
{
  const Limb limb = makeLimb(hardConditions("plain", "cm", 4));
  pcl::PointCloud<pcl::PointXYZL>::Ptr padded(new pcl::PointCloud<pcl::PointXYZL>(*limb.cloud));
  pcl::IndicesPtr indices(new pcl::Indices);
  for (std::size_t i = 0; i < limb.cloud->size(); ++i)
    indices->push_back(static_cast<int>(i));
  pcl::PointXYZL nan;
  nan.x = nan.y = nan.z = std::numeric_limits<float>::quiet_NaN();
  for (int k = 0; k < 1000; ++k)
  {
    padded->push_back(nan);
    pcl::PointXYZL far = (*limb.cloud)[k];
    far.x += 1000.f;  // not in the indices
    padded->push_back(far);
  }
  MedialAxisEstimation<pcl::PointXYZL> mae;
  mae.setInputCloud(padded);
  mae.setIndices(indices);
  AxisCloud axis;
  mae.compute(axis);
  const AxisFigures f = measure(axis, limb.truth, limb.radius, limb.mean_radius);
  EXPECT_LE(f.mean, 0.04);
  EXPECT_GE(f.coverage, 0.95);
}

// A Y of tubes: three branches, the longest named principal, each centred away from the fork.
TEST(MedialAxis, BranchesOfAY)
{
  const double r = 2.0;
  const Eigen::Vector3d fork(0., 0., 0.), stem_end(0., 0., -12. * r);
  const Eigen::Vector3d arm1 = fork + 7. * r * Eigen::Vector3d(std::sin(0.6), 0., std::cos(0.6));
  const Eigen::Vector3d arm2 = fork + 7. * r * Eigen::Vector3d(-std::sin(0.6), 0., std::cos(0.6));
  std::mt19937 rng(42);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::PointXYZ> raw;
  addTube(stem_end, fork, r, 50000, 0.01 * r, rng, raw);
  addTube(fork, arm1, r, 30000, 0.01 * r, rng, raw);
  addTube(fork, arm2, r, 30000, 0.01 * r, rng, raw);
  // Drop the points inside another tube (the union's surface).
  const std::vector<std::vector<Eigen::Vector3d>> segments{{stem_end, fork}, {fork, arm1}, {fork, arm2}};
  for (const pcl::PointXYZ& point : raw)
  {
    int inside = 0;
    for (const auto& segment : segments)
      inside += distanceToPolyline(point.getVector3fMap().cast<double>(), segment).first < 0.97 * r;
    if (inside == 0)
      cloud->push_back(point);
  }
  MedialAxisEstimation<pcl::PointXYZ> mae;
  mae.setInputCloud(cloud);
  AxisCloud axis;
  mae.compute(axis);
  const auto& branches = mae.getBranches();
  ASSERT_EQ(branches.size(), 3u);
  ASSERT_GE(mae.getPrincipalBranch(), 0);
  EXPECT_EQ(axis.size(), branches[mae.getPrincipalBranch()].size());
  for (const AxisCloud& branch : branches)
    EXPECT_LE(branch.back().arc_length, axis.back().arc_length);
  // The principal branch is the stem (away from the fork); every branch lies on its true segment
  // away from the fork.
  EXPECT_GE(axis.back().arc_length, 11. * r);
  for (const AxisPoint& c : axis)
    if ((c.getVector3fMap().cast<double>() - fork).norm() > 3. * r)
      EXPECT_LT(distanceToPolyline(c.getVector3fMap().cast<double>(), segments[0]).first, 0.1 * r);
  for (const AxisCloud& branch : branches)
  {
    double worst = 0., sum = 0.;
    int count = 0;
    for (const AxisPoint& c : branch)
    {
      const Eigen::Vector3d p = c.getVector3fMap().cast<double>();
      if ((p - fork).norm() < 3. * r)
        continue;
      double d = std::numeric_limits<double>::max();
      for (const auto& segment : segments)
        d = std::min(d, distanceToPolyline(p, segment).first);
      worst = std::max(worst, d);
      sum += d;
      ++count;
    }
    ASSERT_GT(count, 10);
    std::printf("  Y branch: %zu samples, %.1f R long, mean %.4f R, max %.4f R (beyond 3 R of the fork)\n",
                branch.size(), branch.back().arc_length / r, sum / count / r, worst / r);
    EXPECT_LE(sum / count, 0.04 * r);
    EXPECT_LE(worst, 0.15 * r);
  }
}

// The fork preset (an 8 R limb, a 5 R branch of 0.7 R leaving it at 45 degrees): two limbs, the
// main one straight through the junction, the branch from the fork, each on its true centreline.
// The L1 skeleton alone contracts the junction and gives one path from the stem into the branch.
TEST(MedialAxis, ForkedLimbGivesTheMainLimbAndItsBranch)
{
  const pcl_decoration::SyntheticLimb generator(pcl_decoration::SyntheticLimbParameters::preset("fork"));
  const pcl::PointCloud<pcl::PointXYZL>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZL>);
  generator.generate(*cloud);
  const double R = generator.meanRadius();
  AxisCloud main_truth, branch_truth;
  generator.centreline(main_truth);
  generator.branchCentreline(1, branch_truth);
  const auto line = [](const AxisCloud& axis) {
    std::vector<Eigen::Vector3d> points;
    for (const AxisPoint& a : axis)
      points.push_back(a.getVector3fMap().cast<double>());
    return points;
  };
  MedialAxisEstimation<pcl::PointXYZL> mae;
  const AxisCloud axis = runAxis(cloud, MedialAxisMethod::Centred, &mae);
  EXPECT_EQ(mae.getStatistics().limbs, 2u);
  ASSERT_EQ(mae.getBranches().size(), 2u);
  const AxisCloud& side = mae.getBranches()[1 - mae.getPrincipalBranch()];
  // The main limb: all of it, on the true main centreline.
  std::vector<double> radius(main_truth.size(), R);
  const AxisFigures f = measure(axis, line(main_truth), radius, R);
  printFigures("fork, main limb", f);
  EXPECT_LE(f.mean, 0.03);
  EXPECT_LE(f.max, 0.15);
  EXPECT_GE(f.coverage, 0.95);
  // The branch: from the junction (its first 2 R, inside the main tube and its crotch, are left
  // out) to its free end, on the true branch centreline.
  ASSERT_GT(side.size(), 10u);
  double sum = 0., worst = 0.;
  int count = 0;
  for (const AxisPoint& a : side)
    if (a.arc_length > 2. * R)
    {
      const double d = distanceToPolyline(a.getVector3fMap().cast<double>(), line(branch_truth)).first / R;
      sum += d;
      worst = std::max(worst, d);
      ++count;
    }
  ASSERT_GT(count, 10);
  std::printf("  fork, branch: %zu samples, %.2f R long, mean %.4f R, max %.4f R (beyond 2 R)\n", side.size(),
              side.back().arc_length / R, sum / count, worst);
  EXPECT_LE(sum / count, 0.05);
  EXPECT_LE(worst, 0.15);
  EXPECT_LT((side.back().getVector3fMap() - branch_truth.back().getVector3fMap()).norm(), 0.5 * R);
  // A limb that does not fork is not split: the arm preset keeps its one branch.
  MedialAxisEstimation<pcl::PointXYZL> tube;
  runAxis(makeLimb(pcl_decoration::SyntheticLimbParameters::preset("arm")).cloud, MedialAxisMethod::Centred, &tube);
  EXPECT_EQ(tube.getStatistics().limbs, 0u);
}

// Bad input: PCL_ERROR, empty output, an error message, no crash.
TEST(MedialAxis, BadInput)
{
  const auto expectFailure = [](const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, const char* what) {
    MedialAxisEstimation<pcl::PointXYZ> mae;
    mae.setInputCloud(cloud);
    AxisCloud axis;
    axis.push_back(AxisPoint());
    mae.compute(axis);
    EXPECT_TRUE(axis.empty()) << what;
    EXPECT_TRUE(mae.getBranches().empty()) << what;
    EXPECT_FALSE(mae.getErrorMessage().empty()) << what;
    std::printf("  %-12s -> %s\n", what, mae.getErrorMessage().c_str());
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(-1.f, 1.f);
  pcl::PointCloud<pcl::PointXYZ>::Ptr empty(new pcl::PointCloud<pcl::PointXYZ>);
  expectFailure(empty, "empty");
  pcl::PointCloud<pcl::PointXYZ>::Ptr nan(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 1000; ++i)
    nan->push_back(pcl::PointXYZ(NAN, NAN, NAN));
  expectFailure(nan, "all NaN");
  pcl::PointCloud<pcl::PointXYZ>::Ptr few(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 9; ++i)
    few->push_back(pcl::PointXYZ(unit(rng), unit(rng), 10.f * unit(rng)));
  expectFailure(few, "9 points");
  pcl::PointCloud<pcl::PointXYZ>::Ptr plane(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 20000; ++i)
    plane->push_back(pcl::PointXYZ(unit(rng), 4.f * unit(rng), 0.f));
  expectFailure(plane, "plane");
  pcl::PointCloud<pcl::PointXYZ>::Ptr strip(new pcl::PointCloud<pcl::PointXYZ>);
  std::normal_distribution<float> noise(0.f, 0.05f);
  for (int i = 0; i < 20000; ++i)
    strip->push_back(pcl::PointXYZ(unit(rng), 6.f * unit(rng), noise(rng)));
  expectFailure(strip, "noisy strip");
  pcl::PointCloud<pcl::PointXYZ>::Ptr sphere(new pcl::PointCloud<pcl::PointXYZ>);
  std::normal_distribution<float> gauss;
  for (int i = 0; i < 20000; ++i)
  {
    const Eigen::Vector3f p = Eigen::Vector3f(gauss(rng), gauss(rng), gauss(rng)).normalized() * 3.f;
    sphere->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  expectFailure(sphere, "sphere");
  pcl::PointCloud<pcl::PointXYZ>::Ptr cube(new pcl::PointCloud<pcl::PointXYZ>);  // its normals point 3 ways
  for (int i = 0; i < 20000; ++i)
  {
    Eigen::Vector3f p(unit(rng), unit(rng), unit(rng));
    p(i % 3) = i % 2 ? 1.f : -1.f;
    cube->push_back(pcl::PointXYZ(3.f * p.x(), 3.f * p.y(), 3.f * p.z()));
  }
  expectFailure(cube, "cube");
  pcl::PointCloud<pcl::PointXYZ>::Ptr same(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 100; ++i)
    same->push_back(pcl::PointXYZ(1.f, 2.f, 3.f));
  expectFailure(same, "one point");
  MedialAxisEstimation<pcl::PointXYZ> no_input;
  AxisCloud axis;
  no_input.compute(axis);
  EXPECT_TRUE(axis.empty());
}
