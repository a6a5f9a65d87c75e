#pragma once

#include <pcl_decoration/chunked_decoration_segmentation.h>
#include <pcl_decoration/impl/part_order.h>
#include <pcl_decoration/impl/union_find.h>
#include <pcl_decoration/impl/unit_hash.h>

#include <Eigen/Eigenvalues>

#include <pcl/common/io.h>
#include <pcl/common/time.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace pcl_decoration
{
namespace detail
{
/** \brief The upper median of \a values (not empty), reordering them. */
inline double
upperMedian(std::vector<double>& values)
{
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}
}  // namespace detail

template <typename PointT>
float
ChunkedDecorationSegmentation<PointT>::along(pcl::index_t index) const
{
  const PointT& p = (*input_)[index];
  return static_cast<float>(direction_.dot(Eigen::Vector3d(p.x, p.y, p.z) - centre_));
}

template <typename PointT>
void
ChunkedDecorationSegmentation<PointT>::principalDirection(const pcl::Indices& finite)
{
  // Two passes in the points' order, in double: the centroid, then the second moments about it.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto index : finite)
    sum += (*input_)[index].getVector3fMap().template cast<double>();
  centre_ = sum / static_cast<double>(finite.size());
  Eigen::Matrix3d moments = Eigen::Matrix3d::Zero();
  for (const auto index : finite)
  {
    const Eigen::Vector3d d = (*input_)[index].getVector3fMap().template cast<double>() - centre_;
    moments.noalias() += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(moments);
  direction_ = solver.eigenvectors().col(2);
  // A sign that does not depend on the solver: the largest component positive.
  Eigen::Index largest = 0;
  direction_.cwiseAbs().maxCoeff(&largest);
  if (direction_[largest] < 0.)
    direction_ = -direction_;
}

template <typename PointT>
void
ChunkedDecorationSegmentation<PointT>::limbRadius(const pcl::Indices& finite, const std::vector<float>& sorted_along)
{
  constexpr std::size_t kSlabs = 32, kSample = 200000;
  std::vector<float> bounds;
  for (std::size_t s = 1; s < kSlabs; ++s)
    bounds.push_back(sorted_along[s * sorted_along.size() / kSlabs]);
  const double share = static_cast<double>(kSample) / static_cast<double>(finite.size());
  std::vector<std::vector<Eigen::Vector3d>> slabs(kSlabs);
  for (const auto index : finite)
  {
    const PointT& p = (*input_)[index];
    if (detail::coordinateHash(p.x, p.y, p.z, 0x51ab) >= share)
      continue;
    const float t = along(index);
    const std::size_t s = static_cast<std::size_t>(std::upper_bound(bounds.begin(), bounds.end(), t) - bounds.begin());
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - centre_;
    slabs[s].push_back(d - direction_.dot(d) * direction_);  // across the direction
  }
  std::vector<double> radii;
  for (const auto& slab : slabs)
  {
    if (slab.size() < 10)
      continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& q : slab)
      centroid += q;
    centroid /= static_cast<double>(slab.size());
    std::vector<double> distances;
    for (const auto& q : slab)
      distances.push_back((q - centroid).norm());
    radii.push_back(detail::upperMedian(distances));
  }
  radius_ = radii.empty() ? 0. : detail::upperMedian(radii);
}

template <typename PointT>
std::vector<float>
ChunkedDecorationSegmentation<PointT>::slabBoundaries(const std::vector<float>& sorted_along, float margin)
{
  const std::size_t n = sorted_along.size(), most = parameters_.max_chunk_points;
  const auto count_between = [&sorted_along](float lo, float hi) {
    return static_cast<std::size_t>(std::lower_bound(sorted_along.begin(), sorted_along.end(), hi) -
                                    std::lower_bound(sorted_along.begin(), sorted_along.end(), lo));
  };
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (std::size_t count = (n + most - 1) / most; count <= std::max<std::size_t>(2, n / 1000); ++count)
  {
    std::vector<float> bounds{-kInf};
    for (std::size_t c = 1; c < count; ++c)
      bounds.push_back(sorted_along[c * n / count]);
    bounds.push_back(kInf);
    bool fits = true;
    for (std::size_t c = 0; c < count && fits; ++c)
      fits = count_between(bounds[c] - margin, bounds[c + 1] + margin) <= most;
    if (fits)
      return bounds;
    // Past the count where a slab's own share is below a tenth of its overlap, more slabs only
    // add overlap.
    if (static_cast<double>(n) / static_cast<double>(count) < 0.1 * static_cast<double>(count_between(-margin, margin)))
      break;
  }
  std::ostringstream message;
  message << "Runs of at most " << most << " points cannot hold an overlap of " << parameters_.overlap
          << " limb radii (R " << radius_ << ") on both sides of a slab; allow more points per run.";
  reportError("segment", message.str());
  return {};
}

template <typename PointT>
bool
ChunkedDecorationSegmentation<PointT>::runChunk(const PointCloudConstPtr& cloud, const pcl::IndicesConstPtr& indices,
                                                const DecorationSegmentationParameters& parameters,
                                                const std::string& name, std::vector<pcl::PointIndices>& parts,
                                                SegmentationChunk& chunk)
{
  const pcl::StopWatch watch;
  DecorationSegmentationPipeline<PointT> pipeline;
  pipeline.setInputCloud(cloud);
  if (indices)
    pipeline.setIndices(indices);
  pipeline.setParameters(parameters);
  if (progress_)
    pipeline.setProgressCallback([this, &name](const std::string& stage) { progress_(name + stage); });
  pipeline.segment(parts);
  chunk.radius = pipeline.getBaseSurface() ? pipeline.getBaseSurface()->getRadius() : 0.;
  chunk.part_count = parts.size();
  chunk.seconds = watch.getTimeSeconds();
  if (!pipeline.getErrorMessage().empty())
    return reportError("segment", name + pipeline.getErrorMessage());
  return true;
}

namespace detail
{
/** \brief The parts of a slabbed cloud: the runs' parts (\a part_count of them, numbered in turn)
 *  joined where two share labelled points, each holding the points of \a finite whose own slab's
 *  run labelled them (\a own_part, by position in \a finite; -1: none), in the order of \a finite.
 *  \a overlap_labels: (position, part) of the labels the other runs gave in an overlap. */
inline std::vector<pcl::PointIndices>
seamedParts(const pcl::Indices& finite, const std::vector<int>& own_part,
            const std::vector<std::pair<std::size_t, int>>& overlap_labels, int part_count)
{
  std::vector<int> parent(static_cast<std::size_t>(part_count));
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [k, id] : overlap_labels)
    if (own_part[k] >= 0)
      unite(parent, own_part[k], id);
  std::vector<pcl::PointIndices> parts;
  std::vector<int> merged(parent.size(), -1);
  for (std::size_t k = 0; k < finite.size(); ++k)
    if (own_part[k] >= 0)
    {
      int& target = merged[static_cast<std::size_t>(findRoot(parent, own_part[k]))];
      if (target < 0)
      {
        target = static_cast<int>(parts.size());
        parts.emplace_back();
      }
      parts[static_cast<std::size_t>(target)].indices.push_back(finite[k]);
    }
  return parts;
}
}  // namespace detail

