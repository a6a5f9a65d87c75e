/**
 * \file test_support.h
 * \brief Helpers shared by the unit tests (test/test_*.cpp): a per-test temporary folder, the
 *        path of a built tool, the median of some values, the cases of a sweep to run. Include it as "test_support.h"; it needs gtest and the compile
 *        definition PCL_DECORATION_BINARY_DIR that pcl_decoration_add_test sets.
 *
 * \code
 *   TEST(Io, RoundTrip)
 *   {
 *     const pcl_decoration_test::TempFolder folder;          // removed when the test ends
 *     const std::string path = folder / "cloud.pcd";
 *     const std::string tool = pcl_decoration_test::toolPath ("evaluate");  // <build>/pcl_decoration_evaluate
 *     EXPECT_EQ (pcl_decoration_test::median ({3., 1., 2.}), 2.);
 *   }
 * \endcode
 */

#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

namespace pcl_decoration_test
{
/** A per-test temporary folder named after the test and the process (tests run in parallel
 *  processes under ctest), created empty-or-existing and removed with everything in it. */
class TempFolder
{
public:
  TempFolder()
  {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() / ("pcl_decoration_" + std::string(info->test_suite_name()) + "_" +
                                                      info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
  }
  ~TempFolder()
  {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  /** The path of \a name inside the folder. */
  std::string
  operator/(const std::string& name) const
  {
    return (path_ / name).string();
  }

private:
  std::filesystem::path path_;
};

/** The path of the example program pcl_decoration_<name> in the build folder. */
inline std::string
toolPath(const std::string& name)
{
  return std::string(PCL_DECORATION_BINARY_DIR) + "/pcl_decoration_" + name;
}

/** The median of \a values: the middle one of an odd count, the upper middle one of an even count;
 *  NaN when there are none. */
inline double
median(std::vector<double> values)
{
  if (values.empty())
    return std::numeric_limits<double>::quiet_NaN();
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

/** True when the suite runs under AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh
 *  sets PCL_DECORATION_SANITIZED). */
inline bool
sanitized()
{
  return std::getenv("PCL_DECORATION_SANITIZED") != nullptr;
}

/** The point count of a test limb: \a count in the Release run; under the sanitizers (sanitized())
 *  half of it above 20000 points: the same shapes through the same stages, each run a whole
 *  instrumented one, for tests whose assertions are invariants or shapes (accuracy tests, which do
 *  not run there, keep their sizes). */
inline std::size_t
sanitizedPointCount(std::size_t count)
{
  return sanitized() && count > 20000 ? count / 2 : count;
}

/** The cases of an accuracy sweep to run: all of \a cases in the Release run; under the sanitizers
 *  (sanitized()) only the first \a keep: there the other cases (more seeds, presets or units through
 *  the same stages at the same sizes) check accuracy, not memory, and each is a whole instrumented
 *  run. The cases kept keep their sizes and their accuracy bars. */
template <typename T>
std::vector<T>
sweepCases(std::vector<T> cases, std::size_t keep = 1)
{
  if (sanitized() && cases.size() > keep)
    cases.erase(cases.begin() + static_cast<std::ptrdiff_t>(keep), cases.end());
  return cases;
}

/** The cases that item \a item of a sweep over many items (the options of a tool, the bad files,
 *  the awkward clouds, the parameters of a stage) tries: all of \a cases in the Release run; under
 *  the sanitizers \a keep of them, taken in turn (item k the ones from position k * keep on,
 *  wrapping round), so that every case is still tried by some item once there are enough items,
 *  and every item still tries some. There each tried case is a whole instrumented run (often a
 *  program started under ASan, loading PCL and VTK) through the code the other items' cases
 *  already take; the Release run tries every item with every case. */
template <typename T>
std::vector<T>
sweepShare(const std::vector<T>& cases, std::size_t item, std::size_t keep = 1)
{
  if (!sanitized() || cases.size() <= keep)
    return cases;
  std::vector<T> share;
  for (std::size_t k = 0; k < keep; ++k)
    share.push_back(cases[(item * keep + k) % cases.size()]);
  return share;
}
}  // namespace pcl_decoration_test
