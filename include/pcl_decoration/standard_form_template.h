#pragma once
/**
 * \file standard_form_template.h
 * \brief The decoration feature of the standard form (paper §3.3.1, Fig. 7) and the degree of
 *        similarity mu_k of a differentiation graph around a candidate with it (§3.3.2, Eq. 2).
 */

#include <pcl_decoration/profile.h>

#include <vector>

namespace pcl_decoration
{
/** \brief The standard form of a decoration boundary (paper §3.3.1, Fig. 7 (c)): a linear level
 *  step, background (d = 0) on [-b, -a], a ramp of height \a level (d_l) on [-a, a], decoration
 *  (d = d_l) on [a, b]; its graph is resampled at 2N + 1 samples over [-b, b]. Lengths are in the
 *  units of the profiles. */
struct StandardForm
{
  double a = 0.;          ///< half width of the ramp
  double b = 0.;          ///< half width of the window, b > a
  double level = 0.;      ///< d_l, height of the step
  int half_samples = 16;  ///< N
};

/** \brief The standard-form profile (l, d), sampled every \a spacing over [-b - radius, b + radius]
 *  (so that its graph is defined over all of [-b, b]). \a rising: background on the left, as at
 *  the start of a decoration; otherwise mirrored (the end). */
Profile standardFormProfile(const StandardForm& form, double radius, double spacing, bool rising);

/** \brief s_i, i = -N..N: the differentiation graph of the standard form, computed by the same
 *  code as the data (tangentVariation() with the same \a radius and sign convention), resampled
 *  at 2N + 1 equally spaced positions over [-b, b] (paper Fig. 7 (d), 8 (c)).
 *  Empty on a nonsensical form (a <= 0, b <= a, level <= 0, N < 1) or radius/spacing <= 0. */
std::vector<float> standardFormTemplate(const StandardForm& form, double radius, double spacing, bool signed_angle,
                                        bool rising);

/** \brief The graph's value at \a l by linear interpolation between the samples around it (a
 *  ring's l wraps round its period). A NaN neighbour gives the other one's value; NaN outside an
 *  open profile or where both are NaN. \a use_magnitude: |alpha| (the paper's unsigned graph). */
float graphValueAt(const DifferentiationGraph& graph, double l, bool use_magnitude);

/** \brief u_i, i = -N..N: \a graph resampled by linear interpolation at 2N + 1 equally spaced
 *  positions over [centre - half_width, centre + half_width] (paper Fig. 8 (b)); NaN where it is
 *  undefined. */
std::vector<float> resampleGraph(const DifferentiationGraph& graph, double centre, double half_width, int half_samples,
                                 bool use_magnitude);

/** \brief The degree of similarity mu_k of paper Eq. 2, which the text garbles; read as the
 *  normalised zero-mean correlation (docs/design.md §2)
 *    mu = sum (u_i - mean u)(s_i - mean s) / sqrt (sum (u_i - mean u)^2 sum (s_i - mean s)^2),
 *  in [-1, 1], over the pairs where both are finite. Returns 0 when fewer than two thirds of
 *  the pairs are finite or either side is constant; throws nothing. */
double templateCorrelation(const std::vector<float>& u, const std::vector<float>& s);
}  // namespace pcl_decoration
