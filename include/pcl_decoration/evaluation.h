#pragma once
/**
 * \file evaluation.h
 * \brief Evaluation of a decoration labelling against ground truth (paper §3.4 and §4.1, docs/design.md §2
 *        and §4): undetected and over-detected points, the error ratio, accuracy, IoU and F1.
 */

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_decoration
{
/** \brief Figures of one labelling against its ground truth. A point is decoration where its
 *  label is not 0. The paper calls U_N / N "FP" and O_N / N "FN" (swapped against the usual
 *  names); here they are \a undetected_ratio and \a overdetected_ratio. */
struct SegmentationScore
{
  std::size_t points = 0;           ///< all points compared
  std::size_t N = 0;                ///< ground-truth decoration points
  std::size_t U_N = 0;              ///< ground-truth decoration labelled background (undetected)
  std::size_t O_N = 0;              ///< ground-truth background labelled decoration (over-detected)
  double undetected_ratio = 0.;     ///< U_N / N
  double overdetected_ratio = 0.;   ///< O_N / N
  double ER = 0.;                   ///< (U_N + O_N) / N
  double accuracy = 0.;             ///< 1 - ER
  double IoU = 0.;                  ///< |GT and predicted| / |GT or predicted|
  double F1 = 0.;                   ///< 2 TP / (2 TP + U_N + O_N)
  std::size_t gt_parts = 0;         ///< distinct non-zero ground-truth labels
  std::size_t predicted_parts = 0;  ///< distinct non-zero predicted labels

  /** \brief One JSON line (docs/design.md §4): N, U_N, O_N, ER, accuracy, IoU, F1, then undetected_ratio,
   *  overdetected_ratio, points, gt_parts, predicted_parts. JSON has no infinity: an infinite
   *  ratio (N = 0) is written as null. With no decoration in either labelling IoU = F1 = 1. */
  std::string toJson() const;
};

/** \brief Score predicted labels against ground-truth labels of the same points, in the same
 *  order. Throws std::invalid_argument when the sizes differ. With N = 0 the ratios are 0 when
 *  nothing is predicted and +inf otherwise (as (U_N + O_N) / N is). */
SegmentationScore evaluateLabels(const std::vector<std::uint32_t>& ground_truth,
                                 const std::vector<std::uint32_t>& predicted);

/** \brief Ground-truth parts found: the distinct non-zero ground-truth labels at least \a min_recall
 *  of whose points are labelled decoration (any non-zero label) in \a predicted. A part split into
 *  several predicted parts (a bead row, one part per bead) still counts once; a part mostly missed
 *  does not, whatever the number of predicted parts. Throws std::invalid_argument when the sizes
 *  differ or \a min_recall is not in (0, 1]. */
std::size_t foundParts(const std::vector<std::uint32_t>& ground_truth, const std::vector<std::uint32_t>& predicted,
                       double min_recall = 0.5);

/** \brief Score two labelled clouds of the same points. Throws std::invalid_argument when their
 *  point counts differ, any point's coordinates differ by more than \a tolerance (absolute,
 *  per coordinate; NaN matches NaN), or \a tolerance is negative or NaN. */
SegmentationScore evaluateClouds(const pcl::PointCloud<pcl::PointXYZL>& ground_truth,
                                 const pcl::PointCloud<pcl::PointXYZL>& predicted, double tolerance = 1e-6);
}  // namespace pcl_decoration
