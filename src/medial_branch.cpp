#include <pcl_decoration/medial_branch.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace pcl_decoration
{
float
MedialBranch::length() const
{
  return points.size() < 2 ? 0.f : arcLengths(points).tail<1>()(0);
}

Eigen::VectorXf
arcLengths(const std::vector<Eigen::Vector3f>& polyline)
{
  Eigen::VectorXf arc = Eigen::VectorXf::Zero(static_cast<Eigen::Index>(polyline.size()));
  for (std::size_t i = 1; i < polyline.size(); ++i)
    arc(i) = arc(i - 1) + (polyline[i] - polyline[i - 1]).norm();
  return arc;
}

std::vector<Eigen::Vector3f>
polylineTangents(const std::vector<Eigen::Vector3f>& polyline)
{
  const std::size_t n = polyline.size();
  std::vector<Eigen::Vector3f> tangents(n, Eigen::Vector3f::UnitX());
  if (n < 2)
    return tangents;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Eigen::Vector3f d = polyline[std::min(i + 1, n - 1)] - polyline[i == 0 ? 0 : i - 1];
    if (d.norm() > 0.f)
      tangents[i] = d.normalized();
    else if (i > 0)
      tangents[i] = tangents[i - 1];
  }
  return tangents;
}

Eigen::Vector3f
pointAtArcLength(const std::vector<Eigen::Vector3f>& polyline, const Eigen::VectorXf& arc, float s)
{
  const Eigen::Index n = arc.size();
  if (n == 1)
    return polyline.front();
  // Segment k spans [arc(k), arc(k+1)]; the end segments continue beyond the ends.
  const float* begin = arc.data();
  Eigen::Index k = static_cast<Eigen::Index>(std::upper_bound(begin, begin + n, s) - begin) - 1;
  k = std::clamp<Eigen::Index>(k, 0, n - 2);
  const float span = arc(k + 1) - arc(k);
  const float t = span > 0.f ? (s - arc(k)) / span : 0.f;
  return polyline[k] + t * (polyline[k + 1] - polyline[k]);
}

MedialBranch
resampleBranch(const MedialBranch& branch, float step)
{
  MedialBranch out;
  out.start_at_fork = branch.start_at_fork;
  out.end_at_fork = branch.end_at_fork;
  if (branch.points.size() < 2 || !(step > 0.f))
  {
    out.points = branch.points;
    out.radii = branch.radii;
    return out;
  }
  const Eigen::VectorXf arc = arcLengths(branch.points);
  const float length = arc.tail<1>()(0);
  const int intervals = std::max(1, static_cast<int>(std::lround(length / step)));
  const bool with_radii = branch.radii.size() == branch.points.size();
  std::vector<Eigen::Vector3f> radii_as_points;
  if (with_radii)
    for (float r : branch.radii)
      radii_as_points.emplace_back(r, 0.f, 0.f);
  for (int i = 0; i <= intervals; ++i)
  {
    const float s = length * static_cast<float>(i) / static_cast<float>(intervals);
    out.points.push_back(pointAtArcLength(branch.points, arc, s));
    if (with_radii)
      out.radii.push_back(pointAtArcLength(radii_as_points, arc, s).x());
  }
  return out;
}

Eigen::MatrixXf
localQuadraticRegression(const Eigen::VectorXf& s, const Eigen::MatrixXf& values, const Eigen::VectorXf& w,
                         float bandwidth, const Eigen::VectorXf& s_eval)
{
  Eigen::MatrixXf out(s_eval.size(), values.cols());
  for (Eigen::Index e = 0; e < s_eval.size(); ++e)
  {
    const Eigen::ArrayXf ds = (s.array() - s_eval(e)) / bandwidth;
    const Eigen::ArrayXf kernel = w.array() * (-ds.square()).exp();
    // Design [1, ds, ds^2]: the constant term is the fitted value at s*.
    Eigen::MatrixXf design(s.size(), 3);
    design.col(0).setOnes();
    design.col(1) = ds.matrix();
    design.col(2) = ds.square().matrix();
    const Eigen::MatrixXf weighted = design.array().colwise() * kernel;
    const Eigen::Matrix3f normal = design.transpose() * weighted;
    const Eigen::MatrixXf rhs = weighted.transpose() * values;
    // Quadratic where it is well-conditioned, else linear, else constant.
    const auto conditioned = [](const auto& a) {
      Eigen::SelfAdjointEigenSolver<std::decay_t<decltype(a)>> eig;
      eig.computeDirect(a, Eigen::EigenvaluesOnly);
      const auto& lambda = eig.eigenvalues();
      return lambda.maxCoeff() > 0.f && lambda.minCoeff() >= 1e-5f * lambda.maxCoeff();
    };
    bool solved = true;
    if (conditioned(normal))
      out.row(e) = normal.ldlt().solve(rhs).row(0);
    else if (conditioned(Eigen::Matrix2f(normal.topLeftCorner<2, 2>())))
      out.row(e) = normal.topLeftCorner<2, 2>().ldlt().solve(rhs.topRows(2)).row(0);
    else if (normal(0, 0) > 0.f)
      out.row(e) = rhs.row(0) / normal(0, 0);
    else
      solved = false;
    if (!solved)  // no weight at all near s*: nearest sample
    {
      Eigen::Index nearest;
      (s.array() - s_eval(e)).abs().minCoeff(&nearest);
      out.row(e) = values.row(nearest);
    }
  }
  return out;
}

