#pragma once
/**
 * \file union_find.h
 * \brief A union-find forest (parent links): the root of an element, with path halving, and the
 *        union of two trees.
 */

#include <algorithm>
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

/** \brief Joins the trees of \a a and \a b in the union-find forest \a parent (the smaller root wins). */
inline void
unite(std::vector<int>& parent, int a, int b)
{
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  if (a != b)
    parent[std::max(a, b)] = std::min(a, b);
}
}  // namespace detail
}  // namespace pcl_decoration
