#pragma once
/**
 * \file instantiate.h
 * \brief The one list of point types the library's stages are instantiated for in src/ (the
 *        headers' closing comments name them; a program on another point type includes the
 *        stage's template body from impl/ itself). Private to the library: not installed.
 */

#include <pcl/point_types.h>

/** \brief Expands \a MACRO (T, ARGUMENT) for each point type T of the library. Two builds that
 *  run the library rather than ship it instantiate fewer, to compile faster: the fuzzer's
 *  (PCL_DECORATION_INSTANTIATE_XYZ_ONLY, fuzz/CMakeLists.txt: it segments pcl::PointXYZ alone) and
 *  the sanitizer build's (PCL_DECORATION_INSTANTIATE_RUN_TYPES_ONLY, the CMake option
 *  PCL_DECORATION_RUN_POINT_TYPES_ONLY: pcl::PointXYZ and pcl::PointXYZL, the types the tests and
 *  the tools run the stages on). */
#if defined(PCL_DECORATION_INSTANTIATE_XYZ_ONLY)
#define PCL_DECORATION_FOR_EACH_POINT_TYPE(MACRO, ARGUMENT) MACRO(pcl::PointXYZ, ARGUMENT)
#elif defined(PCL_DECORATION_INSTANTIATE_RUN_TYPES_ONLY)
#define PCL_DECORATION_FOR_EACH_POINT_TYPE(MACRO, ARGUMENT)                                                            \
  MACRO(pcl::PointXYZ, ARGUMENT) MACRO(pcl::PointXYZL, ARGUMENT)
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
