#pragma once
/**
 * \file chunked_decoration_segmentation.h
 * \brief ChunkedDecorationSegmentation: the whole pipeline on a cloud too big for one run, in
 *        overlapping slabs along the limb, each slab a normal run, the seams merged.
 */

#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/parameter_table.h>
#include <pcl_decoration/stage.h>

#include <pcl/pcl_base.h>
#include <pcl/PointIndices.h>

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief How ChunkedDecorationSegmentation cuts a cloud. */
struct ChunkParameters
{
  /** Most points one run may hold, its overlap included; a cloud with no more finite points is
   *  one run, the plain pipeline's. 8M: one run of that size peaks near 2 GB. */
  std::size_t max_chunk_points = 8000000;
  /** The overlap on each side of a slab's own part, in limb radii: each run sees the body and
   *  the decoration on both sides of its slab, so that a part that crosses a seam is judged whole
   *  (the 0.8 R bracelet) and the base surface is fitted past the seam. A run holds its slab and
   *  up to twice this, so slabs pay off on limbs much longer than 2 R (design.md §1). */
  double overlap = 1.;
};

/** \brief The fields of ChunkParameters (names and ranges), for parameterTable(). */
ParameterTable<ChunkParameters> parameterFields(const ChunkParameters*);

/** \brief One slab of the last ChunkedDecorationSegmentation::segment(). */
struct SegmentationChunk
{
  double begin = 0.;           ///< where the slab's own points start along the direction (-inf: the first)
  double end = 0.;             ///< where they end (+inf: the last)
  std::size_t own_points = 0;  ///< points whose labels come from this run
  std::size_t run_points = 0;  ///< points of the run, the overlap included
  std::size_t part_count = 0;  ///< parts the run found
  double radius = 0.;          ///< the limb radius of the run's base surface (0: none)
  double seconds = 0.;         ///< the run's wall-clock time
};

/**
 * \brief The decoration of a limb too dense for one run of DecorationSegmentationPipeline, found
 *        in slabs along the limb.
 *
 * The paper (§3) segments a limb in one piece; a scan of 30M-100M points does not fit one run's
 * memory (about 230 bytes a point). Every stage of the pipeline is local along the limb except the
 * axis and the base surface, which a slab of a few radii still gives (a short limb is centred from
 * its normals, MedialAxisEstimation). So the cloud is cut across its principal direction into
 * slabs of equal point counts, each widened by ChunkParameters::overlap limb radii on both sides
 * and segmented as a cloud of its own; a point's label comes from the run of the slab it belongs
 * to. Parts that two runs find on the same points of an overlap are one part; parts smaller than
 * the pipeline's min_cluster_size after the merge are background. A run's ends are mostly cuts of
 * the slabbing, so the runs leave out HeightRefinement's rule that a part at a limb's end is the
 * end; it is applied to the merged parts at the cloud's own two ends, along the direction. The limb radius for the overlap
 * is the median, over 32 slabs, of the median distance of a slab's points from its centroid across
 * the direction (computed on a sample of about 200k points chosen by a hash of their coordinates).
 * A cloud that fits one run (max_chunk_points) is the plain pipeline's run, label for label.
 * Deterministic for any thread count.
 *
 * \code
 * pcl_decoration::ChunkedDecorationSegmentation<pcl::PointXYZ> chunked;
 * chunked.setInputCloud (cloud);                  // e.g. 40M points of an arm
 * pcl_decoration::ChunkParameters chunking;
 * chunking.max_chunk_points = 8000000;
 * chunked.setParameters (chunking);
 * std::vector<pcl::PointIndices> parts;
 * chunked.segment (parts);                        // largest part first, as the pipeline's
 * for (const auto& c : chunked.getChunks ())
 *   std::cout << c.run_points << " points in " << c.seconds << " s\n";
 * \endcode
 */
