#include "analysis/jam_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "common/errors.hpp"

namespace jamlab::analysis {
namespace {

// A cluster of slow robots at one time: its downstream front (the leading slow robot's
// position, unwrapped to follow the jam) and its size.
struct Cluster {
  double front = 0.0;  // m
  int size = 0;
  std::vector<int> robots;
};

double wrap(double x, double perimeter) {
  const double r = std::fmod(x, perimeter);
  return r < 0.0 ? r + perimeter : r;
}

// Slow robots grouped into clusters around the loop, fronts in [0, perimeter).
std::vector<Cluster> clustersAt(const std::vector<Sample>& step, const JamParameters& p) {
  std::vector<const Sample*> slow;
  for (const Sample& x : step) {
    if (x.speed < p.slow_speed) slow.push_back(&x);
  }
  std::vector<Cluster> clusters;
  if (slow.empty()) return clusters;
  std::sort(slow.begin(), slow.end(), [](const Sample* a, const Sample* b) { return a->s < b->s; });
  // Start a cluster after the largest gap, so no cluster is split by the 120 → 0 wrap.
  std::size_t start = 0;
  double widest = -1.0;
  for (std::size_t k = 0; k < slow.size(); ++k) {
    const double gap = wrap(slow[(k + 1) % slow.size()]->s - slow[k]->s, p.perimeter);
    if (gap > widest || slow.size() == 1) {
      widest = gap;
      start = (k + 1) % slow.size();
    }
  }
  Cluster current;
  for (std::size_t n = 0; n < slow.size(); ++n) {
    const Sample* x = slow[(start + n) % slow.size()];
    if (current.size > 0 && wrap(x->s - current.front, p.perimeter) > p.cluster_gap) {
      clusters.push_back(current);
      current = {};
    }
    current.front = x->s;
    ++current.size;
    current.robots.push_back(x->robot);
  }
  clusters.push_back(current);
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(), [&](const Cluster& c) { return c.size < p.min_size; }),
                 clusters.end());
  return clusters;
}

struct Track {
  std::vector<std::pair<double, double>> fronts;  // time, unwrapped front position
  int max_size = 0;
  std::vector<int> last_robots;
  bool open = true;
};

double slope(const std::vector<std::pair<double, double>>& points) {
  double mt = 0.0, ms = 0.0;
  for (const auto& [t, s] : points) {
    mt += t;
    ms += s;
  }
  mt /= static_cast<double>(points.size());
  ms /= static_cast<double>(points.size());
  double num = 0.0, den = 0.0;
  for (const auto& [t, s] : points) {
    num += (t - mt) * (s - ms);
    den += (t - mt) * (t - mt);
  }
  return den > 0.0 ? num / den : 0.0;
}

}  // namespace

Trajectory readTrajectory(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw InputError(fmt::format("{}: cannot read the trajectory", csv.string()));
  std::string line;
  std::getline(in, line);
  std::map<std::string, int> column;
  {
    std::stringstream header(line);
    int k = 0;
    for (std::string name; std::getline(header, name, ',');) column[name] = k++;
  }
  for (const char* name : {"time", "robot", "s", "speed", "distance"}) {
    if (!column.count(name)) throw InputError(fmt::format("{}: no '{}' column in the header", csv.string(), name));
  }
  Trajectory t;
  long long line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    try {
      Sample x{std::stod(cells.at(column["time"])), std::stoi(cells.at(column["robot"])), std::stod(cells.at(column["s"])),
               std::stod(cells.at(column["speed"])), std::stod(cells.at(column["distance"]))};
      if (t.times.empty() || x.time > t.times.back()) {
        t.times.push_back(x.time);
        t.steps.emplace_back();
      }
      t.steps.back().push_back(x);
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}:{}: not a trajectory row", csv.string(), line_number));
    }
  }
  return t;
}

