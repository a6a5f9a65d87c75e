#include <pcl_decoration/level_set_skeleton.h>

#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <utility>

namespace pcl_decoration
{
namespace
{
constexpr int kGraphNeighbours = 8;       ///< k of the neighbour graph
constexpr int kRingBins = 16;             ///< angular bins of a ring's coverage
constexpr float kRingCoverage = 0.75f;    ///< a ring covers this share of the bins around its axis
constexpr float kRingSpread = 0.25f;      ///< a ring's distances from its centre vary by at most this share (1 sd)
constexpr float kThinnest = 0.4f;         ///< a limb's rings are at least this share of R wide (a chain is not a limb)
constexpr float kThroughCosine = 0.866f;  ///< a limb runs on through a junction bending by at most 30 degrees

/** \brief The symmetric k-nearest-neighbour graph of a cloud: per point its neighbours and distances. */
using NeighbourGraph = std::vector<std::vector<std::pair<int, float>>>;

NeighbourGraph
neighbourGraph(const pcl::PointCloud<pcl::PointXYZ>& cloud, pcl::search::Search<pcl::PointXYZ>& search)
{
  const int n = static_cast<int>(cloud.size());
  NeighbourGraph graph(n);
  pcl::Indices neighbours;
  std::vector<float> squared;
  for (int i = 0; i < n; ++i)
  {
    search.nearestKSearch(cloud[i], kGraphNeighbours + 1, neighbours, squared);
    for (std::size_t k = 0; k < neighbours.size(); ++k)
      if (neighbours[k] != i)
      {
        const float d = std::sqrt(squared[k]);
        graph[i].emplace_back(neighbours[k], d);
        graph[neighbours[k]].emplace_back(i, d);
      }
  }
  for (auto& list : graph)  // both directions once, in index order: the graph does not depend on the search
  {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
               list.end());
  }
  return graph;
}

/** \brief Geodesic distance over \a graph from \a source (Dijkstra; infinity where unreached). */
std::vector<float>
geodesicDistance(const NeighbourGraph& graph, int source)
{
  std::vector<float> distance(graph.size(), std::numeric_limits<float>::infinity());
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> front;  // ties by index
  distance[source] = 0.f;
  front.emplace(0.f, source);
  while (!front.empty())
  {
    const auto [d, i] = front.top();
    front.pop();
    if (d > distance[i])
      continue;
    for (const auto& [j, w] : graph[i])
      if (d + w < distance[j])
      {
        distance[j] = d + w;
        front.emplace(distance[j], j);
      }
  }
  return distance;
}

/** \brief The reached point farthest from \a source (the lowest index among equals). */
int
farthestFrom(const std::vector<float>& distance)
{
  int far = -1;
  for (int i = 0; i < static_cast<int>(distance.size()); ++i)
    if (std::isfinite(distance[i]) && (far < 0 || distance[i] > distance[far]))
      far = i;
  return far;
}

/** \brief One connected part of a level set: a ring on a tube. */
struct LevelNode
{
  int level = 0;
  std::vector<int> points;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  float radius = 0.f;  ///< mean distance of its points from the centroid
  float spread = 0.f;  ///< standard deviation of that distance over the mean: small on a ring
  int parent = -1;     ///< the node of the level before that it touches most (-1: the root)
  std::vector<int> children;
  std::vector<int> next;  ///< the parts of the next level it touches
  bool alive = true;
};

/** \brief The connected parts of the level sets {width k <= g < width (k + 1)}, in level order,
 *  each linked to the node of the level before that it shares most graph edges with. */
std::vector<LevelNode>
levelNodes(const pcl::PointCloud<pcl::PointXYZ>& cloud, const NeighbourGraph& graph, const std::vector<float>& g,
           float width)
{
  const int n = static_cast<int>(cloud.size());
  std::vector<int> level(n, -1), node_of(n, -1);
  for (int i = 0; i < n; ++i)
    if (std::isfinite(g[i]))
      level[i] = static_cast<int>(g[i] / width);
  std::vector<int> order;
  for (int i = 0; i < n; ++i)
    if (level[i] >= 0)
      order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return level[a] < level[b]; });
  std::vector<LevelNode> nodes;
  for (const int seed : order)
  {
    if (node_of[seed] >= 0)
      continue;
    LevelNode node;
    node.level = level[seed];
    const int id = static_cast<int>(nodes.size());
    node_of[seed] = id;
    node.points.push_back(seed);
    for (std::size_t k = 0; k < node.points.size(); ++k)
      for (const auto& edge : graph[node.points[k]])
        if (level[edge.first] == node.level && node_of[edge.first] < 0)
        {
          node_of[edge.first] = id;
          node.points.push_back(edge.first);
        }
    std::sort(node.points.begin(), node.points.end());
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    for (const int i : node.points)
      position += cloud[i].getVector3fMap().cast<double>();
    node.centroid = (position / static_cast<double>(node.points.size())).cast<float>();
    double sum = 0., squares = 0.;
    for (const int i : node.points)
    {
      const double d = (cloud[i].getVector3fMap() - node.centroid).norm();
      sum += d;
      squares += d * d;
    }
    const double count = static_cast<double>(node.points.size());
    node.radius = static_cast<float>(sum / count);
    const double variance = std::max(0., squares / count - (sum / count) * (sum / count));
    node.spread = sum > 0. ? static_cast<float>(std::sqrt(variance) / (sum / count)) : 1.f;
    nodes.push_back(std::move(node));
  }
  for (LevelNode& node : nodes)
  {
    std::map<int, int> shared;  // node of the level before -> edges to it
    for (const int i : node.points)
      for (const auto& edge : graph[i])
      {
        if (level[edge.first] == node.level - 1)
          ++shared[node_of[edge.first]];
        if (level[edge.first] == node.level + 1)
          node.next.push_back(node_of[edge.first]);
      }
    std::sort(node.next.begin(), node.next.end());
    node.next.erase(std::unique(node.next.begin(), node.next.end()), node.next.end());
    int best = 0;
    for (const auto& [candidate, count] : shared)
      if (count > best)
      {
        best = count;
        node.parent = candidate;
      }
  }
  for (int id = 0; id < static_cast<int>(nodes.size()); ++id)
    if (nodes[id].parent >= 0)
      nodes[nodes[id].parent].children.push_back(id);
  return nodes;
}

