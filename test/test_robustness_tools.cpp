/**
 * \file test_robustness_tools.cpp
 * \brief Issue 9, the tools: every program of examples/ (run as built, under `timeout`) against
 *        the bad files (missing, empty, truncated and garbage PCD and PLY, a PLY with no
 *        vertices, degenerate meshes), the awkward clouds written as PCD (one point, NaN, a plane,
 *        a sphere, ...), bad option values (zero, negative, NaN, huge) and an unwritable output.
 *        A failure must be a non-zero exit, exactly one line on stderr and no output file; a
 *        success a complete output file. Never a crash (a signal), never a hang (timeout's 124).
 */

#include "robustness_support.h"
#include "test_support.h"

#include <pcl_decoration/bspline_surface_fitting.h>
#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/height_refinement.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/medial_axis_parameters.h>
#include <pcl_decoration/template_decoration_segmentation.h>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace
{
using namespace pcl_decoration_test;
namespace fs = std::filesystem;

/** Seconds a tool may take on one small input before it counts as hung. */
constexpr int kToolTimeout = 120;

struct Run
{
  int status = -1;  ///< exit code; 128 + n for signal n; 124 for a timeout
  std::string stderr_text;
};

std::string
quote(const std::string& text)
{
  std::string out = "'";
  for (const char c : text)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/** Runs tool pcl_decoration_<name> with \a arguments (already quoted) under timeout, stdout
 *  discarded, stderr captured. */
Run
runTool(const std::string& name, const std::string& arguments, const TempFolder& folder)
{
  const std::string err = folder / "stderr.txt";
  const std::string command = "timeout -k 10 " + std::to_string(kToolTimeout) + " " + quote(toolPath(name)) + " " +
                              arguments + " >/dev/null 2>" + quote(err);
  const int status = std::system(command.c_str());
  Run run;
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  run.stderr_text = readText(err);
  return run;
}

std::size_t
lineCount(const std::string& text)
{
  std::size_t lines = 0;
  std::size_t start = 0;
  while (start < text.size())
  {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (line.find_first_not_of(" \t\r") != std::string::npos)
      ++lines;
    if (end == std::string::npos)
      break;
    start = end + 1;
  }
  return lines;
}

/** A failure as issue 9 wants it: an ordinary non-zero exit (no signal, no timeout), one line on
 *  stderr, and none of \a outputs left behind. */
void
expectCleanFailure(const Run& run, const std::vector<std::string>& outputs, const std::string& what)
{
  EXPECT_NE(run.status, 0) << what;
  EXPECT_NE(run.status, 124) << what << ": timed out (a hang?)";
  EXPECT_LT(run.status, 124) << what << ": killed by a signal (a crash?): " << run.stderr_text;
  EXPECT_EQ(lineCount(run.stderr_text), 1u) << what << ": stderr is\n" << run.stderr_text;
  for (const std::string& out : outputs)
    EXPECT_FALSE(fs::exists(out)) << what << ": left " << out;
}

/** Either a clean failure or a success with every output complete (loadable when a cloud). */
void
expectCleanOutcome(const Run& run, const std::vector<std::string>& outputs, const std::string& what,
                   std::size_t expected_points = 0)
{
  if (run.status != 0)
  {
    expectCleanFailure(run, outputs, what);
    return;
  }
  for (const std::string& out : outputs)
  {
    ASSERT_TRUE(fs::exists(out)) << what << ": no " << out;
    if (fs::path(out).extension() == ".pcd")
    {
      pcl::PointCloud<pcl::PointXYZL> cloud;
      pcl_decoration::InputCloudInfo info;
      EXPECT_TRUE(pcl_decoration::loadInputCloud(out, cloud, info)) << what << ": " << info.error;
      if (expected_points > 0)
        EXPECT_EQ(cloud.size(), expected_points) << what;
    }
    else
      EXPECT_GT(fs::file_size(out), 0u) << what;
  }
}

bool
toolsBuilt()
{
  for (const char* name : {"segment", "synth", "evaluate", "render", "medial_axis", "profiles", "base_surface",
                           "segmentation_pipeline_pcl", "threshold_sweep"})
    if (!fs::exists(toolPath(name)))
      return false;
  return true;
}

/** Every tool's command line for input \a in and output \a out (the outputs it may write). */
struct ToolCall
{
  std::string tool;
  std::string arguments;
  std::vector<std::string> outputs;
};

std::vector<ToolCall>
callsOn(const std::string& in, const TempFolder& folder)
{
  const std::string pcd = folder / "out.pcd", ply = folder / "out.ply", csv = folder / "out.csv",
                    png = folder / "out.png", base = folder / "base.pcd";
  return {{"segment", quote(in) + " " + quote(pcd), {pcd}},
          {"segment", "--method template " + quote(in) + " " + quote(pcd), {pcd}},
          {"medial_axis", quote(in) + " " + quote(pcd) + " --ply " + quote(ply), {pcd, ply}},
          {"profiles", quote(in) + " " + quote(pcd), {pcd}},
          {"base_surface", quote(in) + " " + quote(pcd) + " --base " + quote(base), {pcd, base}},
          {"segmentation_pipeline_pcl", quote(in) + " " + quote(pcd), {pcd}},
          {"threshold_sweep", quote(in) + " " + quote(csv) + " --from 0.3 --to 0.6 --step 0.3", {csv}},
          {"evaluate", quote(in) + " " + quote(in), {}},
          {"render", quote(in) + " " + quote(png), {png}}};
}

void
removeOutputs(const ToolCall& call)
{
  for (const std::string& out : call.outputs)
    fs::remove(out);
}
}  // namespace

TEST(RobustnessTools, EveryToolRefusesEveryBadFile)
{
  if (!toolsBuilt())
    GTEST_SKIP() << "the tools are not built";
  const TempFolder folder;
  // Every tool reads its input through loadInputCloud (every bad file against it:
  // RobustnessFiles.EveryBadFileIsRefusedWithOneLine) and reports through the same tools:: error
  // path; here each tool must turn the refusal into one line and no output. Each bad file goes to
  // three of the calls in turn (under the sanitizers one), every call still getting many kinds of
  // bad file (15 or 5 of them).
  const std::vector<std::string> bad_files = writeBadFiles(folder);
  const std::size_t call_count = callsOn(bad_files.front(), folder).size();
  std::vector<std::size_t> calls_tried(call_count, 0);
  const std::size_t share = sanitized() ? 1 : 3;
  for (std::size_t f = 0; f < bad_files.size(); ++f)
  {
    const std::vector<ToolCall> calls = callsOn(bad_files[f], folder);
    for (std::size_t j = 0; j < share; ++j)
    {
      const std::size_t c = (f * share + j) % call_count;
      const ToolCall& call = calls[c];
      ++calls_tried[c];
      removeOutputs(call);
      expectCleanFailure(runTool(call.tool, call.arguments, folder), call.outputs,
                         call.tool + " on " + fs::path(bad_files[f]).filename().string());
    }
  }
  for (std::size_t c = 0; c < call_count; ++c)
    EXPECT_GE(calls_tried[c], 3u) << callsOn("in", folder)[c].tool << " " << callsOn("in", folder)[c].arguments;
}

namespace
{
/** The tools in \a tools (and their variants of callsOn) on every awkward cloud written as a PCD. */
void
toolsOnAwkwardClouds(const std::vector<std::string>& tools)
{
  if (!toolsBuilt())
    GTEST_SKIP() << "the tools are not built";
  const TempFolder folder;
  // Every stage on every awkward cloud is Robustness.EveryStageOnEveryAwkwardCloud, in process;
  // here the tools must write the cloud's outcome or fail cleanly. Under the sanitizers each cloud
  // goes to one of the tools' calls in turn (sweepShare): every cloud through a tool, every call on
  // several clouds, hopeless and limb-like ones among them.
  std::size_t cloud_index = 0;
  std::vector<std::size_t> calls_tried;
  for (const AwkwardCloud& c : awkwardClouds())
  {
    if (c.name == "empty")
      continue;  // PCL writes no PCD of an empty cloud; the empty files are in the bad-file test
    const std::string in = folder / (c.name + ".pcd");
    pcl::io::savePCDFileBinary(in, *c.cloud);
    std::vector<ToolCall> calls;
    for (const ToolCall& call : callsOn(in, folder))
      if (std::find(tools.begin(), tools.end(), call.tool) != tools.end())
        calls.push_back(call);  // evaluate, threshold_sweep and render need labels or a display: files are tested above
    calls_tried.resize(calls.size(), 0);
    std::vector<std::size_t> call_indices(calls.size());
    for (std::size_t k = 0; k < calls.size(); ++k)
      call_indices[k] = k;
    for (const std::size_t k : sweepShare(call_indices, cloud_index++))
    {
      const ToolCall& call = calls[k];
      ++calls_tried[k];
      removeOutputs(call);
      const std::string what = call.tool + " " + call.arguments;
      const Run run = runTool(call.tool, call.arguments, folder);
      if (c.hopeless)
        expectCleanFailure(run, call.outputs, what);
      else
        expectCleanOutcome(run, call.outputs, what,
                           call.tool == "segment" || call.tool == "segmentation_pipeline_pcl" ? c.cloud->size() : 0);
      if (c.limb_like && (call.tool == "segment" || call.tool == "segmentation_pipeline_pcl"))
        EXPECT_EQ(run.status, 0) << what << ": " << run.stderr_text;
    }
  }
  ASSERT_FALSE(calls_tried.empty());
  for (std::size_t k = 0; k < calls_tried.size(); ++k)
    EXPECT_GE(calls_tried[k], 3u) << "call " << k << " of the tools' calls tried on too few clouds";
}
}  // namespace

TEST(RobustnessTools, SegmentToolsOnEveryAwkwardCloud)
{
  toolsOnAwkwardClouds({"segment", "segmentation_pipeline_pcl"});
}

TEST(RobustnessTools, StageToolsOnEveryAwkwardCloud)
{
  toolsOnAwkwardClouds({"medial_axis", "profiles", "base_surface"});
}

namespace
{
/** The entry of \a option in \a help (a tool's --help output): from "  --option " to the end of its
 *  line or to the next entry on the same line ("  --"); "" when the help does not list it. */
std::string
helpEntry(const std::string& help, const std::string& option)
{
  const std::size_t at = help.find("  " + option + " ");
  if (at == std::string::npos)
    return "";
  const std::size_t end = std::min(help.find('\n', at), help.find("  --", at + 2));
  return help.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

/** Whether \a entry of a tool's help gives its option the default 0: "(default 0:" (0 = derived
 *  from the cloud), "(default 0)" or "(default 0;". Such an option given 0 runs exactly the default
 *  program. */
bool
defaultIsZero(const std::string& entry)
{
  for (const char* zero : {"(default 0:", "(default 0)", "(default 0;"})
    if (entry.find(zero) != std::string::npos)
      return true;
  return false;
}

/** Every option of \a tool in \a names with each bad value, on a small arm: refused (exit 2, one
 *  line, no output) or run to a complete output. */
void
tryOptionValues(const std::string& tool, const std::vector<std::string>& names)
{
  if (!toolsBuilt())
    GTEST_SKIP() << "the tools are not built";
  const TempFolder folder;
  // An option whose default is 0 (its help says so) given 0 runs the default program, which every
  // other option's accepted run takes too: 0 is left out for it (0 is still tried on every option
  // with another default). Every option tried is listed in its tool's help.
  const std::string help_file = folder / "help.txt";
  ASSERT_EQ(std::system((quote(toolPath(tool)) + " --help >" + quote(help_file)).c_str()), 0) << tool << " --help";
  const std::string help = readText(help_file);
  // Under the sanitizers (scripts/sanitize.sh sets PCL_DECORATION_SANITIZED) each accepted value is
  // a whole instrumented run: only 0 and the largest int (the allocation bounds) there, and each
  // option tried one of the two in turn (sweepShare); the values refused while parsing are the Release
  // run's (an option with neither, "-1"). The arm there is half as big: 1500 points still take
  // every stage of every tool (an axis, profiles, a base surface, parts), at two thirds of the time.
  const std::string in = folder / "arm.pcd";
  pcl::io::savePCDFileBinary(in, smallArm(sanitized() ? 1500 : 3000));
  const std::string out = folder / (tool == "threshold_sweep" ? "out.csv" : "out.pcd");
  // The values accepted while parsing run the whole tool; the ones refused while parsing ("-1",
  // "nan", "1e300", "x") take one parser per kind of option (tools::parseNumber, parseCount,
  // parseWhole), so the Release run tries one of them per option, in turn: each still on a quarter
  // of the options of every tool, every kind of option still refusing several.
  const std::vector<std::string> accepted{"0", "2147483647"}, refused{"-1", "nan", "1e300", "x"};
  for (std::size_t k = 0; k < names.size(); ++k)
  {
    const std::string& option = names[k];
    const std::string entry = helpEntry(help, option);
    EXPECT_FALSE(entry.empty()) << tool << " --help does not list " << option;
    // Under the sanitizers every sixth option only: an option's value reaches the library's own
    // parameter checks, which RobustnessParameters.* run in-process under the sanitizers for every
    // parameter; the Release run tries every option with every value.
    if (sanitized() && k % 6 != 0)
      continue;
    const bool default_zero = defaultIsZero(entry);
    // A graph radius, ramp or window of 2^31 units spans every profile whole: each point's graph
    // then sweeps the whole profile, far too slow for a test (the library refuses a standard form
    // of more than 1e7 samples: RobustnessParameters.HugeCountsAreRefused).
    std::vector<std::string> option_values;
    for (const std::string& value : accepted)
      if (!(value == "0" && default_zero) &&
          !(value == "2147483647" &&
            (option == "--graph-radius" || option == "--ramp-half-width" || option == "--window-half-width")))
        option_values.push_back(value);
    if (!sanitized())
      option_values.push_back(refused[k % refused.size()]);
    if (option_values.empty())
      option_values.push_back("-1");
    for (const std::string& value : sweepShare(option_values, k / 6))
    {
      fs::remove(out);
      const std::string arguments = quote(in) + " " + quote(out) + " " + option + " " + quote(value);
      expectCleanOutcome(runTool(tool, arguments, folder), {out}, tool + " " + option + " '" + value + "'");
    }
  }
}
}  // namespace

namespace
{
/** \a lists one after the other: the value options of the tables a tool registers, then the
 *  tool's own options. */
std::vector<std::string>
concatenated(const std::vector<std::vector<std::string>>& lists)
{
  std::vector<std::string> all;
  for (const auto& list : lists)
    all.insert(all.end(), list.begin(), list.end());
  return all;
}
}  // namespace

TEST(RobustnessTools, SegmentOptionValues)
{
  using namespace pcl_decoration;
  tryOptionValues("segment", concatenated({valueOptions<DecorationSegmentationParameters>("--"),
                                           valueOptions<TemplateSegmentationParameters>("--"),
                                           valueOptions<BSplineSurfaceParameters>("--"),
                                           valueOptions<HeightRefinementParameters>("--"),
                                           {"--mesh-points", "--chunk-points"}}));
}

TEST(RobustnessTools, SegmentAxisOptionValues)
{
  tryOptionValues("segment", valueOptions<pcl_decoration::MedialAxisParameters>("--axis-"));
}

TEST(RobustnessTools, MedialAxisOptionValues)
{
  tryOptionValues("medial_axis", concatenated({valueOptions<pcl_decoration::MedialAxisParameters>("--"),
                                               {"--mesh-samples", "--seed"}}));
}

TEST(RobustnessTools, ProfilesBaseSurfaceAndSweepOptionValues)
{
  using namespace pcl_decoration;
  tryOptionValues("profiles", {"--sectors", "--spacing", "--radius", "--ring", "--strip", "--mesh-points"});
  tryOptionValues("base_surface", concatenated({valueOptions<BSplineSurfaceParameters>("--"),
                                                valueOptions<HeightRefinementParameters>("--"),
                                                {"--mesh-samples"}}));
  tryOptionValues("threshold_sweep", {"--from", "--to", "--step", "--rule"});
}

TEST(RobustnessTools, CommandLineMistakesAndGeneratorOptions)
{
  if (!toolsBuilt())
    GTEST_SKIP() << "the tools are not built";
  const TempFolder folder;
  const std::string in = folder / "arm.pcd";
  pcl::io::savePCDFileBinary(in, smallArm(3000));
  const std::string pcd = folder / "out.pcd";
  // Missing values, unknown options, missing operands.
  for (const std::string tool : {"segment", "medial_axis", "profiles", "base_surface", "threshold_sweep", "synth",
                                 "evaluate", "render", "segmentation_pipeline_pcl"})
  {
    fs::remove(pcd);
    expectCleanFailure(runTool(tool, quote(in) + " " + quote(pcd) + " --no-such-option 3", folder), {pcd},
                       tool + " --no-such-option");
    expectCleanFailure(runTool(tool, "", folder), {}, tool + " with no arguments");
    if (tool != "synth")  // synth's one operand is its output
      expectCleanFailure(runTool(tool, quote(in), folder), {}, tool + " with one argument");
  }
  // The generator tool.
  const std::string synth_out = folder / "synth.pcd";
  for (const std::string arguments :
       {"--points 0", "--points -5", "--points nan", "--points 1e300", "--points 1.5", "--noise -1", "--noise nan",
        "--noise 1e300", "--seed -1", "--seed 1e20", "--units furlong", "--preset nope", "--points"})
  {
    fs::remove(synth_out);
    expectCleanFailure(runTool("synth", quote(synth_out) + " " + arguments, folder), {synth_out}, "synth " + arguments);
  }
}

TEST(RobustnessTools, UnwritableOutputsLeaveNothingBehind)
{
  if (!toolsBuilt())
    GTEST_SKIP() << "the tools are not built";
  const TempFolder folder;
  // Each tool runs its whole work before the write fails: under the sanitizers on the option
  // sweeps' 1500-point arm (every stage still runs), in Release on 3000 points.
  const std::string in = folder / "arm.pcd";
  pcl::io::savePCDFileBinary(in, smallArm(sanitized() ? 1500 : 3000));
  const std::string nowhere = folder / "no_such_folder/out.pcd", nowhere_csv = folder / "no_such_folder/out.csv";
  fs::create_directories(folder / "a_folder.pcd");
  // Each tool to a folder that does not exist and to a path that is a folder; under the sanitizers
  // (each a whole instrumented run) each tool to one of the two in turn (sweepShare).
  const std::vector<std::string> tools{
      "segment", "medial_axis", "profiles", "base_surface", "segmentation_pipeline_pcl", "synth"};
  for (std::size_t t = 0; t < tools.size(); ++t)
    for (const std::string& out : sweepShare(std::vector<std::string>{nowhere, folder / "a_folder.pcd"}, t))
    {
      const std::string arguments = tools[t] == "synth" ? quote(out) + " --points 2000" : quote(in) + " " + quote(out);
      expectCleanFailure(runTool(tools[t], arguments, folder), {nowhere}, tools[t] + " -> " + out);
      EXPECT_TRUE(fs::is_directory(folder / "a_folder.pcd"));
    }
  expectCleanFailure(runTool("threshold_sweep", quote(in) + " " + quote(nowhere_csv), folder), {nowhere_csv},
                     "threshold_sweep -> nowhere");
  // A second output that cannot be written takes the first one with it.
  const std::string pcd = folder / "out.pcd";
  fs::remove(pcd);
  expectCleanFailure(runTool("medial_axis", quote(in) + " " + quote(pcd) + " --ply " + quote(nowhere), folder), {pcd},
                     "medial_axis --ply nowhere");
  fs::remove(pcd);
  expectCleanFailure(runTool("base_surface", quote(in) + " " + quote(pcd) + " --base " + quote(nowhere), folder), {pcd},
                     "base_surface --base nowhere");
  fs::remove(pcd);
  expectCleanFailure(runTool("synth", quote(pcd) + " --points 2000 --axis " + quote(nowhere), folder), {pcd},
                     "synth --axis nowhere");
}
