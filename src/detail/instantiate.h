#pragma once
/**
 * \file instantiate.h
 * \brief The one list of point types the library's stages are instantiated for in src/ (the
 *        headers' closing comments name them; a program on another point type includes the
 *        stage's template body from impl/ itself). Private to the library: not installed.
 */

#include <pcl/point_types.h>

/** \brief Expands \a MACRO (T, ARGUMENT) for each point type T of the library. A build that
 *  defines PCL_DECORATION_INSTANTIATE_XYZ_ONLY (the fuzzer's, fuzz/CMakeLists.txt: it segments
 *  pcl::PointXYZ only) instantiates the first alone and compiles its instrumented library in two
 *  thirds of the time. */
#ifdef PCL_DECORATION_INSTANTIATE_XYZ_ONLY
#define PCL_DECORATION_FOR_EACH_POINT_TYPE(MACRO, ARGUMENT) MACRO(pcl::PointXYZ, ARGUMENT)
#else
#define PCL_DECORATION_FOR_EACH_POINT_TYPE(MACRO, ARGUMENT)                                                            \
  MACRO(pcl::PointXYZ, ARGUMENT)                                                                                       \
  MACRO(pcl::PointXYZI, ARGUMENT)                                                                                      \
  MACRO(pcl::PointXYZRGB, ARGUMENT)                                                                                    \
  MACRO(pcl::PointNormal, ARGUMENT)                                                                                    \
  MACRO(pcl::PointXYZL, ARGUMENT)
#endif

/** \brief One explicit instantiation of the class template \a CLASS on the point type \a T. */
#define PCL_DECORATION_INSTANTIATE_ON(T, CLASS) template class CLASS<T>;

/** \brief Explicit instantiations of the class template \a CLASS (its one parameter a point type)
 *  for each point type of the library. */
#define PCL_DECORATION_INSTANTIATE(CLASS) PCL_DECORATION_FOR_EACH_POINT_TYPE(PCL_DECORATION_INSTANTIATE_ON, CLASS)
