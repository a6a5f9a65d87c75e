#include <pcl_decoration/l1_medial_skeleton.h>

#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

namespace pcl_decoration
{
namespace
{
/** \brief Farthest-point sampling of \a count columns of \a q, starting from column 0. */
Eigen::Matrix3Xf
farthestPointSamples(const Eigen::Matrix3Xf& q, int count)
{
  const Eigen::Index n = q.cols();
  count = static_cast<int>(std::min<Eigen::Index>(count, n));
  Eigen::Matrix3Xf x(3, count);
  Eigen::VectorXf nearest = Eigen::VectorXf::Constant(n, std::numeric_limits<float>::max());
  Eigen::Index next = 0;
  for (int k = 0; k < count; ++k)
  {
    x.col(k) = q.col(next);
    // Through a map (never resized: GCC 12 otherwise sees a use after free in Eigen's resize path).
    Eigen::Map<Eigen::VectorXf>(nearest.data(), n) =
        nearest.cwiseMin((q.colwise() - q.col(next)).colwise().squaredNorm().transpose());
    nearest.maxCoeff(&next);
  }
  return x;
}

/** \brief sigma = largest eigenvalue / eigenvalue sum of a covariance (0 when degenerate). */
float
linearityOf(const Eigen::Matrix3f& covariance)
{
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig;
  eig.computeDirect(covariance, Eigen::EigenvaluesOnly);
  const float sum = eig.eigenvalues().sum();
  return sum > 0.f ? eig.eigenvalues()(2) / sum : 0.f;
}

/** \brief Trim the hook a skeleton branch often ends in (the samples of a flat limb's end spread
 *  along the section's major axis): from a free end inwards, in steps of r / 4 up to 2 r, while the
 *  first r / 2 of the branch turns by more than 15 degrees against the 2 r that follow. */
void
trimEndHooks(MedialBranch& branch, float r)
{
  const float length = branch.length();
  if (!(r > 0.f) || length < 8.f * r)
    return;
  const float cos_limit = std::cos(15.f * static_cast<float>(M_PI) / 180.f);
  const auto hookLength = [&](const std::vector<Eigen::Vector3f>& points) {
    const Eigen::VectorXf arc = arcLengths(points);
    float trim = 0.f;
    for (; trim < 2.f * r; trim += 0.25f * r)
    {
      const Eigen::Vector3f a = pointAtArcLength(points, arc, trim), b = pointAtArcLength(points, arc, trim + 0.5f * r),
                            c = pointAtArcLength(points, arc, trim + 2.5f * r);
      if ((b - a).normalized().dot((c - b).normalized()) >= cos_limit)
        break;
    }
    return trim;
  };
  const auto cutStart = [](std::vector<Eigen::Vector3f>& points, float trim) {
    if (trim <= 0.f)
      return;
    const Eigen::VectorXf arc = arcLengths(points);
    std::vector<Eigen::Vector3f> kept{pointAtArcLength(points, arc, trim)};
    for (Eigen::Index k = 0; k < arc.size(); ++k)
      if (arc(k) > trim)
        kept.push_back(points[k]);
    points = kept;
  };
  if (!branch.start_at_fork)
    cutStart(branch.points, hookLength(branch.points));
  if (!branch.end_at_fork)
  {
    std::reverse(branch.points.begin(), branch.points.end());
    cutStart(branch.points, hookLength(branch.points));
    std::reverse(branch.points.begin(), branch.points.end());
  }
}
/** \brief Density weights 1 / d_j of the points of \a cloud, d_j = 1 + sum_j' theta (|q_j - q_j'|)
 *  at \a h0 (the points within h0, by \a search on the cloud). */
Eigen::VectorXf
inverseDensities(const pcl::PointCloud<pcl::PointXYZ>& cloud, pcl::search::Search<pcl::PointXYZ>& search, float h0)
{
  const Eigen::Index n = static_cast<Eigen::Index>(cloud.size());
  Eigen::VectorXf inv_density(n);
  const float inv_quarter_h2 = 4.f / (h0 * h0);
#pragma omp parallel for schedule(dynamic, 64)
  for (Eigen::Index j = 0; j < n; ++j)
  {
    pcl::Indices indices;
    std::vector<float> sqr_distances;
    search.radiusSearch(cloud[j], h0, indices, sqr_distances);
    float d = 1.f;
    for (float d2 : sqr_distances)
      d += std::exp(-d2 * inv_quarter_h2);
    inv_density(j) = 1.f / d;
  }
  return inv_density;
}

/** \brief Q sorted along its principal direction (the sweep): the neighbours of a sample within h
 *  lie in one contiguous run of it, scanned with vectorised distances. This beats a tree search
 *  at the large h the contraction needs (several limb radii, thousands of neighbours). */
struct SweptCloud
{
  Eigen::Vector3f sweep;       ///< the principal direction
  Eigen::Matrix3Xf q;          ///< the points in their order along it
  Eigen::ArrayXf along;        ///< their positions along it, ascending
  Eigen::ArrayXf inv_density;  ///< their density weights

