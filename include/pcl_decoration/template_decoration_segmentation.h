#pragma once
/**
 * \file template_decoration_segmentation.h
 * \brief Decoration region detection with the template of the standard form (paper §3.3-3.4,
 *        docs/design.md §2): the decoration points of a limb from the differentiation graphs of its rings
 *        (u-direction) and strips (v-direction), as a pcl::FilterIndices.
 */

#include <pcl_decoration/decoration_candidates.h>
#include <pcl_decoration/differentiation_graph_feature.h>
#include <pcl_decoration/parameter_table.h>
#include <pcl_decoration/point_types.h>
#include <pcl_decoration/rectangular_surface_classification.h>
#include <pcl_decoration/stage.h>
#include <pcl_decoration/standard_form_template.h>

#include <pcl/filters/filter_indices.h>

#include <memory>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief All parameters of TemplateDecorationSegmentation. Zero lengths mean: derive from the
 *  cloud (h the median point spacing, r the graph's neighbour radius, R a profile's median d). */
struct TemplateSegmentationParameters
{
  double threshold = 0.6;  ///< smallest similarity mu_k of a start or end (paper: 0.3; design.md §2.6)
  CandidateRule rule = CandidateRule::FootAndTop;  ///< which graph features are candidates
  bool extend_to_minimum = false;                  ///< move start and end out to the nearest E_min (paper §3.4)
  double level = 0.;                               ///< smallest bend |alpha| of an E_min (radians); 0: from the noise
  double level_sigmas = 4.;       ///< with level 0: this many robust deviations of alpha (per direction)
  double min_level = 0.25;        ///< with level 0: at least this (radians)
  double min_step = 0.;           ///< FootAndTop: smallest level difference across an edge; 0: 1.5 h
  double radius = 0.;             ///< graph neighbour radius r; 0: 12 h (ignored with given graphs)
  double ramp_half_width = 0.;    ///< a of the standard form; 0: 2 h
  double window_half_width = 0.;  ///< b of the standard form; 0: a + 2 r
  double step_height = 0.;        ///< d_l of the standard form; 0: 4 h
  int half_samples = 16;          ///< N, the template has 2N + 1 samples
  double edge_width = 0.;         ///< FootAndTop: largest foot-to-top distance; 0: 2 r
  double max_region_length = 0.;  ///< longest region along a profile; 0: R
  bool use_rings = true;          ///< detect in the u-direction (rings: cords, beads)
  bool use_strips = true;         ///< detect in the v-direction (strips: bands, cords, beads)
  double peak_fraction =
      0.5;  ///< local half-peak rule (beyond the paper): keep a point at this fraction of its local peak; 0: off
  double peak_smoothing = 0.;  ///< window of a region's peak (mean height over it); 0: 6 h
  double peak_radius = 0.;     ///< search radius of the other direction's peaks; 0: r
};

/** \brief The fields of TemplateSegmentationParameters (names, ranges, the tools' options), for parameterTable(). */
ParameterTable<TemplateSegmentationParameters> parameterFields(const TemplateSegmentationParameters*);

namespace detail
{
/** \brief The first field of \a p out of its range, named (parameterOutOfRange), or an empty
 *  string. */
std::string invalidParameter(const TemplateSegmentationParameters& p);
}  // namespace detail

/** \brief The lengths actually used by the last filter() call. */
struct TemplateSegmentationScale
{
  double spacing = 0.;  ///< h
  double radius = 0.;   ///< r
  StandardForm form;    ///< a, b, d_l, N
  double edge_width = 0.;
  double min_step = 0.;
  double ring_level = 0.;   ///< level used in the rings
  double strip_level = 0.;  ///< level used in the strips
  double peak_smoothing = 0.;
  double peak_radius = 0.;
};