/** \brief Share of kRingBins angular bins around \a node's centroid, in the plane across
 *  \a direction, that hold a point of it: near 1 for a ring, about 1/2 for a strip of one. */
float
ringCoverage(const pcl::PointCloud<pcl::PointXYZ>& cloud, const LevelNode& node, const Eigen::Vector3f& direction)
{
  if (!(direction.norm() > 0.f))
    return 0.f;
  const Eigen::Vector3f t = direction.normalized();
  const Eigen::Vector3f u = t.unitOrthogonal(), v = t.cross(u);
  std::array<bool, kRingBins> occupied{};
  for (const int i : node.points)
  {
    const Eigen::Vector3f d = cloud[i].getVector3fMap() - node.centroid;
    const float angle = std::atan2(d.dot(v), d.dot(u));
    const int bin = static_cast<int>((angle + static_cast<float>(M_PI)) / (2.f * static_cast<float>(M_PI)) * kRingBins);
    occupied[std::clamp(bin, 0, kRingBins - 1)] = true;
  }
  return static_cast<float>(std::count(occupied.begin(), occupied.end(), true)) / kRingBins;
}

std::vector<int>
aliveChildren(const std::vector<LevelNode>& nodes, int id)
{
  std::vector<int> alive;
  for (const int child : nodes[id].children)
    if (nodes[child].alive)
      alive.push_back(child);
  return alive;
}

