/**
 * \file evaluation.cpp
 * \brief Scores of a decoration labelling against ground truth (paper §3.4 and §4.1, docs/design.md §2, §4).
 */

#include <pcl_decoration/evaluation.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace pcl_decoration
{
namespace
{
/** \brief A point is decoration where its label is not 0. */
inline bool
isDecoration(std::uint32_t label)
{
  return label != 0;
}

/** \brief Number of distinct non-zero labels. */
std::size_t
countParts(const std::vector<std::uint32_t>& labels)
{
  std::set<std::uint32_t> parts;
  for (const std::uint32_t label : labels)
    if (isDecoration(label))
      parts.insert(label);
  return parts.size();
}

/** \brief \a numerator / \a denominator, with 0 / 0 = 0 and x / 0 = +inf (docs/design.md §2: the ratios over N). */
double
ratioOverN(std::size_t numerator, std::size_t denominator)
{
  if (denominator == 0)
    return numerator == 0 ? 0. : std::numeric_limits<double>::infinity();
  return static_cast<double>(numerator) / static_cast<double>(denominator);
}

/** \brief A JSON number; non-finite values (an infinite ratio when N = 0) are written as null,
 *  since JSON has no infinity. */
std::string
jsonNumber(double value)
{
  if (!std::isfinite(value))
    return "null";
  std::ostringstream out;
  out << std::setprecision(10) << value;
  return out.str();
}

/** \brief Two coordinates match when equal, both NaN, or within \a tolerance. */
inline bool
sameCoordinate(float a, float b, double tolerance)
{
  if (std::isnan(a) || std::isnan(b))
    return std::isnan(a) && std::isnan(b);
  return a == b || std::abs(static_cast<double>(a) - static_cast<double>(b)) <= tolerance;
}
}  // namespace

std::string
SegmentationScore::toJson() const
{
  std::ostringstream out;
  out << "{\"N\": " << N << ", \"U_N\": " << U_N << ", \"O_N\": " << O_N << ", \"ER\": " << jsonNumber(ER)
      << ", \"accuracy\": " << jsonNumber(accuracy) << ", \"IoU\": " << jsonNumber(IoU)
      << ", \"F1\": " << jsonNumber(F1) << ", \"undetected_ratio\": " << jsonNumber(undetected_ratio)
      << ", \"overdetected_ratio\": " << jsonNumber(overdetected_ratio) << ", \"points\": " << points
      << ", \"gt_parts\": " << gt_parts << ", \"predicted_parts\": " << predicted_parts << "}";
  return out.str();
}

SegmentationScore
evaluateLabels(const std::vector<std::uint32_t>& ground_truth, const std::vector<std::uint32_t>& predicted)
{
  if (ground_truth.size() != predicted.size())
  {
    std::ostringstream message;
    message << "evaluateLabels: " << ground_truth.size() << " ground-truth labels but " << predicted.size()
            << " predicted labels";
    throw std::invalid_argument(message.str());
  }

  SegmentationScore score;
  score.points = ground_truth.size();
  std::size_t true_positives = 0;
  for (std::size_t i = 0; i < ground_truth.size(); ++i)
  {
    const bool gt = isDecoration(ground_truth[i]);
    const bool pred = isDecoration(predicted[i]);
    score.N += gt;
    score.U_N += gt && !pred;
    score.O_N += !gt && pred;
    true_positives += gt && pred;
  }

  score.undetected_ratio = ratioOverN(score.U_N, score.N);
  score.overdetected_ratio = ratioOverN(score.O_N, score.N);
  score.ER = ratioOverN(score.U_N + score.O_N, score.N);
  score.accuracy = 1. - score.ER;
  // With nothing decorated in either labelling they agree perfectly: IoU = F1 = 1.
  const std::size_t union_size = true_positives + score.U_N + score.O_N;
  score.IoU = union_size == 0 ? 1. : static_cast<double>(true_positives) / static_cast<double>(union_size);
  const std::size_t f1_denominator = 2 * true_positives + score.U_N + score.O_N;
  score.F1 = f1_denominator == 0 ? 1. : 2. * static_cast<double>(true_positives) / static_cast<double>(f1_denominator);
  score.gt_parts = countParts(ground_truth);
  score.predicted_parts = countParts(predicted);
  return score;
}

std::size_t
foundParts(const std::vector<std::uint32_t>& ground_truth, const std::vector<std::uint32_t>& predicted,
           double min_recall)
{
  if (ground_truth.size() != predicted.size())
    throw std::invalid_argument("foundParts: " + std::to_string(ground_truth.size()) + " ground-truth labels but " +
                                std::to_string(predicted.size()) + " predicted labels");
  if (!(min_recall > 0. && min_recall <= 1.))
    throw std::invalid_argument("foundParts: min_recall must lie in (0, 1]");
  // Per ground-truth part: its points, and those of them labelled decoration.
  std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> parts;
  for (std::size_t i = 0; i < ground_truth.size(); ++i)
    if (isDecoration(ground_truth[i]))
    {
      auto& [points, detected] = parts[ground_truth[i]];
      ++points;
      detected += isDecoration(predicted[i]) ? 1 : 0;
    }
  std::size_t found = 0;
  for (const auto& part : parts)
    found += static_cast<double>(part.second.second) >= min_recall * static_cast<double>(part.second.first) ? 1 : 0;
  return found;
}

SegmentationScore
evaluateClouds(const pcl::PointCloud<pcl::PointXYZL>& ground_truth, const pcl::PointCloud<pcl::PointXYZL>& predicted,
               double tolerance)
{
  if (!(tolerance >= 0.))  // NaN would let every point match
    throw std::invalid_argument("evaluateClouds: the tolerance must be a number >= 0");
  if (ground_truth.size() != predicted.size())
  {
    std::ostringstream message;
    message << "evaluateClouds: the ground truth has " << ground_truth.size() << " points, the prediction "
            << predicted.size() << ": not the same points";
    throw std::invalid_argument(message.str());
  }
  std::vector<std::uint32_t> gt_labels(ground_truth.size()), predicted_labels(predicted.size());
  for (std::size_t i = 0; i < ground_truth.size(); ++i)
  {
    const pcl::PointXYZL& a = ground_truth[i];
    const pcl::PointXYZL& b = predicted[i];
    if (!sameCoordinate(a.x, b.x, tolerance) || !sameCoordinate(a.y, b.y, tolerance) ||
        !sameCoordinate(a.z, b.z, tolerance))
    {
      std::ostringstream message;
      message << std::setprecision(9) << "evaluateClouds: point " << i << " differs: (" << a.x << ", " << a.y << ", "
              << a.z << ") in the ground truth, (" << b.x << ", " << b.y << ", " << b.z
              << ") in the prediction: not the same points in the same order";
      throw std::invalid_argument(message.str());
    }
    gt_labels[i] = a.label;
    predicted_labels[i] = b.label;
  }
  return evaluateLabels(gt_labels, predicted_labels);
}
}  // namespace pcl_decoration