  SweptCloud(const Eigen::Matrix3Xf& points, const Eigen::VectorXf& inv_densities)
  {
    const Eigen::Index n = points.cols();
    const Eigen::Vector3f centroid = points.rowwise().mean();
    const Eigen::Matrix3Xf centred = points.colwise() - centroid;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> principal(centred * centred.transpose());
    sweep = principal.eigenvectors().col(2);
    std::vector<Eigen::Index> order(n);
    for (Eigen::Index j = 0; j < n; ++j)
      order[j] = j;
    const Eigen::VectorXf position = points.transpose() * sweep;
    std::stable_sort(order.begin(), order.end(),
                     [&position](Eigen::Index a, Eigen::Index b) { return position(a) < position(b); });
    q.resize(3, n);
    along.resize(n);
    inv_density.resize(n);
    for (Eigen::Index j = 0; j < n; ++j)
    {
      q.col(j) = points.col(order[j]);
      along(j) = position(order[j]);
      inv_density(j) = inv_densities(order[j]);
    }
  }
};

/** \brief One Jacobi step of sample x_i (column \a i of \a x) at neighbourhood size \a h: the
 *  Weiszfeld step towards the density-weighted L1 median of its neighbourhood in Q plus the
 *  repulsion \a mu from the other samples; \a sigma_i gets its linearity. */
Eigen::Vector3f
contractedSample(const Eigen::Matrix3Xf& x, Eigen::Index i, const SweptCloud& cloud, float h, float mu, float& sigma_i)
{
  const float h2 = h * h, inv_quarter_h2 = 4.f / h2, tiny2 = 1e-8f * h2;
  const Eigen::Vector3f xi = x.col(i);
  // Neighbouring samples: sigma_i (theta-weighted PCA) and the repulsion.
  const Eigen::ArrayXf d2 = (x.colwise() - xi).colwise().squaredNorm().transpose();
  // exp first, then the cut: inside a select () Eigen evaluates coefficient by coefficient
  // (scalar expf); alone it is vectorised.
  Eigen::ArrayXf w = (-d2 * inv_quarter_h2).exp();
  w = (d2 < h2).select(w, 0.f);
  const Eigen::Vector3f mean = (x * w.matrix()) / w.sum();
  const Eigen::Matrix3Xf centred = x.colwise() - mean;
  const Eigen::Matrix3f covariance = centred * w.matrix().asDiagonal() * centred.transpose();
  sigma_i = linearityOf(covariance);
  const Eigen::ArrayXf beta = (d2 > tiny2).select(w / d2.max(tiny2), 0.f);
  // Attraction: Weiszfeld step towards the density-weighted L1 median of the neighbourhood in Q.
  const float xi_along = xi.dot(cloud.sweep);
  const Eigen::Index n = cloud.q.cols();
  const float* data = cloud.along.data();
  const float* first = std::lower_bound(data, data + n, xi_along - h);
  const float* last = std::upper_bound(first, data + n, xi_along + h);
  const Eigen::Index begin = first - data, count = last - first;
  Eigen::Vector3f numerator = Eigen::Vector3f::Zero();
  float denominator = 0.f;
  if (count > 0)
  {
    const auto block = cloud.q.middleCols(begin, count);
    const Eigen::ArrayXf q2 = (block.colwise() - xi).colwise().squaredNorm().transpose();
    Eigen::ArrayXf alpha =
        (-q2 * inv_quarter_h2).exp() * q2.max(tiny2).rsqrt() * cloud.inv_density.segment(begin, count);
    alpha = (q2 < h2 && q2 > tiny2).select(alpha, 0.f);
    numerator = block * alpha.matrix();
    denominator = alpha.sum();
  }
  Eigen::Vector3f next = denominator > 0.f ? Eigen::Vector3f(numerator / denominator) : xi;
  const float beta_sum = beta.sum();
  if (denominator > 0.f && beta_sum > 0.f)
    next += mu * sigma_i * ((xi * beta_sum - x * beta.matrix()) / beta_sum);
  return next;
}

/** \brief The median distance from the samples to Q (\a search on it): about the limb radius. */
float
skeletonRadius(const pcl::PointCloud<pcl::PointXYZ>& samples, pcl::search::Search<pcl::PointXYZ>& search)
{
  const std::size_t m = samples.size();
  std::vector<float> to_surface(m);
  for (std::size_t i = 0; i < m; ++i)
  {
    pcl::Indices index;
    std::vector<float> sqr_distance;
    search.nearestKSearch(samples[i], 1, index, sqr_distance);
    to_surface[i] = sqr_distance.empty() ? 0.f : std::sqrt(sqr_distance[0]);
  }
  std::nth_element(to_surface.begin(), to_surface.begin() + m / 2, to_surface.end());
  return to_surface[m / 2];
}
}  // namespace

bool
L1MedialSkeleton::compute(std::vector<MedialBranch>& branches)
{
  branches.clear();
  samples_.clear();
  sigma_.clear();
  stages_ = iterations_ = 0;
  h_ = skeleton_radius_ = 0.f;
  if (!input_ || input_->size() < 10)
  {
    PCL_ERROR("[pcl_decoration::L1MedialSkeleton::compute] Fewer than 10 input points.\n");
    return false;
  }
  if (parameters_.sample_count < 2 || !(parameters_.repulsion >= 0.f && parameters_.repulsion < 0.5f) ||
      !(parameters_.neighbourhood_growth > 0.f) || !(parameters_.linearity > 0.f) || parameters_.max_stages < 1 ||
      parameters_.max_iterations < 1 || !(parameters_.convergence_tolerance > 0.f) ||
      parameters_.initial_neighbourhood < 0.f || parameters_.twig_length < 0.f)
  {
    PCL_ERROR("[pcl_decoration::L1MedialSkeleton::compute] Invalid parameter (sample count %d, mu %g, "
              "growth %g, h0 %g).\n",
              parameters_.sample_count, parameters_.repulsion, parameters_.neighbourhood_growth,
              parameters_.initial_neighbourhood);
    return false;
  }
  const Eigen::Index n = static_cast<Eigen::Index>(input_->size());
  Eigen::Matrix3Xf q(3, n);
  for (Eigen::Index j = 0; j < n; ++j)
    q.col(j) = (*input_)[j].getVector3fMap();
  if (!q.allFinite())
  {
    PCL_ERROR("[pcl_decoration::L1MedialSkeleton::compute] Non-finite input points.\n");
    return false;
  }
  const float d_bb = (q.rowwise().maxCoeff() - q.rowwise().minCoeff()).norm();
  if (!(d_bb > 0.f))
  {
    PCL_ERROR("[pcl_decoration::L1MedialSkeleton::compute] All input points coincide.\n");
    return false;
  }
  const float h0 = parameters_.initial_neighbourhood > 0.f ? parameters_.initial_neighbourhood
                                                           : 2.f * d_bb / std::cbrt(static_cast<float>(n));
  SearchPtr search = search_ ? search_ : SearchPtr(new pcl::search::KdTree<pcl::PointXYZ>(false));
  search->setInputCloud(input_);

  const SweptCloud swept(q, inverseDensities(*input_, *search, h0));

  Eigen::Matrix3Xf x = farthestPointSamples(q, parameters_.sample_count);
  const Eigen::Index m = x.cols();
  Eigen::VectorXf sigma = Eigen::VectorXf::Zero(m);
  float h = h0;
  for (int stage = 0; stage < parameters_.max_stages; ++stage)
  {
    for (int iteration = 0; iteration < parameters_.max_iterations; ++iteration)
    {
      Eigen::Matrix3Xf moved(3, m);
      float max_move = 0.f;
#pragma omp parallel for schedule(dynamic, 8) reduction(max : max_move)
      for (Eigen::Index i = 0; i < m; ++i)
      {
        float sigma_i;
        const Eigen::Vector3f next = contractedSample(x, i, swept, h, parameters_.repulsion, sigma_i);
        moved.col(i) = next;
        sigma(i) = sigma_i;
        max_move = std::max(max_move, (next - x.col(i)).norm());
      }
      x = moved;
      ++iterations_;
      if (max_move < parameters_.convergence_tolerance * h0)
        break;
    }
    ++stages_;
    h_ = h;
    const float linear = static_cast<float>((sigma.array() > parameters_.linearity).count()) / static_cast<float>(m);
    if (linear >= parameters_.linear_fraction)
      break;
    h += parameters_.neighbourhood_growth * h0;
    if (h > d_bb)
      break;
  }

  samples_.resize(m);
  sigma_.resize(m);
  for (Eigen::Index i = 0; i < m; ++i)
  {
    samples_[i].getVector3fMap() = x.col(i);
    sigma_[i] = sigma(i);
  }
  skeleton_radius_ = skeletonRadius(samples_, *search);

  joinBranches(x, h0, branches);
  return !branches.empty();
}

namespace
{
/** \brief The samples' nodes and the tree that joins them (adjacency lists). */
struct SkeletonTree
{
  std::vector<Eigen::Vector3f> nodes;
  std::vector<std::vector<int>> adjacent;