/** \brief The path from leaf \a leaf up to (excluding) the first node with another living child, or
 *  to the root (included); \a at_fork tells which. */
std::vector<int>
twigOf(const std::vector<LevelNode>& nodes, int leaf, bool& at_fork)
{
  std::vector<int> path{leaf};
  at_fork = false;
  for (int id = nodes[leaf].parent; id >= 0; id = nodes[id].parent)
  {
    if (aliveChildren(nodes, id).size() > 1)
    {
      at_fork = true;
      path.push_back(id);
      return path;
    }
    path.push_back(id);
  }
  return path;
}

float
pathLength(const std::vector<LevelNode>& nodes, const std::vector<int>& path)
{
  float length = 0.f;
  for (std::size_t k = 1; k < path.size(); ++k)
    length += (nodes[path[k]].centroid - nodes[path[k - 1]].centroid).norm();
  return length;
}

/** \brief Median ring coverage of the nodes of \a path (a leaf up to its fork, the fork excluded). */
float
pathCoverage(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<LevelNode>& nodes,
             const std::vector<int>& path)
{
  std::vector<float> coverage;
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    coverage.push_back(ringCoverage(cloud, nodes[path[k]], nodes[path[k]].centroid - nodes[path[k + 1]].centroid));
  if (coverage.empty())
    return 0.f;
  std::nth_element(coverage.begin(), coverage.begin() + coverage.size() / 2, coverage.end());
  return coverage[coverage.size() / 2];
}

/** \brief The median of \a field over the nodes of \a path, the last (the fork) left out. */
float
pathMedian(const std::vector<LevelNode>& nodes, const std::vector<int>& path, float LevelNode::*field)
{
  std::vector<float> values;
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    values.push_back(nodes[path[k]].*field);
  if (values.empty())
    return 0.f;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

/** \brief Prune, round by round, the twigs: leaf-to-fork paths shorter than \a twig, not a tube
 *  (rings thinner than kThinnest \a radius, not round, or not all around), or whose leaf touches a
 *  living part of the next level (another strand). */
void
pruneTwigs(const pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<LevelNode>& nodes, int root, float twig,
           float radius)
{
  for (bool changed = true; changed;)
  {
    changed = false;
    std::vector<std::vector<int>> twigs;
    for (int id = 0; id < static_cast<int>(nodes.size()); ++id)
    {
      if (!nodes[id].alive || id == root || !aliveChildren(nodes, id).empty())
        continue;
      bool at_fork = false;
      const std::vector<int> path = twigOf(nodes, id, at_fork);
      // A leaf that touches a living part of the next level is a strand that met another one
      // again (around a cut end's rim, or a scan hole), not the end of a limb.
      const bool rejoins =
          std::any_of(nodes[id].next.begin(), nodes[id].next.end(), [&nodes](int next) { return nodes[next].alive; });
      const bool tube = pathMedian(nodes, path, &LevelNode::radius) >= kThinnest * radius &&
                        pathMedian(nodes, path, &LevelNode::spread) <= kRingSpread &&
                        pathCoverage(cloud, nodes, path) >= kRingCoverage;
      if (at_fork && (rejoins || pathLength(nodes, path) < twig || !tube))
        twigs.push_back(path);
    }
    for (const std::vector<int>& path : twigs)
      for (std::size_t k = 0; k + 1 < path.size(); ++k)
      {
        nodes[path[k]].alive = false;
        changed = true;
      }
  }
}

/** \brief The direction away from \a fork of the line fitted to the centroids of \a path (the
 *  nodes of one branch next to the fork, its leaf left out: an end's last ring leans). */
Eigen::Vector3f
awayFrom(const std::vector<LevelNode>& nodes, int fork, std::vector<int> path)
{
  if (path.size() > 2 && aliveChildren(nodes, path.back()).empty())
    path.pop_back();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const int id : path)
    mean += nodes[id].centroid.cast<double>();
  mean /= static_cast<double>(path.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const int id : path)
  {
    const Eigen::Vector3d d = nodes[id].centroid.cast<double>() - mean;
    covariance += d * d.transpose();
  }
  const Eigen::Vector3d away = mean - nodes[fork].centroid.cast<double>();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(covariance);
  Eigen::Vector3d direction = path.size() > 1 ? Eigen::Vector3d(eig.eigenvectors().col(2)) : away;
  if (direction.dot(away) < 0.)
    direction = -direction;
  return direction.norm() > 0. ? Eigen::Vector3f(direction.normalized().cast<float>()) : Eigen::Vector3f::Zero();
}

