#pragma once
/**
 * \file decoration_candidates.h
 * \brief Decoration region detection in one differentiation graph (paper §3.3-3.4): feature
 *        points, concave areas, start/end candidates, their similarity with the standard form,
 *        and the decoration regions between accepted starts and ends.
 *
 * Reading of the paper (docs/design.md §2). The paper's graph is low where the profile bends (its "concave
 * areas" are the dips of the graph at the edges of a decoration); this project's graph
 * (tangentVariation()) is 0 on a straight profile and grows with the bend, so a paper "concave
 * area" is here a run of samples whose bend |alpha| stands out: its E_min is the sample of the
 * largest bend, E_neg the sample where the run is entered, E_pos where it is left.
 */

#include <pcl_decoration/profile.h>
#include <pcl_decoration/standard_form_template.h>

#include <cstddef>
#include <vector>

namespace pcl_decoration
{
/** \brief Which graph features become start/end candidates (paper §3.3). */
enum class CandidateRule
{
  /** \brief Default, measured: a candidate is an edge of a decoration, i.e. a concave foot
   *  (signed alpha > 0) next to a convex top (signed alpha < 0), both bends at least the level,
   *  at most the edge width apart; foot then top (in l) is a start, top then foot an end. The
   *  level difference across the edge must reach min_step. The
   *  correlation uses the signed graph and a rising or falling template. The candidate lies at
   *  the edge's half-height point (levelDifference()), the ground truth's boundary. */
  FootAndTop,
  /** \brief The paper read literally: the E_pos (start) and E_neg (end) of every concave area
   *  whose E_min passes the level, correlated on the unsigned graph |alpha|. */
  EveryAreaEdge
};

/** \brief A concave area of a graph (paper Fig. 6 (b)): a run of consecutive samples whose bend
 *  has the same sign and at least half the level in magnitude. Indices are graph samples. */
struct ConcaveArea
{
  std::size_t e_neg = 0;  ///< first sample (the graph descends into the paper's dip here)
  std::size_t e_pos = 0;  ///< last sample (the graph rises out of it)
  std::size_t e_min = 0;  ///< sample of the largest |alpha| (the paper's local minimum E_min)
  float alpha = 0.f;      ///< signed alpha at E_min
};

/** \brief A start or end candidate E_k with its similarity mu_k (paper §3.3.2, Fig. 9). */
struct DecorationCandidate
{
  double l = 0.;        ///< position along the profile
  bool start = true;    ///< start (background before it) or end of a decoration region
  double e_min_l = 0.;  ///< position of the nearest E_min outside the region (the extension of §3.4)
  float mu = 0.f;       ///< degree of similarity with the standard form
  float step = 0.f;     ///< FootAndTop: level difference, decoration side above the background side
};

/** \brief A decoration region [start, end] of a profile; on a ring end may exceed the period. */
struct DecorationRegion
{
  double start = 0.;
  double end = 0.;
  float height = 0.f;  ///< the smaller level difference of its start and end (0: unknown)
};

/** \brief Everything the candidate search in one profile needs. */
struct CandidateParameters
{
  CandidateRule rule = CandidateRule::FootAndTop;
  double level = 0.;       ///< smallest bend |alpha| of an E_min (radians)
  double edge_width = 0.;  ///< FootAndTop: largest distance between foot and top
  double min_step = 0.;    ///< FootAndTop: smallest level difference across the edge
  double radius = 0.;      ///< the graph's neighbour radius (for the template's graph)
  double spacing = 0.;     ///< sampling of the template profile
  StandardForm form;       ///< the standard form
};

/** \brief The concave areas of \a graph (runs of |alpha| >= level / 2 of one sign; a NaN sample
 *  ends a run; on a ring, a run across the end and the start is one area). Only areas whose E_min
 *  reaches \a level are returned, in the order of their E_min along l. */
std::vector<ConcaveArea> concaveAreas(const DifferentiationGraph& graph, double level);

/** \brief The level difference across an edge (paper §3.3.1: "the level difference between the
 *  background and decoration region ... is the interesting feature"): a least-squares line through
 *  the profile over \a width on the background side of the \a foot sample, extrapolated under the
 *  samples within \a width / 2 beyond the \a top sample; the median height above it. \a start:
 *  the background lies before the foot (lower l), else after it. NaN without enough samples.
 *  \a half_height, when given, receives the l of the edge's half-height point: the median l of
 *  the samples between foot and top standing a quarter to three quarters of the step above the
 *  line (half-way between foot and top when there are none). */
float levelDifference(const DifferentiationGraph& graph, std::size_t foot, std::size_t top, bool start, double width,
                      double* half_height = nullptr);

/** \brief The start/end candidates of \a graph under \a parameters.rule, each with its mu_k
 *  against the standard-form templates \a rising and \a falling (from standardFormTemplate(),
 *  the signed ones for FootAndTop, the unsigned one twice for EveryAreaEdge). */
std::vector<DecorationCandidate> decorationCandidates(const DifferentiationGraph& graph,
                                                      const CandidateParameters& parameters,
                                                      const std::vector<float>& rising,
                                                      const std::vector<float>& falling);

/** \brief The decoration regions (paper §3.3.2-3.4): every accepted start (mu_k > threshold)
 *  immediately followed, along l (round a ring), by an accepted end at most \a max_length
 *  further; with \a extend_to_minimum, start and end move out to their nearest E_min. */
std::vector<DecorationRegion> decorationRegions(const std::vector<DecorationCandidate>& candidates, double threshold,
                                                double period, double max_length, bool extend_to_minimum);

/** \brief The heights of the samples of one decoration region above the profile's background
 *  under it (beyond the paper, for the local half-peak rule of TemplateDecorationSegmentation). */
struct RegionHeights
{
  std::vector<std::size_t> samples;  ///< graph samples inside the region, in the order of l
  std::vector<float> heights;        ///< height of each above the background line (profile units)
  float peak = 0.f;                  ///< largest mean height over a window of the smoothing width
  bool measured = false;             ///< false: too few background samples, heights and peak 0
};

/** \brief The samples of \a graph inside \a region and their heights above its background: a
 *  line d = c + g l through the samples within \a background_width outside the region on both
 *  sides, fitted by least squares and refitted three times without the samples more than two
 *  robust deviations (1.4826 MAD) above it (a neighbouring decoration only ever stands above the
 *  background). The peak is the largest mean height over a window of \a smoothing (full width)
 *  along l, robust to single noisy samples; each sample's own height is not smoothed (a mean over
 *  a convex cross-section would lower its rim). Unmeasured with fewer than four background
 *  samples. */
RegionHeights regionHeights(const DifferentiationGraph& graph, const DecorationRegion& region, double background_width,
                            double smoothing);

/** \brief Set flags[graph.indices[k]] for every sample k of \a graph inside one of \a regions;
 *  with \a heights, raise heights[graph.indices[k]] to the region's height. */
void markRegions(const DifferentiationGraph& graph, const std::vector<DecorationRegion>& regions,
                 std::vector<unsigned char>& flags, std::vector<float>* heights = nullptr);
}  // namespace pcl_decoration
