#pragma once
/**
 * \file cell_sort.h
 * \brief Items grouped by the grid cell each falls in: the stable counting sort that every grid of
 *        the pipeline (the chart grids of the refinement and the hole filler, the base fit's
 *        B-spline cells, the spacing and peak-rule grids) builds its cell runs with.
 */

#include <cstddef>
#include <numeric>
#include <vector>

namespace pcl_decoration
{
namespace detail
{
/** \brief A stable counting sort of the items i = 0 .. cell.size () - 1 by their cell, every
 *  cell[i] in [0, cells): fills \a order with the items by cell, by increasing i within a cell,
 *  and returns where each cell's run starts: cell c holds order[start[c] .. start[c + 1]).
 *  \a order is any vector-like container of an integer type (resized to cell.size ()). */
template <typename CellVector, typename OrderVector>
std::vector<std::size_t>
sortByCell(const CellVector& cell, std::size_t cells, OrderVector& order)
{
  std::vector<std::size_t> start(cells + 1, 0);
  for (const auto c : cell)
    ++start[static_cast<std::size_t>(c) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  using Item = typename OrderVector::value_type;
  order.resize(cell.size());
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < cell.size(); ++i)
    order[next[static_cast<std::size_t>(cell[i])]++] = static_cast<Item>(i);
  return start;
}
}  // namespace detail
}  // namespace pcl_decoration