/** \brief The nodes of the single line from \a from down, \a count of them at most. */
std::vector<int>
lineDown(const std::vector<LevelNode>& nodes, int from, int count)
{
  std::vector<int> path;
  for (int id = from; id >= 0 && static_cast<int>(path.size()) < count;)
  {
    path.push_back(id);
    const std::vector<int> next = aliveChildren(nodes, id);
    id = next.empty() ? -1 : next.front();
  }
  return path;
}

/** \brief The limbs of the pruned tree: from the root, at every fork along the straightest child
 *  where it bends by at most 30 degrees (\a reach: the levels in one radius); every other child
 *  starts a limb at its fork. */
std::vector<MedialBranch>
readLimbs(const std::vector<LevelNode>& nodes, int root, int reach)
{
  std::vector<MedialBranch> limbs;
  std::vector<std::pair<int, int>> starts{{-1, root}};  // (fork or -1, first node)
  for (std::size_t s = 0; s < starts.size(); ++s)
  {
    MedialBranch limb;
    std::vector<int> path;
    if (starts[s].first >= 0)
      path.push_back(starts[s].first);
    limb.start_at_fork = starts[s].first >= 0;
    for (int id = starts[s].second; id >= 0;)
    {
      path.push_back(id);
      const std::vector<int> next = aliveChildren(nodes, id);
      if (next.empty())
        break;
      int straightest = next.front();
      if (next.size() > 1)
      {
        // Lines through the centroids from 1 to 4 radii before the fork (the rings of the junction
        // lean, and the fork's centroid sits in the crotch) and 3 radii down each child: the
        // child whose line best continues the way in.
        std::vector<int> before;
        int up = id;
        for (int k = 0; k < reach && nodes[up].parent >= 0; ++k)
          up = nodes[up].parent;
        for (; up >= 0 && static_cast<int>(before.size()) < 3 * reach; up = nodes[up].parent)
          before.push_back(up);
        const Eigen::Vector3f in = -awayFrom(nodes, id, before);
        float best = -2.f;
        for (const int child : next)
        {
          const float along = awayFrom(nodes, id, lineDown(nodes, child, 3 * reach)).dot(in);
          if (along > best)
          {
            best = along;
            straightest = child;
          }
        }
        // A limb runs on through a junction only where it runs on nearly straight (a Y of equal
        // arms has no main limb: each arm is a limb of its own).
        const bool through = best >= kThroughCosine;
        for (const int child : next)
          if (child != straightest || !through)
            starts.emplace_back(id, child);
        if (!through)
        {
          limb.end_at_fork = true;
          break;
        }
      }
      id = straightest;
    }
    for (const int id : path)
      limb.points.push_back(nodes[id].centroid);
    if (limb.points.size() >= 2)
      limbs.push_back(std::move(limb));
  }
  return limbs;
}

/** \brief Median radius of the nodes of at least 4 points. */
float
medianRingRadius(const std::vector<LevelNode>& nodes)
{
  std::vector<float> radii;
  for (const LevelNode& node : nodes)
    if (node.points.size() >= 4)
      radii.push_back(node.radius);
  if (radii.empty())
    return 0.f;
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  return radii[radii.size() / 2];
}

