#pragma once
/**
 * \file cloud_formats.h
 * \brief The point cloud formats' own code, private to the data library (io.cpp loads through
 *        it): the checks of PCD and PLY headers (file_headers.cpp) and the text reader
 *        (text_cloud.cpp). Not installed.
 */

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <memory>
#include <string>

namespace pcl_decoration
{
namespace detail
{
/** \brief \a text in lower case (ASCII). */
std::string lowerCase(std::string text);

/** \brief A label from a stored value: the value where it is a whole number in [1, 2^32), else 0
 *  (the background). */
std::uint32_t labelOf(double value);

/** \brief Checks a PCD header (format of PCL's PCD v0.7) against the size of the file; \a points
 *  is the number of points it announces. */
bool checkPcdHeader(const std::string& path, std::uint64_t file_size, std::uint64_t& points, std::string& error);

/** \brief Checks a PLY header against the size of the file; \a has_faces tells whether it declares
 *  a non-empty face element, \a vertices the number of vertices it announces. */
bool checkPlyHeader(const std::string& path, std::uint64_t file_size, std::uint64_t& vertices, bool& has_faces,
                    std::string& error);

/** \brief A text cloud: one point a line, x y z its first three numbers (separated by spaces, tabs,
 *  commas or semicolons). Empty lines are skipped, and so are comment lines ('#', "//":
 *  CloudCompare's header); a comment line before the first point whose words start with x y z
 *  names the columns ("# x y z label"), and a column named "label" is read as the label. When a
 *  line has more columns than x y z (and the label), \a fields gets them all (textColumns), else it
 *  stays null. A line whose first three fields are not finite numbers is an error naming the line. */
bool readTextCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZL>& cloud, bool& has_label,
                   std::shared_ptr<const pcl::PCLPointCloud2>& fields, std::string& error);
}  // namespace detail
}  // namespace pcl_decoration