  int
  degree(int v) const
  {
    return static_cast<int>(adjacent[v].size());
  }
  /** \brief The path from node \a from through \a next along degree-2 nodes to the next leaf or fork. */
  std::vector<int>
  walk(int from, int next) const
  {
    std::vector<int> path{from, next};
    while (degree(path.back()) == 2)
    {
      const int here = path.back(), before = path[path.size() - 2];
      const int after = adjacent[here][0] == before ? adjacent[here][1] : adjacent[here][0];
      if (after == from)
        break;  // a cycle cannot occur in a tree; guard anyway
      path.push_back(after);
    }
    return path;
  }
  float
  pathLength(const std::vector<int>& path) const
  {
    float length = 0.f;
    for (std::size_t k = 1; k < path.size(); ++k)
      length += (nodes[path[k]] - nodes[path[k - 1]]).norm();
    return length;
  }
};

/** \brief The samples (columns of \a x) closer than \a merge merged into nodes, in sample order
 *  (deterministic). */
std::vector<Eigen::Vector3f>
mergedNodes(const Eigen::Matrix3Xf& x, float merge)
{
  const Eigen::Index m = x.cols();
  std::vector<int> node_of(m, -1);
  std::vector<Eigen::Vector3f> nodes;
  for (Eigen::Index i = 0; i < m; ++i)
  {
    if (node_of[i] >= 0)
      continue;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    int count = 0;
    for (Eigen::Index k = i; k < m; ++k)
      if (node_of[k] < 0 && (x.col(k) - x.col(i)).norm() < merge)
      {
        node_of[k] = static_cast<int>(nodes.size());
        sum += x.col(k);
        ++count;
      }
    nodes.push_back(sum / static_cast<float>(count));
  }
  return nodes;
}

/** \brief The minimum spanning tree of the nodes (Prim, dense), its edges longer than \a h cut. */
std::vector<std::vector<int>>
spanningTree(const std::vector<Eigen::Vector3f>& nodes, float h)
{
  const int k_nodes = static_cast<int>(nodes.size());
  std::vector<std::vector<int>> adjacent(k_nodes);
  std::vector<float> best(k_nodes, std::numeric_limits<float>::max());
  std::vector<int> parent(k_nodes, -1);
  std::vector<char> in_tree(k_nodes, 0);
  best[0] = 0.f;
  for (int step = 0; step < k_nodes; ++step)
  {
    int u = -1;
    for (int v = 0; v < k_nodes; ++v)
      if (!in_tree[v] && (u < 0 || best[v] < best[u]))
        u = v;
    in_tree[u] = 1;
    if (parent[u] >= 0 && best[u] <= h)
    {
      adjacent[u].push_back(parent[u]);
      adjacent[parent[u]].push_back(u);
    }
    for (int v = 0; v < k_nodes; ++v)
    {
      const float d = (nodes[u] - nodes[v]).norm();
      if (!in_tree[v] && d < best[v])
      {
        best[v] = d;
        parent[v] = u;
      }
    }
  }
  return adjacent;
}

/** \brief Prunes the twigs (leaf-to-fork paths shorter than \a twig), round by round: all twigs of
 *  a fork go together (a flat limb's skeleton ends in two short twigs: keeping either one would
 *  leave a hook), except the longest where nothing else would remain at that fork. */
void
pruneTwigs(SkeletonTree& tree, float twig)
{
  const int k_nodes = static_cast<int>(tree.nodes.size());
  for (;;)
  {
    std::vector<std::vector<int>> twigs;
    for (int v = 0; v < k_nodes; ++v)
    {
      if (tree.degree(v) != 1)
        continue;
      const std::vector<int> path = tree.walk(v, tree.adjacent[v][0]);
      if (tree.degree(path.back()) >= 3 && tree.pathLength(path) < twig)
        twigs.push_back(path);
    }
    if (twigs.empty())
      break;
    std::vector<std::vector<int>> removed;
    for (std::size_t a = 0; a < twigs.size(); ++a)
    {
      const int fork = twigs[a].back();
      int at_fork = 0, longest = -1;
      for (std::size_t b = 0; b < twigs.size(); ++b)
        if (twigs[b].back() == fork)
        {
          ++at_fork;
          if (longest < 0 || tree.pathLength(twigs[b]) > tree.pathLength(twigs[longest]))
            longest = static_cast<int>(b);
        }
      if (at_fork < tree.degree(fork) || static_cast<int>(a) != longest)
        removed.push_back(twigs[a]);
    }
    if (removed.empty())
      break;
    for (const std::vector<int>& path : removed)
      for (std::size_t k = 0; k + 1 < path.size(); ++k)
      {
        const int a = path[k], b = path[k + 1];
        tree.adjacent[a].erase(std::find(tree.adjacent[a].begin(), tree.adjacent[a].end(), b));
        tree.adjacent[b].erase(std::find(tree.adjacent[b].begin(), tree.adjacent[b].end(), a));
      }
  }
}

/** \brief The branch of the nodes of \a path, lightly smoothed along its arc (bandwidth \a h0:
 *  removes the zigzag between merged nodes), its free ends cleared of hooks (up to 2 \a radius). */
MedialBranch
smoothedBranch(const SkeletonTree& tree, const std::vector<int>& path, float h0, float radius)
{
  MedialBranch branch;
  for (int p : path)
    branch.points.push_back(tree.nodes[p]);
  branch.start_at_fork = tree.degree(path.front()) >= 3;
  branch.end_at_fork = tree.degree(path.back()) >= 3;
  if (branch.points.size() > 3)
  {
    const Eigen::VectorXf s = arcLengths(branch.points);
    Eigen::MatrixXf values(s.size(), 3);
    for (Eigen::Index k = 0; k < s.size(); ++k)
      values.row(k) = branch.points[k].transpose();
    const Eigen::MatrixXf smooth = localQuadraticRegression(s, values, Eigen::VectorXf::Ones(s.size()), h0, s);
    for (Eigen::Index k = 0; k < s.size(); ++k)
      branch.points[k] = smooth.row(k).transpose();
  }
  trimEndHooks(branch, radius);
  return branch;
}
}  // namespace

void
L1MedialSkeleton::joinBranches(const Eigen::Matrix3Xf& x, float h0, std::vector<MedialBranch>& branches)
{
  SkeletonTree tree;
  tree.nodes = mergedNodes(x, 0.25f * h0);
  const int k_nodes = static_cast<int>(tree.nodes.size());
  if (k_nodes < 2)
    return;
  tree.adjacent = spanningTree(tree.nodes, h_);
  pruneTwigs(tree, parameters_.twig_length > 0.f ? parameters_.twig_length : 2.f * skeleton_radius_);
  // Cut the tree at its forks into branches.
  std::set<std::pair<int, int>> used;
  for (int u = 0; u < k_nodes; ++u)
  {
    if (tree.degree(u) == 0 || tree.degree(u) == 2)
      continue;
    for (int v : tree.adjacent[u])
    {
      if (used.count({u, v}))
        continue;
      const std::vector<int> path = tree.walk(u, v);
      for (std::size_t k = 0; k + 1 < path.size(); ++k)
      {
        used.insert({path[k], path[k + 1]});
        used.insert({path[k + 1], path[k]});
      }
      branches.push_back(smoothedBranch(tree, path, h0, skeleton_radius_));
    }
  }
}
}  // namespace pcl_decoration
