#pragma once
/**
 * \file union_find.h
 * \brief The root of an element in a union-find forest (parent links), with path halving.
 */

#include <vector>

namespace pcl_decoration
{
namespace detail
{
/** \brief Root of \a i in the forest \a parent (parent[r] == r at a root), halving the path. */
inline int
findRoot(std::vector<int>& parent, int i)
{
  while (parent[i] != i)
  {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}
}  // namespace detail
}  // namespace pcl_decoration
