#pragma once
/**
 * \file huge_page_allocator.h
 * \brief An allocator for the large per-point scratch tables (the n x k neighbour table of
 *        HeightRefinement): on Linux it asks for transparent huge pages, so that filling a fresh
 *        table maps one 2 MB page per fault instead of one 4 KB page.
 *
 * Why: on a virtual machine a first touch of a fresh 4 KB page can cost microseconds, so that
 * zero-filling a neighbour table of a few megabytes costs a good part of the neighbour search
 * itself (docs/design.md §3); huge pages take a five-hundredth of the faults. Where the kernel has no transparent huge
 * pages (or refuses the advice) the memory is ordinary aligned memory and nothing else changes.
 */

#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace pcl_decoration
{
namespace detail
{
template <typename T>
struct HugePageAllocator
{
  using value_type = T;
  static constexpr std::size_t huge_page = std::size_t(2) << 20;

  HugePageAllocator() noexcept = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept
  {}

  /** \brief Blocks of 2 MB and more are 2 MB aligned, whole huge pages, advised as such. */
  T*
  allocate(std::size_t count)
  {
    if (count > (std::numeric_limits<std::size_t>::max() - huge_page) / sizeof(T))
      throw std::bad_array_new_length();
    const std::size_t bytes = count * sizeof(T);
    if (bytes < huge_page)
      return static_cast<T*>(::operator new(bytes, std::align_val_t(alignof(T))));
    const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
    void* block = std::aligned_alloc(huge_page, rounded);
    if (!block)
      throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    ::madvise(block, rounded, MADV_HUGEPAGE);  // advice only: a refusal leaves ordinary pages
#endif
    return static_cast<T*>(block);
  }

  void
  deallocate(T* block, std::size_t count) noexcept
  {
    if (count * sizeof(T) < huge_page)
      ::operator delete(block, std::align_val_t(alignof(T)));
    else
      std::free(block);
  }
};

template <typename T, typename U>
bool
operator==(const HugePageAllocator<T>&, const HugePageAllocator<U>&) noexcept
{
  return true;
}

template <typename T, typename U>
bool
operator!=(const HugePageAllocator<T>&, const HugePageAllocator<U>&) noexcept
{
  return false;
}
/** \brief A vector whose blocks of 2 MB and more are transparent huge pages. */
template <typename T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;
}  // namespace detail
}  // namespace pcl_decoration