/** \brief TemplateDecorationSegmentation finds the decoration points of a limb from the
 *  differentiation graphs (paper §3.2) of its u-profiles (rings) and v-profiles (strips), by the
 *  template of the standard form (paper §3.3-3.4):
 *
 *  1. in each graph, the feature points (E_min, E_pos, E_neg) and concave areas (concaveAreas());
 *  2. the start/end candidates (decorationCandidates(), CandidateRule): by default an edge
 *     counts only where a clear concave foot lies next to a clear convex top (docs/design.md §6); the
 *     literal rule takes both edges of every concave area whose E_min passes the level;
 *  3. the similarity mu_k of the graph around each candidate, resampled at 2N + 1 samples over
 *     [-b, b], with the standard form's graph s_i computed by the same tangentVariation() code
 *     (standardFormTemplate(); Eq. 2 read as the normalised zero-mean correlation, docs/design.md §2);
 *  4. a start with mu_k > threshold (default 0.6, the paper's 0.3 is an option) followed by an end with mu_k > threshold bounds
 *     a decoration region (decorationRegions(); optionally extended to the nearest E_min, §3.4);
 *  5. the union of the u- and v-direction regions is the decoration;
 *  6. beyond the paper, the local half-peak rule (TemplateSegmentationParameters::peak_fraction, default 0.5): the ground truth
 *     of a decoration is where it stands above half of its own local peak, and a profile that cuts
 *     a small blob (a bead) off its crest sees a lower bump whose half-height region lies outside
 *     that boundary. So every point of a region gets its height above the profile's background
 *     (regionHeights()) and the region's peak; a point's local peak is the largest peak of the
 *     regions that hold it and, where only one direction holds it, also of the other direction's
 *     regions within peak_radius (the profiles crossing the blob through its crest); a point stays
 *     decoration where its height reaches peak_fraction of that local peak.
 *
 *  filter(indices) gives the decoration points among the indices, setNegative(true) the
 *  background (the exact complement: non-finite points are background), getRemovedIndices() the
 *  other side, setKeepOrganized as in PCL. Input: the cloud and its profiles (setProfiles: the
 *  graphs are then computed here, signed, radius 12 h) or ready signed graphs
 *  (setDifferentiationGraphs, e.g. DifferentiationGraphFeature::getRingGraphs with
 *  setSignedAngle(true)). The candidates and their mu_k stay inspectable after filter().
 *
 *  Why the defaults differ from the paper's literal reading (docs/design.md §2.5-2.8): the literal
 *  candidate rule lets noise correlate with the template and pairs the wrong edges; extending to
 *  E_min moves the boundaries from the half-height edge to the foot of the bevel. Both are
 *  options, off by default. The amplitude gates (level from the noise, min_step) do the work that
 *  mu_k cannot: on a plain tube noise reaches mu_k > 0.6 as easily as an edge does. The local
 *  half-peak rule keeps a bead's flanks out of the union of a ring and a strip that cut the bead
 *  off its crest; it reads the peak of the other direction's regions only, since an ornamented
 *  band's troughs stand near half of its crests.
 *  Deterministic for any thread count.
 *
 * \code
 * pcl_decoration::TemplateDecorationSegmentation<pcl::PointXYZ> tds;
 * tds.setInputCloud (cloud);
 * tds.setProfiles (rsc.getProfiles ());   // a RectangularSurfaceClassification's result
 * pcl_decoration::TemplateSegmentationParameters parameters;
 * parameters.threshold = 0.6;             // the default; the paper's is 0.3
 * tds.setParameters (parameters);
 * pcl::Indices decoration, background;
 * tds.filter (decoration);
 * tds.setNegative (true);
 * tds.filter (background);
 * const auto& candidates = tds.getStripCandidates (0);  // l, start/end, mu_k
 * \endcode
 */