namespace
{
/** \brief A unit vector orthogonal to \a t. */
Eigen::Vector3f
anyNormal(const Eigen::Vector3f& t)
{
  Eigen::Index least;
  t.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3f axis = Eigen::Vector3f::Unit(least);
  return (axis - axis.dot(t) * t).normalized();
}

/** \brief Double-reflection transport of normal \a n from (x0, t0) to (x1, t1) (Wang et al. 2008). */
Eigen::Vector3f
transportNormal(const Eigen::Vector3f& x0, const Eigen::Vector3f& t0, const Eigen::Vector3f& n0,
                const Eigen::Vector3f& x1, const Eigen::Vector3f& t1)
{
  const Eigen::Vector3f v1 = x1 - x0;
  const float c1 = v1.squaredNorm();
  Eigen::Vector3f nl = n0, tl = t0;
  if (c1 > 0.f)
  {
    nl = n0 - (2.f / c1) * v1.dot(n0) * v1;
    tl = t0 - (2.f / c1) * v1.dot(t0) * v1;
  }
  const Eigen::Vector3f v2 = t1 - tl;
  const float c2 = v2.squaredNorm();
  Eigen::Vector3f n = c2 > 0.f ? Eigen::Vector3f(nl - (2.f / c2) * v2.dot(nl) * v2) : nl;
  n -= n.dot(t1) * t1;  // remove rounding drift
  return n.norm() > 0.f ? n.normalized() : anyNormal(t1);
}
}  // namespace

void
computeAxisFrames(const std::vector<Eigen::Vector3f>& polyline, int frame_neighbours,
                  std::vector<Eigen::Vector3f>& tangents, std::vector<Eigen::Vector3f>& normals,
                  std::vector<Eigen::Vector3f>& binormals)
{
  const std::size_t n = polyline.size();
  tangents = polylineTangents(polyline);
  normals.assign(n, Eigen::Vector3f::UnitY());
  binormals.assign(n, Eigen::Vector3f::UnitZ());
  if (n == 0)
    return;
  // Curvature normals (T_{i+1} - T_{i-1}), averaged over K neighbours: their sum keeps its
  // direction where the bend is clear and shrinks where the axis is straight.
  std::vector<Eigen::Vector3f> curvature(n, Eigen::Vector3f::Zero());
  for (std::size_t i = 1; i + 1 < n; ++i)
    curvature[i] = tangents[i + 1] - tangents[i - 1];
  const int half = std::max(0, frame_neighbours / 2);
  std::size_t anchor = 0;
  float anchor_strength = 0.f;
  Eigen::Vector3f anchor_normal = Eigen::Vector3f::Zero();
  for (std::size_t i = 0; i < n; ++i)
  {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (int k = -half; k <= half; ++k)
    {
      const long j = static_cast<long>(i) + k;
      if (j >= 0 && j < static_cast<long>(n))
        sum += curvature[j];
    }
    sum -= sum.dot(tangents[i]) * tangents[i];
    if (sum.norm() > anchor_strength)
    {
      anchor_strength = sum.norm();
      anchor = i;
      anchor_normal = sum.normalized();
    }
  }
  // A bend of less than about 0.5 degrees per vertex is numerically straight.
  if (!(anchor_strength > 0.01f))
  {
    anchor = 0;
    anchor_normal = anyNormal(tangents[0]);
  }
  normals[anchor] = anchor_normal;
  for (std::size_t i = anchor + 1; i < n; ++i)
    normals[i] = transportNormal(polyline[i - 1], tangents[i - 1], normals[i - 1], polyline[i], tangents[i]);
  for (std::size_t i = anchor; i-- > 0;)
    normals[i] = transportNormal(polyline[i + 1], tangents[i + 1], normals[i + 1], polyline[i], tangents[i]);
  for (std::size_t i = 0; i < n; ++i)
    binormals[i] = normals[i].cross(tangents[i]);
}
}  // namespace pcl_decoration
