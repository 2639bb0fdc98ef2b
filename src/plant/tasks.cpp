#include "plant/tasks.hpp"

#include <algorithm>
#include <random>

namespace jamlab::plant {

std::vector<Task> generateTasks(const TaskParameters& p, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto draw = [&](const DwellRange& range) { return range.min + (range.max - range.min) * unit(random); };

  std::vector<int> eligible = p.stations;
  std::sort(eligible.begin(), eligible.end());
  std::vector<Task> tasks(static_cast<std::size_t>(p.products));
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    Task& task = tasks[k];
    task.id = static_cast<int>(k);
    for (int station : eligible) {
      if (unit(random) < p.probability) {
        task.stations.push_back(station);
        task.station_dwell.push_back(draw(p.station_dwell));
      }
    }
    task.discharge_dwell = draw(p.discharge_dwell);
    task.initial_dwell = draw(p.initial_dwell);
  }
  return tasks;
}

TaskPool::TaskPool(std::vector<Task> tasks, AssignmentRule rule) : pending_(std::move(tasks)), rule_(rule) {}

double TaskPool::maximumWorkWith(const Task& task) const {
  std::array<double, kStations> work = work_;
  for (std::size_t k = 0; k < task.stations.size(); ++k) {
    work[static_cast<std::size_t>(task.stations[k] - 1)] += task.station_dwell[k];
  }
  return *std::max_element(work.begin(), work.end());
}

std::optional<Task> TaskPool::take() {
  if (pending_.empty()) return std::nullopt;
  auto chosen = pending_.begin();
  if (rule_ == AssignmentRule::even) {
    double best = maximumWorkWith(*chosen);
    for (auto it = std::next(pending_.begin()); it != pending_.end(); ++it) {
      const double candidate = maximumWorkWith(*it);
      if (candidate < best) {  // ties keep the oldest task
        best = candidate;
        chosen = it;
      }
    }
  }
  Task task = std::move(*chosen);
  pending_.erase(chosen);
  for (std::size_t k = 0; k < task.stations.size(); ++k) {
    work_[static_cast<std::size_t>(task.stations[k] - 1)] += task.station_dwell[k];
  }
  return task;
}

}  // namespace jamlab::plant