template <typename PointT>
bool
ChunkedDecorationSegmentation<PointT>::cutSlabs(const pcl::Indices& finite, const std::vector<float>& positions,
                                                float& margin)
{
  std::vector<float> sorted = positions;
  std::sort(sorted.begin(), sorted.end());
  limbRadius(finite, sorted);
  margin = static_cast<float>(parameters_.overlap * radius_);
  const std::vector<float> bounds = slabBoundaries(sorted, margin);
  for (std::size_t c = 0; c + 1 < bounds.size(); ++c)
  {
    SegmentationChunk chunk;
    chunk.begin = bounds[c];
    chunk.end = bounds[c + 1];
    chunks_.push_back(chunk);
  }
  return !bounds.empty();
}

template <typename PointT>
bool
ChunkedDecorationSegmentation<PointT>::runSlabs(const pcl::Indices& finite, const std::vector<float>& positions,
                                                float margin, std::vector<int>& own_part,
                                                std::vector<std::pair<std::size_t, int>>& overlap_labels,
                                                int& part_count)
{
  // Each run; a point's part from its own slab's run, and the parts that two runs find on the
  // same points of an overlap noted for the merge.
  const auto slabOf = [this](float t) {
    std::size_t c = 0;
    while (c + 1 < chunks_.size() && t >= chunks_[c].end)
      ++c;
    return c;
  };
  // A run's ends are cuts of the slabbing, not the limb's ends: the smallest positive end zone,
  // which no part reaches into, keeps the refinement from taking a part that crosses one for a
  // limb's end (a cord running along the limb past a run's end would lose its slab's points).
  // The cloud's own two ends get the rule after the merge (dropEndParts).
  DecorationSegmentationParameters run_parameters = pipeline_parameters_;
  run_parameters.refinement.end_zone = std::numeric_limits<double>::min();
  for (std::size_t c = 0; c < chunks_.size(); ++c)
  {
    SegmentationChunk& chunk = chunks_[c];
    pcl::Indices members, positions_in_finite;
    for (std::size_t k = 0; k < finite.size(); ++k)
      if (positions[k] >= chunk.begin - margin && positions[k] < chunk.end + margin)
      {
        members.push_back(finite[k]);
        positions_in_finite.push_back(static_cast<pcl::index_t>(k));
        chunk.own_points += slabOf(positions[k]) == c;
      }
    std::vector<pcl::PointIndices> run_parts;
    const std::string name = "chunk " + std::to_string(c + 1) + " of " + std::to_string(chunks_.size()) + ": ";
    typename pcl::PointCloud<PointT>::Ptr cloud(new pcl::PointCloud<PointT>);
    pcl::copyPointCloud(*input_, members, *cloud);
    chunk.run_points = members.size();
    if (!runChunk(cloud, nullptr, run_parameters, name, run_parts, chunk))
    {
      chunks_.clear();
      return false;
    }
    for (const pcl::PointIndices& part : run_parts)
    {
      const int id = part_count++;
      for (const auto j : part.indices)
      {
        const std::size_t k = static_cast<std::size_t>(positions_in_finite[static_cast<std::size_t>(j)]);
        if (slabOf(positions[k]) == c)
          own_part[k] = id;
        else
          overlap_labels.emplace_back(k, id);
      }
    }
  }
  return true;
}

