#include <pcl_decoration/impl/rectangular_surface_classification.hpp>
#include "detail/instantiate.h"

#include <pcl/point_types.h>

#include <algorithm>
#include <numeric>

namespace pcl_decoration
{
namespace
{
/** \brief One sample of a profile before sorting. */
struct ProfileSample
{
  float l;
  float d;
  pcl::index_t index;
};

/** \brief \a samples sorted by l (ties by input index) into \a profile. */
void
fillProfile(std::vector<ProfileSample>& samples, double period, Profile& profile)
{
  std::sort(samples.begin(), samples.end(), [](const ProfileSample& a, const ProfileSample& b) {
    return a.l < b.l || (a.l == b.l && a.index < b.index);
  });
  profile.period = period;
  profile.l.resize(samples.size());
  profile.d.resize(samples.size());
  profile.indices.resize(samples.size());
  for (std::size_t r = 0; r < samples.size(); ++r)
  {
    profile.l[r] = samples[r].l;
    profile.d[r] = samples[r].d;
    profile.indices[r] = samples[r].index;
  }
}
}  // namespace

bool
makeRectangularSurfaceProfiles(const pcl::PointCloud<RectangularSurfacePoint>& surface, const pcl::Indices& indices,
                               const std::vector<double>& ring_periods, int sector_count,
                               RectangularSurfaceProfiles& profiles)
{
  if (!indices.empty() && indices.size() != surface.size())
  {
    PCL_ERROR("[pcl_decoration::makeRectangularSurfaceProfiles] %zu surface entries for %zu indices.\n", surface.size(),
              indices.size());
    return false;
  }
  int max_sector = -1;
  for (const auto& entry : surface)
    max_sector = std::max(max_sector, entry.sector);
  const int m = sector_count > 0 ? sector_count : max_sector + 1;
  const auto assigned = [](const RectangularSurfacePoint& e) {
    return e.ring >= 0 && e.sector >= 0 && std::isfinite(e.u_l) && std::isfinite(e.u_d) && std::isfinite(e.v_l) &&
           std::isfinite(e.v_d);
  };
  std::vector<std::vector<ProfileSample>> ring_members(ring_periods.size()), strip_members(std::max(m, 0));
  pcl::Indices unassigned;
  for (std::size_t k = 0; k < surface.size(); ++k)
  {
    const RectangularSurfacePoint& e = surface[k];
    if (!assigned(e))
    {
      unassigned.push_back(indices.empty() ? static_cast<pcl::index_t>(k) : indices[k]);
      continue;
    }
    if (static_cast<std::size_t>(e.ring) >= ring_periods.size() || e.sector >= m)
    {
      PCL_ERROR("[pcl_decoration::makeRectangularSurfaceProfiles] Entry %zu has ring %d / sector %d, out of "
                "range (%zu rings, %d sectors).\n",
                k, e.ring, e.sector, ring_periods.size(), m);
      return false;
    }
    const pcl::index_t index = indices.empty() ? static_cast<pcl::index_t>(k) : indices[k];
    ring_members[e.ring].push_back({e.u_l, e.u_d, index});
    strip_members[e.sector].push_back({e.v_l, e.v_d, index});
  }
  for (const double period : ring_periods)
    if (!(period > 0.) || !std::isfinite(period))
    {
      PCL_ERROR("[pcl_decoration::makeRectangularSurfaceProfiles] A ring period is not positive.\n");
      return false;
    }
  std::sort(unassigned.begin(), unassigned.end());

  profiles.rings.assign(ring_periods.size(), Profile());
  profiles.strips.assign(strip_members.size(), Profile());
  // Each profile on its own (any thread count gives the same profiles).
  const auto rings = static_cast<std::ptrdiff_t>(ring_members.size());
#pragma omp parallel for schedule(dynamic)
  for (std::ptrdiff_t k = 0; k < rings + static_cast<std::ptrdiff_t>(strip_members.size()); ++k)
    if (k < rings)
      fillProfile(ring_members[k], ring_periods[k], profiles.rings[k]);
    else
      fillProfile(strip_members[k - rings], 0., profiles.strips[k - rings]);
  profiles.unassigned = std::move(unassigned);
  return true;
}

namespace detail
{
std::vector<double>
ringRadii(const std::vector<double>& axis_radii, const pcl::PointCloud<RectangularSurfacePoint>& surface,
          double& limb_radius)
{
  std::vector<std::vector<float>> ring_distances(axis_radii.size());
  for (const RectangularSurfacePoint& point : surface)
    if (point.ring >= 0)
      ring_distances[point.ring].push_back(point.u_d);
  const auto median = [](std::vector<float> values) {
    if (values.empty())
      return 0.;
    auto middle = values.begin() + values.size() / 2;
    std::nth_element(values.begin(), middle, values.end());
    return static_cast<double>(*middle);
  };
  std::vector<float> all_radii;
  for (const double radius : axis_radii)
    if (radius > 0.)
      all_radii.push_back(static_cast<float>(radius));
  std::vector<double> ring_radius(axis_radii.size());
  for (std::size_t i = 0; i < axis_radii.size(); ++i)
    ring_radius[i] = axis_radii[i] > 0. ? axis_radii[i] : median(ring_distances[i]);
  if (all_radii.empty())
    for (const auto& distances : ring_distances)
      all_radii.insert(all_radii.end(), distances.begin(), distances.end());
  limb_radius = median(all_radii);
  for (auto& r : ring_radius)
    if (!(r > 0.))
      r = limb_radius > 0. ? limb_radius : 1.;
  return ring_radius;
}
}  // namespace detail
}  // namespace pcl_decoration

PCL_DECORATION_INSTANTIATE(pcl_decoration::RectangularSurfaceClassification)
