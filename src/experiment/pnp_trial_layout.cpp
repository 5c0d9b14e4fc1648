#include <algorithm>

#include "pnp_trial_layout.hpp"

namespace scooter::experiment {

PnpLayout layOut(int t, const RunContext& run, Worker& worker, std::mt19937_64& rng) {
  const std::vector<twin::Tag>& tags = run.scene->tags();
  PnpLayout layout;
  layout.names = shuffledNames(run.catalogue, rng);
  layout.names.resize(std::min(layout.names.size(), tags.size()));
  twin::World& world = worker.load(layout.names);
  std::vector<std::string> surfaces;
  for (const auto& tag : tags)
    if (std::find(surfaces.begin(), surfaces.end(), tag.surface) == surfaces.end())
      surfaces.push_back(tag.surface);
  std::bernoulli_distribution coin(0.5);
  for (std::size_t k = 0; k < layout.names.size(); ++k) {
    layout.items.push_back(poseOnTag(*run.scene, tags[k], layout.names[k], coin(rng)));
    std::vector<std::string> elsewhere;
    for (const auto& surface : surfaces)
      if (surface != tags[k].surface) elsewhere.push_back(surface);
    layout.target_of.push_back(
        elsewhere[std::uniform_int_distribution<std::size_t>(0, elsewhere.size() - 1)(rng)]);
  }
  for (const auto& surface : surfaces) {
    std::vector<OnTag*> row;
    for (auto& item : layout.items)
      if (item.surface == surface) row.push_back(&item);
    spreadAlongLine(row, run.scene->surface(surface));
  }
  for (const auto& item : layout.items) {
    const twin::Surface& surface = run.scene->surface(item.surface);
    Eigen::Isometry3d X_SO = Eigen::Isometry3d::Identity();
    X_SO.linear() = item.R_SO;
    X_SO.translation() = Eigen::Vector3d(item.x_S, item.y_S, item.half_S.z() + 0.002);
    world.placeObject(item.object, surface.X_WS * X_SO);
  }
  settle(world, t);
  layout.order.resize(layout.items.size());
  for (std::size_t k = 0; k < layout.order.size(); ++k) layout.order[k] = k;
  std::shuffle(layout.order.begin(), layout.order.end(), rng);
  const int tasks = run.options.tasks_per_trial;
  if (tasks > 0 && static_cast<std::size_t>(tasks) < layout.order.size())
    layout.order.resize(tasks);
  return layout;
}

}  // namespace scooter::experiment
