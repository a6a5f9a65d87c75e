/**
 * \file segment_fuzzer.cpp
 * \brief libFuzzer target over the tools' path from a file to the parts (issue 9): the bytes are
 *        written to a file (.ply when they start with "ply", .stl with "solid" or "binary stl",
 *        .obj with "v ", else .pcd), read by
 *        pcl_decoration::loadInputCloud (a PLY mesh is sampled to 2000 points) and, when that
 *        succeeds, segmented by the whole DecorationSegmentationPipeline (the default refined
 *        method; every fourth input also the template method). It checks the contract on the way:
 *        a refused file has a one-line error and an empty cloud; a pipeline failure a one-line
 *        error and no parts; a success parts that are disjoint, in range and finite. A broken
 *        contract aborts (a finding), as do the sanitizers (built with -fsanitize=fuzzer,address,undefined).
 *
 *   scripts/fuzz.sh                       # builds with clang, writes the seed corpus, runs it
 *   build-fuzz/segment_fuzzer -runs=2000 corpus/
 */

#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/io.h>

#include <pcl/common/io.h>
#include <pcl/console/print.h>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace
{
/** Larger clouds are loaded but not segmented (a fuzzing run must stay fast). */
constexpr std::size_t kMaxSegmentedPoints = 20000;
/** Points sampled from a mesh input. */
constexpr std::size_t kMeshSamples = 2000;

void
check(bool condition, const char* what)
{
  if (!condition)
  {
    std::fprintf(stderr, "segment_fuzzer: contract broken: %s\n", what);
    std::abort();
  }
}

bool
oneLine(const std::string& message)
{
  return !message.empty() && message.find('\n') == std::string::npos;
}

/** The file this process writes its inputs to, by extension. */
std::string
scratchPath(const std::string& extension)
{
  const char* folder = std::getenv("TMPDIR");
  return std::string(folder && *folder ? folder : "/tmp") + "/pcl_decoration_fuzz_" + std::to_string(::getpid()) +
         extension;
}

void
segment(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, pcl_decoration::SegmentationMethod method)
{
  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(cloud);
  // A smaller skeleton (the L1 contraction is a fixed cost of 400 samples, most of an execution
  // under the sanitizers): the same code paths, several executions per second instead of one.
  pcl_decoration::DecorationSegmentationParameters parameters = pipeline.getParameters();
  parameters.axis.working_point_count = 1000;
  parameters.axis.sample_count = 100;
  parameters.method = method;
  pipeline.setParameters(parameters);
  std::vector<pcl::PointIndices> parts;
  pipeline.segment(parts);
  if (!pipeline.getErrorMessage().empty())
  {
    check(oneLine(pipeline.getErrorMessage()), "a pipeline error is one line");
    check(parts.empty(), "a failed pipeline gives no parts");
    return;
  }
  std::vector<char> seen(cloud->size(), 0);
  for (const auto& part : parts)
  {
    check(!part.indices.empty(), "no empty part");
    for (const auto i : part.indices)
    {
      check(i >= 0 && static_cast<std::size_t>(i) < cloud->size(), "part indices in range");
      check(!seen[i], "each point in one part at most");
      seen[i] = 1;
      const auto& p = (*cloud)[i];
      check(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), "part points are finite");
    }
  }
  const std::vector<std::uint32_t> labels = pcl_decoration::partLabels(parts, cloud->size());
  check(labels.size() == cloud->size(), "one label per point");
}
}  // namespace

extern "C" int
LLVMFuzzerInitialize(int*, char***)
{
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
#ifdef _OPENMP
  omp_set_num_threads(1);  // one input at a time, as fast as the sanitizers allow
#endif
  return 0;
}

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const auto startsWith = [&](const char* prefix) {
    const std::size_t n = std::strlen(prefix);
    return size >= n && std::memcmp(data, prefix, n) == 0;
  };
  const std::string path = scratchPath(startsWith("ply")                                 ? ".ply"
                                       : startsWith("solid") || startsWith("binary stl") ? ".stl"
                                       : startsWith("v ")                                ? ".obj"
                                                                                         : ".pcd");
  {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file)
      return 0;
    const bool written = size == 0 || std::fwrite(data, 1, size, file) == size;
    std::fclose(file);
    if (!written)
      return 0;
  }
  pcl::PointCloud<pcl::PointXYZL> labelled;
  pcl_decoration::InputCloudInfo info;
  const bool loaded = pcl_decoration::loadInputCloud(path, labelled, info, kMeshSamples, 1);
  std::remove(path.c_str());
  if (!loaded)
  {
    check(oneLine(info.error), "a refused file has a one-line error");
    check(labelled.empty(), "a refused file gives no points");
    return 0;
  }
  check(info.error.empty(), "a loaded file has no error");
  check(!labelled.empty(), "a loaded file has points");
  check(std::size_t(labelled.width) * labelled.height == labelled.size(), "width x height is the size");
  if (labelled.size() > kMaxSegmentedPoints)
    return 0;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(labelled, *cloud);
  segment(cloud, pcl_decoration::SegmentationMethod::Refined);
  if (size % 4 == 0)
    segment(cloud, pcl_decoration::SegmentationMethod::Template);
  return 0;
}