template <typename PointT>
void
ChunkedDecorationSegmentation<PointT>::segment(std::vector<pcl::PointIndices>& parts)
{
  parts.clear();
  chunks_.clear();
  centre_ = direction_ = Eigen::Vector3d::Zero();
  radius_ = 0.;
  if (!startCall("segment"))
    return;
  const std::string invalid = detail::firstOutOfRange(parameters_);
  if (!invalid.empty())
  {
    reportError("segment", invalid);
    deinitCompute();
    return;
  }
  const pcl::Indices finite = finiteIndices();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (finite.size() <= parameters_.max_chunk_points)
  {
    // One run, the plain pipeline's, on the input and its indices as they are.
    SegmentationChunk chunk;
    chunk.begin = -kInf;
    chunk.end = kInf;
    chunk.own_points = chunk.run_points = finite.size();
    runChunk(input_, indices_, pipeline_parameters_, "", parts, chunk);
    chunks_.push_back(chunk);
    deinitCompute();
    return;
  }

  // The slabs: across the principal direction, equal point counts, each run an overlap wider.
  principalDirection(finite);
  std::vector<float> positions(finite.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(finite.size()); ++k)
    positions[static_cast<std::size_t>(k)] = along(finite[static_cast<std::size_t>(k)]);
  float margin = 0.f;
  std::vector<int> own_part(finite.size(), -1);
  std::vector<std::pair<std::size_t, int>> overlap_labels;  // (position in finite, part)
  int part_count = 0;
  if (!cutSlabs(finite, positions, margin) ||
      !runSlabs(finite, positions, margin, own_part, overlap_labels, part_count))
  {
    deinitCompute();
    return;
  }

  // The seams: a part of one run and a part of the next that share labelled points are one part.
  parts = detail::seamedParts(finite, own_part, overlap_labels, part_count);
  const auto small = [this](const pcl::PointIndices& part) {
    return part.indices.size() < static_cast<std::size_t>(pipeline_parameters_.min_cluster_size);
  };
  parts.erase(std::remove_if(parts.begin(), parts.end(), small), parts.end());
  for (pcl::PointIndices& part : parts)
    part.header = input_->header;
  dropEndParts(finite, positions, parts);
  for (pcl::PointIndices& part : parts)
    std::sort(part.indices.begin(), part.indices.end());
  std::sort(parts.begin(), parts.end(), detail::largerPart);
  deinitCompute();
}

template <typename PointT>
void
ChunkedDecorationSegmentation<PointT>::dropEndParts(const pcl::Indices& finite, const std::vector<float>& positions,
                                                    std::vector<pcl::PointIndices>& parts) const
{
  // HeightRefinement's rule, along the slabs' direction: a part that reaches into the end zone of
  // one of the cloud's two ends, with half of it within five end zones of that end, is the end.
  const auto extremes = std::minmax_element(positions.begin(), positions.end());
  const float lowest = *extremes.first, highest = *extremes.second;
  const auto zone = [this](const SegmentationChunk& chunk) {
    const double end_zone = pipeline_parameters_.refinement.end_zone;
    return static_cast<float>(end_zone > 0. ? end_zone : 0.3 * (chunk.radius > 0. ? chunk.radius : radius_));
  };
  const float low_zone = zone(chunks_.front()), high_zone = zone(chunks_.back());
  std::vector<float> position_of(input_->size(), 0.f);
  for (std::size_t k = 0; k < finite.size(); ++k)
    position_of[static_cast<std::size_t>(finite[k])] = positions[k];
  const auto at_end = [&](const pcl::PointIndices& part) {
    std::vector<float> t;
    t.reserve(part.indices.size());
    for (const auto i : part.indices)
      t.push_back(position_of[static_cast<std::size_t>(i)]);
    const auto middle = t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2);
    std::nth_element(t.begin(), middle, t.end());
    const float median = *middle;
    const auto [low, high] = std::minmax_element(t.begin(), t.end());
    return (*low < lowest + low_zone && median < lowest + 5.f * low_zone) ||
           (*high > highest - high_zone && median > highest - 5.f * high_zone);
  };
  parts.erase(std::remove_if(parts.begin(), parts.end(), at_end), parts.end());
}
}  // namespace pcl_decoration
