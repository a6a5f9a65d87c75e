#pragma once
/**
 * \file point_types.h
 * \brief Point types of pcl_decoration, registered with PCL so that they can be stored in a
 *        pcl::PointCloud, written to PCD, and used with PCL's templated algorithms.
 */

#define PCL_NO_PRECOMPILE
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <cstdint>

namespace pcl_decoration
{
/** \brief One sample c_i of a limb's medial axis (paper §3.1): its position, the local frame
 *  (tangent T_i, normal N_i, binormal B_i = N_i x T_i), the local radius of the limb around it,
 *  and its arc length from the first sample. Written to PCD with x y z first.
 */
struct EIGEN_ALIGN16 AxisPoint
{
  PCL_ADD_POINT4D;
  float tangent[3];
  float normal[3];
  float binormal[3];
  float radius;
  float arc_length;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

/** \brief A point's place on the rectangular surface mesh S_ij of paper §3.1: its ring i (the
 *  cross-section at axis sample c_i), its sector j (between radial lines j and j+1), and its
 *  expanded 2D coordinates (l, d) in the u-group (around the ring, l periodic) and in the v-group
 *  (along the strip, l the arc length along the axis; d the distance from the axis). ring and sector
 *  are -1 for points that could not be assigned (non-finite input).
 */
struct EIGEN_ALIGN16 RectangularSurfacePoint
{
  std::int32_t ring;
  std::int32_t sector;
  float u_l;
  float u_d;
  float v_l;
  float v_d;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

/** \brief The differentiation graph value of a point (paper §3.2, Eq. 1): the tangent-variation
 *  angle alpha (radians) of its u-profile and of its v-profile. NaN where it is undefined.
 */
struct EIGEN_ALIGN16 TangentVariation
{
  float alpha_u;
  float alpha_v;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
}  // namespace pcl_decoration

// clang-format off
POINT_CLOUD_REGISTER_POINT_STRUCT(pcl_decoration::AxisPoint,
  (float, x, x)(float, y, y)(float, z, z)
  (float[3], tangent, tangent)(float[3], normal, normal)(float[3], binormal, binormal)
  (float, radius, radius)(float, arc_length, arc_length))
POINT_CLOUD_REGISTER_POINT_STRUCT(pcl_decoration::RectangularSurfacePoint,
  (std::int32_t, ring, ring)(std::int32_t, sector, sector)
  (float, u_l, u_l)(float, u_d, u_d)(float, v_l, v_l)(float, v_d, v_d))
POINT_CLOUD_REGISTER_POINT_STRUCT(pcl_decoration::TangentVariation,
  (float, alpha_u, alpha_u)(float, alpha_v, alpha_v))
// clang-format on
