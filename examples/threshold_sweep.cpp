/**
 * \file threshold_sweep.cpp
 * \brief pcl_decoration_threshold_sweep: the error curves of the template method against its
 *        similarity threshold (paper §4.1, Fig. 17): U_N/N (the paper's "FP"), O_N/N (its "FN")
 *        and ER = (U_N + O_N)/N for thresholds 0.05 to 0.6, as CSV and PNG.
 *
 *   pcl_decoration_synth arm.pcd --preset arm
 *   xvfb-run -a pcl_decoration_threshold_sweep arm.pcd sweep.csv --png sweep.png
 *
 * INPUT must have a label field (the ground truth). The axis, the rectangular surfaces and the
 * differentiation graphs are computed once; each threshold reruns the template segmentation, the
 * SOR modification and the clustering (DecorationSegmentationPipeline with the axis given).
 */

#include "tool_support.h"

#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/io.h>
#include <pcl_decoration/visualization/curve_plot.h>

#include <pcl/common/io.h>
#include <pcl/console/print.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
double
parseNumber(const std::string& option, const std::string& text)
{
  std::size_t used = 0;
  double value = 0.;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception&)
  {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(value))
    throw std::invalid_argument(option + " needs a number, not '" + text + "'");
  return value;
}

void
printHelp(const char* program)
{
  std::cout << "Usage: " << program << " INPUT OUT.csv [options]\n"
            << "U_N/N, O_N/N and ER of the template method against its threshold (paper Fig. 17).\n"
            << "INPUT: a labelled .pcd/.ply cloud (label 0 background, > 0 decoration).\n"
            << "OUT.csv: threshold,U_N/N,O_N/N,ER,IoU,parts\n"
            << "Options:\n"
            << "  --from T        first threshold (default 0.05)\n"
            << "  --to T          last threshold (default 0.6)\n"
            << "  --step T        threshold step (default 0.05)\n"
            << "  --rule R        foot-top | literal (default foot-top)\n"
            << "  --extend-to-minimum  extend regions to the nearest E_min\n"
            << "  --png PNG       the curves as a picture (needs X: xvfb-run -a)\n"
            << "  --help          this text\n";
}
}  // namespace

