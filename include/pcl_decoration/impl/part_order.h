#pragma once
/**
 * \file part_order.h
 * \brief The order of decoration parts every segmentation returns them in.
 */

#include <pcl/PointIndices.h>

namespace pcl_decoration
{
namespace detail
{
/** \brief The parts' order, largest first; equal sizes by their smallest index (each part sorted),
 *  so the order never depends on the sort. */
inline bool
largerPart(const pcl::PointIndices& x, const pcl::PointIndices& y)
{
  if (x.indices.size() != y.indices.size())
    return x.indices.size() > y.indices.size();
  return x.indices.front() < y.indices.front();
}
}  // namespace detail
}  // namespace pcl_decoration