JamMetrics analyze(const Trajectory& trajectory, const JamParameters& p) {
  JamMetrics m;
  std::vector<Track> tracks;
  long long robot_steps = 0, jammed_steps = 0;
  double sum = 0.0, sum_squares = 0.0;
  std::map<int, double> last_speed, last_s;
  std::map<int, bool> braking;
  long long passes = 0;

  for (std::size_t k = 0; k < trajectory.steps.size(); ++k) {
    const double time = trajectory.times[k];
    const double dt = k > 0 ? time - trajectory.times[k - 1] : 0.0;
    for (const Sample& x : trajectory.steps[k]) {
      if (k > 0) {
        ++robot_steps;
        sum += x.speed;
        sum_squares += x.speed * x.speed;
        const double before = last_speed[x.robot];
        if (x.speed < p.stop_speed && before >= p.stop_speed) ++m.stop_events;
        const bool now_braking = dt > 0.0 && (before - x.speed) / dt > p.braking;
        if (now_braking && !braking[x.robot]) ++m.braking_events;
        braking[x.robot] = now_braking;
        if (x.s < last_s[x.robot] - p.perimeter / 2.0) ++passes;  // wrapped past s = 0
      }
      last_speed[x.robot] = x.speed;
      last_s[x.robot] = x.s;
    }

    // Link this time's clusters to open tracks sharing a robot, else start new tracks.
    std::vector<Cluster> clusters = clustersAt(trajectory.steps[k], p);
    std::vector<bool> continued(tracks.size(), false);
    for (Cluster& c : clusters) {
      jammed_steps += k > 0 ? c.size : 0;
      Track* match = nullptr;
      for (std::size_t j = 0; j < tracks.size(); ++j) {
        if (!tracks[j].open || continued[j]) continue;
        const bool shares = std::any_of(c.robots.begin(), c.robots.end(), [&](int r) {
          return std::find(tracks[j].last_robots.begin(), tracks[j].last_robots.end(), r) != tracks[j].last_robots.end();
        });
        if (shares) {
          match = &tracks[j];
          continued[j] = true;
          break;
        }
      }
      if (!match) {
        tracks.push_back({});
        continued.push_back(true);
        match = &tracks.back();
        match->fronts.emplace_back(time, c.front);
      } else {
        const double previous = match->fronts.back().second;
        // Unwrap: the front moves less than half a loop per step.
        const double front = previous + std::remainder(c.front - previous, p.perimeter);
        match->fronts.emplace_back(time, front);
      }
      match->max_size = std::max(match->max_size, c.size);
      match->last_robots = c.robots;
    }
    for (std::size_t j = 0; j < continued.size() && j < tracks.size(); ++j) {
      if (!continued[j]) tracks[j].open = false;
    }
  }

  double weighted = 0.0, total_duration = 0.0;
  for (const Track& t : tracks) {
    const double duration = t.fronts.back().first - t.fronts.front().first;
    if (duration < p.min_duration) continue;
    Jam jam{t.fronts.front().first, t.fronts.back().first, t.max_size, slope(t.fronts)};
    m.jams.push_back(jam);
    weighted += jam.front_speed * duration;
    total_duration += duration;
  }
  m.jam_present = !m.jams.empty();
  m.jam_front_speed = total_duration > 0.0 ? weighted / total_duration : 0.0;
  m.jammed_fraction = robot_steps > 0 ? static_cast<double>(jammed_steps) / static_cast<double>(robot_steps) : 0.0;
  if (robot_steps > 0) {
    m.mean_speed = sum / static_cast<double>(robot_steps);
    m.speed_stddev = std::sqrt(std::max(0.0, sum_squares / static_cast<double>(robot_steps) - m.mean_speed * m.mean_speed));
  }
  const double span = trajectory.times.empty() ? 0.0 : trajectory.times.back() - trajectory.times.front();
  m.throughput = span > 0.0 ? static_cast<double>(passes) / (span / 3600.0) : 0.0;
  const std::size_t robots = trajectory.steps.empty() ? 0 : trajectory.steps.front().size();
  m.density = static_cast<double>(robots) / (p.perimeter / 1000.0);
  m.flow = m.density * m.mean_speed * 3.6;
  return m;
}

nlohmann::ordered_json toJson(const JamMetrics& m) {
  auto jams = nlohmann::ordered_json::array();
  for (const Jam& j : m.jams) {
    jams.push_back({{"start", j.start}, {"end", j.end}, {"max_size", j.max_size}, {"front_speed", j.front_speed}});
  }
  return {{"jam_present", m.jam_present},
          {"jam_front_speed", m.jam_front_speed},
          {"jam_front_speed_kmh", m.jam_front_speed * 3.6},
          {"jammed_fraction", m.jammed_fraction},
          {"speed_stddev", m.speed_stddev},
          {"mean_speed", m.mean_speed},
          {"stop_events", m.stop_events},
          {"braking_events", m.braking_events},
          {"throughput", m.throughput},
          {"density", m.density},
          {"flow", m.flow},
          {"jams", jams},
          {"units",
           {{"jam_front_speed", "m/s, negative = upstream"}, {"throughput", "robots/h past s = 0"},
            {"density", "robots/km"}, {"flow", "robots/h"}}}};
}

}  // namespace jamlab::analysis
