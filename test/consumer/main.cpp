// Uses the installed library as an outside project would: generate a small labelled limb and score
// a labelling that misses one decoration point. Exits 0 only when the figures are the expected ones.
#include <pcl_decoration/evaluation.h>
#include <pcl_decoration/synthetic_limb.h>

#include <iostream>

int
main()
{
  auto parameters = pcl_decoration::SyntheticLimbParameters::preset("arm");
  parameters.point_count = 2000;
  const pcl_decoration::SyntheticLimb limb(parameters);
  pcl::PointCloud<pcl::PointXYZL> cloud;
  limb.generate(cloud);

  std::vector<std::uint32_t> truth, predicted;
  for (const auto& p : cloud.points)
    truth.push_back(p.label);
  predicted = truth;
  std::size_t decoration = 0;
  for (std::size_t i = 0; i < predicted.size(); ++i)
    if (predicted[i] != 0 && decoration++ == 0)
      predicted[i] = 0;  // miss exactly one decoration point
  const auto score = pcl_decoration::evaluateLabels(truth, predicted);
  std::cout << score.toJson() << std::endl;
  const bool ok = decoration > 0 && score.N == decoration && score.U_N == 1 && score.O_N == 0;
  return ok ? 0 : 1;
}