int
main(int argc, char** argv)
{
  std::string in, out, png;
  double from = 0.05, to = 0.6, step = 0.05;
  pcl_decoration::DecorationSegmentationParameters parameters;
  // The curve is the paper's (Fig. 17): sweep the template method, not the refined default.
  parameters.method = pcl_decoration::SegmentationMethod::Template;
  const int stop = pcl_decoration_tools::readCommandLine([&] {
    std::vector<std::string> positional;
    for (int a = 1; a < argc; ++a)
    {
      const std::string arg = argv[a];
      const auto value = [&]() -> std::string {
        if (a + 1 >= argc)
          throw std::invalid_argument(arg + " needs a value");
        return argv[++a];
      };
      if (arg == "--help" || arg == "-h")
      {
        printHelp(argv[0]);
        return true;
      }
      else if (arg == "--from")
        from = parseNumber(arg, value());
      else if (arg == "--to")
        to = parseNumber(arg, value());
      else if (arg == "--step")
        step = parseNumber(arg, value());
      else if (arg == "--png")
        png = value();
      else if (arg == "--extend-to-minimum")
        parameters.segmentation.extend_to_minimum = true;
      else if (arg == "--rule")
      {
        const std::string rule = value();
        if (rule == "literal")
          parameters.segmentation.rule = pcl_decoration::CandidateRule::EveryAreaEdge;
        else if (rule != "foot-top")
          throw std::invalid_argument("--rule must be foot-top or literal, not '" + rule + "'");
      }
      else if (!arg.empty() && arg[0] == '-')
        throw std::invalid_argument("unknown option " + arg + " (see --help)");
      else
        positional.push_back(arg);
    }
    if (positional.size() != 2)
      throw std::invalid_argument("expected INPUT and OUT.csv (see --help)");
    in = positional[0];
    out = positional[1];
    if (!(step > 0.) || !(to >= from) || (to - from) / step > 1000.)
      throw std::invalid_argument("need --step > 0, --to >= --from and at most 1000 thresholds");
    return false;
  });
  if (stop >= 0)
    return stop;

  pcl::PointCloud<pcl::PointXYZL> input;
  pcl_decoration::InputCloudInfo info;
  if (!pcl_decoration::loadInputCloud(in, input, info))
  {
    std::cerr << "error: " << info.error << "\n";
    return 1;
  }
  if (!info.has_label)
  {
    std::cerr << "error: '" << in << "' has no label field (the ground truth)\n";
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(input, *cloud);
  std::vector<std::uint32_t> truth(input.size());
  for (std::size_t k = 0; k < input.size(); ++k)
    truth[k] = input[k].label;

  // The first run estimates the axis; the others reuse it.
  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(cloud);
  pcl_decoration::visualization::CurveSeries undetected{"U_N/N (paper: FP)", {}, {}, {{31, 119, 180}}, false};
  pcl_decoration::visualization::CurveSeries overdetected{"O_N/N (paper: FN)", {}, {}, {{44, 160, 44}}, false};
  pcl_decoration::visualization::CurveSeries error{"ER", {}, {}, {{255, 127, 14}}, false};
  std::string csv = "threshold,U_N/N,O_N/N,ER,IoU,parts\n";
  double best_er = 1e30, best_threshold = from;
  const int count = static_cast<int>(std::floor((to - from) / step + 1e-9)) + 1;
  for (int k = 0; k < count; ++k)
  {
    const double threshold = from + k * step;
    parameters.segmentation.threshold = threshold;
    pipeline.setParameters(parameters);
    std::vector<pcl::PointIndices> parts;
    pipeline.segment(parts);
    if (!pipeline.getErrorMessage().empty())
    {
      std::cerr << "error: " << pipeline.getErrorMessage() << "\n";
      return 1;
    }
    if (k == 0)
      pipeline.setAxis(pcl::PointCloud<pcl_decoration::AxisPoint>::ConstPtr(
          new pcl::PointCloud<pcl_decoration::AxisPoint>(pipeline.getAxis())));
    const auto score = pcl_decoration::evaluateLabels(truth, pcl_decoration::partLabels(parts, cloud->size()));
    char line[160];
    std::snprintf(line, sizeof(line), "%.4f,%.6f,%.6f,%.6f,%.6f,%zu\n", threshold, score.undetected_ratio,
                  score.overdetected_ratio, score.ER, score.IoU, parts.size());
    csv += line;
    std::printf("%s", line);
    undetected.x.push_back(threshold);
    undetected.y.push_back(score.undetected_ratio);
    overdetected.x.push_back(threshold);
    overdetected.y.push_back(score.overdetected_ratio);
    error.x.push_back(threshold);
    error.y.push_back(score.ER);
    if (score.ER < best_er)
    {
      best_er = score.ER;
      best_threshold = threshold;
    }
  }
  // The picture first: a failure leaves no output file.
  if (!png.empty())
  {
    const std::vector<pcl_decoration::visualization::PlotPanel> panels{
        {"Undetected U_N/N", "threshold", "U_N/N", {undetected}},
        {"Over-detected O_N/N", "threshold", "O_N/N", {overdetected}},
        {"Error ratio ER = (U_N + O_N)/N", "threshold", "ER", {error}}};
    if (!pcl_decoration::visualization::savePlot(panels, png, 900, 900))
    {
      std::cerr << "error: cannot write '" << png << "' (no X display? run under xvfb-run -a)\n";
      return 1;
    }
  }
  std::ofstream file(out);
  file << csv;
  file.close();
  if (!file)
  {
    pcl_decoration_tools::removeFile(out);
    std::cerr << "error: cannot write '" << out << "'\n";
    return 1;
  }
  std::printf("smallest ER %.4f at threshold %.2f\n", best_er, best_threshold);
  return 0;
}