template <typename PointT>
class ChunkedDecorationSegmentation : public Stage<ChunkedDecorationSegmentation<PointT>, pcl::PCLBase<PointT>>,
                                      public ParameterSet<ChunkParameters>
{
public:
  using Ptr = std::shared_ptr<ChunkedDecorationSegmentation<PointT>>;
  using ConstPtr = std::shared_ptr<const ChunkedDecorationSegmentation<PointT>>;
  ChunkedDecorationSegmentation() = default;

  /** \brief The parameters of every run (DecorationSegmentationPipeline::setParameters). */
  void
  setPipelineParameters(const DecorationSegmentationParameters& parameters)
  {
    pipeline_parameters_ = parameters;
  }
  const DecorationSegmentationParameters&
  getPipelineParameters() const
  {
    return pipeline_parameters_;
  }
  /** \brief Called with each stage's name as it starts, "chunk k of n: " before a run's stages
   *  (DecorationSegmentationPipeline::setProgressCallback). */
  void
  setProgressCallback(std::function<void(const std::string&)> progress)
  {
    progress_ = std::move(progress);
  }

  /** \brief Segments the cloud; \a parts: the decoration parts, largest first, each sorted by index. */
  void segment(std::vector<pcl::PointIndices>& parts);

  /** \brief The slabs of the last segment(), along the direction (one for a cloud that fits a run). */
  const std::vector<SegmentationChunk>&
  getChunks() const
  {
    return chunks_;
  }
  /** \brief The unit direction the slabs are cut across (the cloud's principal direction; zero
   *  when the cloud was one run). */
  const Eigen::Vector3d&
  getDirection() const
  {
    return direction_;
  }
  /** \brief The limb radius the overlap was measured in (0 when the cloud was one run). */
  double
  getRadius() const
  {
    return radius_;
  }

  static std::string
  getClassName()
  {
    return "ChunkedDecorationSegmentation";
  }

protected:
  PCL_DECORATION_STAGE_USING(Stage<ChunkedDecorationSegmentation<PointT>, pcl::PCLBase<PointT>>);

private:
  using PointCloudConstPtr = typename pcl::PointCloud<PointT>::ConstPtr;
  /** \brief One pipeline run with \a parameters on \a cloud (\a indices of it; nullptr: all),
   *  its parts in \a parts, its radius, parts and time in \a chunk. False (error set, prefixed by
   *  \a name) when it fails. */
  bool runChunk(const PointCloudConstPtr& cloud, const pcl::IndicesConstPtr& indices,
                const DecorationSegmentationParameters& parameters, const std::string& name,
                std::vector<pcl::PointIndices>& parts, SegmentationChunk& chunk);
  /** \brief The centroid and principal direction of the points \a finite, into centre_, direction_. */
  void principalDirection(const pcl::Indices& finite);
  /** \brief The position of input point \a index along direction_. */
  float along(pcl::index_t index) const;
  /** \brief The limb radius from the slabs of \a sorted_along (the finite points' positions,
   *  ascending), into radius_. */
  void limbRadius(const pcl::Indices& finite, const std::vector<float>& sorted_along);
  /** \brief The slabs' boundaries (count + 1 of them, the first -inf and the last +inf): the fewest
   *  equal-count slabs whose runs, \a margin wider on each side, hold at most max_chunk_points;
   *  empty (error set) when no count does. */
  std::vector<float> slabBoundaries(const std::vector<float>& sorted_along, float margin);
  /** \brief The slabs (chunks_, their bounds) of the points \a finite at their \a positions along
   *  the direction, with limbRadius and slabBoundaries; \a margin gets the overlap on each side.
   *  False (error set) when the limb is too short for runs of max_chunk_points. */
  bool cutSlabs(const pcl::Indices& finite, const std::vector<float>& positions, float& margin);
  /** \brief Runs the pipeline on each slab with its \a margin of overlap. Every run's parts are
   *  numbered in turn (\a part_count of them); \a own_part (by position in \a finite) gets the
   *  part a point has in its own slab's run, \a overlap_labels the (position, part) pairs it has
   *  in a neighbouring run's overlap, for the seams. False (error set, chunks_ cleared) when a run
   *  fails. */
  bool runSlabs(const pcl::Indices& finite, const std::vector<float>& positions, float margin,
                std::vector<int>& own_part, std::vector<std::pair<std::size_t, int>>& overlap_labels, int& part_count);
  /** \brief Removes the \a parts (input indices) at either end of the cloud by HeightRefinement's
   *  end rule, along the direction (\a positions: those of the points \a finite); the runs leave
   *  it out at their ends, most of which are cuts of the slabbing. */
  void dropEndParts(const pcl::Indices& finite, const std::vector<float>& positions,
                    std::vector<pcl::PointIndices>& parts) const;

  DecorationSegmentationParameters pipeline_parameters_;
  std::function<void(const std::string&)> progress_;
  std::vector<SegmentationChunk> chunks_;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();
  double radius_ = 0.;
};
}  // namespace pcl_decoration

// Template body: impl/chunked_decoration_segmentation.hpp, instantiated in src/ for PointXYZ,
// PointXYZI, PointXYZRGB, PointNormal and PointXYZL.