/** \brief The limbs seen from \a source (a free end) at rings of \a width (0: 0.5 R); \a radius
 *  the median ring radius. Empty where the tree from there does not fork. */
std::vector<MedialBranch>
limbsFrom(const pcl::PointCloud<pcl::PointXYZ>& cloud, const NeighbourGraph& graph, float spacing, int source,
          float level_width, float twig_length, float& radius)
{
  const std::vector<float> g = geodesicDistance(graph, source);
  // R from fine levels (three graph edges wide), then the levels at w = 0.5 R.
  radius = medianRingRadius(levelNodes(cloud, graph, g, 3.f * spacing));
  if (!(radius > 0.f))
    return {};
  const float width = std::max(level_width > 0.f ? level_width : 0.5f * radius, 2.f * spacing);
  std::vector<LevelNode> nodes = levelNodes(cloud, graph, g, width);
  radius = medianRingRadius(nodes);
  if (nodes.empty() || !(radius > 0.f))
    return {};
  const float twig = twig_length > 0.f ? twig_length : 2.f * radius;
  const int root = 0;  // the source's own level-0 part comes first
  pruneTwigs(cloud, nodes, root, twig, radius);
  // Forked: some node keeps two living children, and the root's branch up to it is a limb too.
  bool forked = false;
  for (int id = 0; id < static_cast<int>(nodes.size()); ++id)
    if (nodes[id].alive && aliveChildren(nodes, id).size() > 1)
    {
      std::vector<int> stem{id};
      for (int up = nodes[id].parent; up >= 0; up = nodes[up].parent)
        stem.push_back(up);
      forked = forked || pathLength(nodes, stem) >= twig;
    }
  if (!forked)
    return {};
  return readLimbs(nodes, root, std::max(1, static_cast<int>(std::lround(radius / width))));
}

/** \brief The length of the longest of \a limbs (0 for none). */
float
longestLimb(const std::vector<MedialBranch>& limbs)
{
  float longest = 0.f;
  for (const MedialBranch& limb : limbs)
    longest = std::max(longest, limb.length());
  return longest;
}
}  // namespace

bool
LevelSetSkeleton::compute(std::vector<MedialBranch>& limbs)
{
  limbs.clear();
  radius_ = 0.f;
  if (!input_ || input_->size() < 4 * kGraphNeighbours || !(level_width_ >= 0.f) || !(twig_length_ >= 0.f))
    return false;
  const pcl::PointCloud<pcl::PointXYZ>& cloud = *input_;
  SearchPtr search = search_ ? search_ : SearchPtr(new pcl::search::KdTree<pcl::PointXYZ>);
  search->setInputCloud(input_);
  const NeighbourGraph graph = neighbourGraph(cloud, *search);
  std::vector<float> edges;
  for (const auto& list : graph)
    for (const auto& edge : list)
      edges.push_back(edge.second);
  if (edges.empty())
    return false;
  std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
  const float spacing = edges[edges.size() / 2];

  // The two ends of the geodesic diameter (the point farthest from point 0, and the farthest from
  // it). From the end of a side branch, the front spreads both ways along the main limb at the
  // junction (the shorter way can fall under the twig length), and the way in can be too short to
  // tell which child continues it: both ends are tried, and the forked view with the longest limb
  // is kept (the main limb, where it runs on through the junction).
  const int first = farthestFrom(geodesicDistance(graph, 0));
  if (first < 0)
    return false;
  const int second = farthestFrom(geodesicDistance(graph, first));
  for (const int source : {second, first})
  {
    float radius = 0.f;
    std::vector<MedialBranch> seen = limbsFrom(cloud, graph, spacing, source, level_width_, twig_length_, radius);
    if (seen.size() > 1 && longestLimb(seen) > longestLimb(limbs))
    {
      limbs = std::move(seen);
      radius_ = radius;
    }
  }
  return limbs.size() > 1;
}
}  // namespace pcl_decoration