template <typename PointT>
class TemplateDecorationSegmentation : public Stage<TemplateDecorationSegmentation<PointT>, pcl::FilterIndices<PointT>>,
                                       public ParameterSet<TemplateSegmentationParameters>
{
public:
  using Ptr = std::shared_ptr<TemplateDecorationSegmentation<PointT>>;
  using ConstPtr = std::shared_ptr<const TemplateDecorationSegmentation<PointT>>;
  using Graphs = std::vector<DifferentiationGraph>;

  TemplateDecorationSegmentation(bool extract_removed_indices = false)
    : Stage<TemplateDecorationSegmentation<PointT>, pcl::FilterIndices<PointT>>(extract_removed_indices)
  {
    this->filter_name_ = "TemplateDecorationSegmentation";
  }

  using pcl::FilterIndices<PointT>::getClassName;
  using pcl::FilterIndices<PointT>::filter;
  /** \brief The decoration (or, with setNegative, the background) among the indices; empty on
   *  bad input (PCL's own filter(indices) would leave it untouched when there is no input). */
  void
  filter(pcl::Indices& indices)
  {
    indices.clear();
    pcl::FilterIndices<PointT>::filter(indices);
  }

  /** \brief The rings and strips of the input cloud (RectangularSurfaceClassification::getProfiles);
   *  their signed graphs are computed at filter() time. Clears given graphs. */
  void
  setProfiles(const RectangularSurfaceProfiles::ConstPtr& profiles)
  {
    profiles_ = profiles;
    given_rings_.reset();
    given_strips_.reset();
  }
  RectangularSurfaceProfiles::ConstPtr
  getProfiles() const
  {
    return profiles_;
  }

  /** \brief Ready signed differentiation graphs of the rings and strips (indices into the input
   *  cloud) with the radius they were computed with and, optionally, the point spacing h (0:
   *  estimated from the cloud). Clears given profiles. */
  void
  setDifferentiationGraphs(Graphs rings, Graphs strips, double radius, double spacing = 0.)
  {
    given_rings_ = std::make_shared<const Graphs>(std::move(rings));
    given_strips_ = std::make_shared<const Graphs>(std::move(strips));
    given_radius_ = radius;
    given_spacing_ = spacing;
    profiles_.reset();
  }

  /** \brief Candidates (with mu_k) and regions of ring i / strip j after filter(). */
  const std::vector<DecorationCandidate>&
  getRingCandidates(std::size_t i) const
  {
    return ring_candidates_.at(i);
  }
  const std::vector<DecorationCandidate>&
  getStripCandidates(std::size_t j) const
  {
    return strip_candidates_.at(j);
  }
  const std::vector<DecorationRegion>&
  getRingRegions(std::size_t i) const
  {
    return ring_regions_.at(i);
  }
  const std::vector<DecorationRegion>&
  getStripRegions(std::size_t j) const
  {
    return strip_regions_.at(j);
  }
  std::size_t
  getRingCount() const
  {
    return ring_candidates_.size();
  }
  std::size_t
  getStripCount() const
  {
    return strip_candidates_.size();
  }
  /** \brief The graphs used by the last filter() (given or computed). */
  const Graphs&
  getRingGraphs() const
  {
    return rings_ ? *rings_ : empty_;
  }
  const Graphs&
  getStripGraphs() const
  {
    return strips_ ? *strips_ : empty_;
  }
  /** \brief Lengths used by the last filter(). */
  const TemplateSegmentationScale&
  getScale() const
  {
    return scale_;
  }
  /** \brief The templates s_i of the last filter() (start and end). */
  const std::vector<float>&
  getRisingTemplate() const
  {
    return rising_;
  }
  const std::vector<float>&
  getFallingTemplate() const
  {
    return falling_;
  }
  /** \brief Per input point, the largest height (level difference) of the regions that hold it
   *  after filter(); 0 outside every region. */
  const std::vector<float>&
  getRegionHeights() const
  {
    return heights_;
  }
  /** \brief Per input point after filter(): its largest height above the background in the
   *  regions that hold it (NaN outside every measured region), and its local peak (0 outside);
   *  both empty when the local half-peak rule is off (peak_fraction 0). */
  const std::vector<float>&
  getPointHeights() const
  {
    return point_heights_;
  }
  const std::vector<float>&
  getLocalPeaks() const
  {
    return local_peaks_;
  }

protected:
  PCL_DECORATION_STAGE_USING(Stage<TemplateDecorationSegmentation<PointT>, pcl::FilterIndices<PointT>>);
  using StageBase::extract_removed_indices_;
  using StageBase::negative_;
  using StageBase::removed_indices_;

  void applyFilter(pcl::Indices& indices) override;

private:
  /** \brief Checks the input and derives the scale; false (error_ set) on bad input. */
  bool prepare();
  /** \brief Candidates and regions of one graph. */
  void detect(const DifferentiationGraph& graph, double level, std::vector<DecorationCandidate>& candidates,
              std::vector<DecorationRegion>& regions) const;
  /** \brief The level of one direction: given, or from the noise of its graphs. */
  double levelOf(const Graphs& graphs) const;
  /** \brief The local half-peak rule on the marked points: clears decoration[i] where the point
   *  stands lower than peak_fraction of its local peak (fills point_heights_, local_peaks_). */
  void applyPeakRule(std::vector<unsigned char>& decoration);

  RectangularSurfaceProfiles::ConstPtr profiles_;
  std::shared_ptr<const Graphs> given_rings_, given_strips_;
  double given_radius_ = 0., given_spacing_ = 0.;

  std::shared_ptr<const Graphs> rings_, strips_;
  Graphs empty_;
  TemplateSegmentationScale scale_;
  std::vector<float> rising_, falling_;
  std::vector<float> heights_, point_heights_, local_peaks_;
  std::vector<std::vector<DecorationCandidate>> ring_candidates_, strip_candidates_;
  std::vector<std::vector<DecorationRegion>> ring_regions_, strip_regions_;
};
}  // namespace pcl_decoration

// The template bodies are in impl/template_decoration_segmentation.hpp, instantiated in
// src/template_decoration_segmentation.cpp for pcl::PointXYZ, PointXYZI, PointXYZRGB, PointNormal
// and PointXYZL; include the .hpp for other point types.
