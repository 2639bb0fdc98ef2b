#include "analysis/jam_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <tuple>
#include <sstream>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "common/parse_number.hpp"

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

// One front followed over time. A jam whose cluster splits (a robot inside briefly above
// slow_speed) goes on as several tracks of one jam, which join again when they merge.
struct Track {
  std::vector<std::pair<double, double>> fronts;  // time, unwrapped front position
  int max_size = 0;
  std::vector<int> last_robots;
  bool open = true;
  std::size_t jam = 0;  // the jam it is part of (union-find over JamGroups::parent)
};

// Which tracks are fragments of one jam: a disjoint-set forest over jam ids.
struct JamGroups {
  std::vector<std::size_t> parent;
  std::size_t add() {
    parent.push_back(parent.size());
    return parent.size() - 1;
  }
  std::size_t root(std::size_t j) {
    while (parent[j] != j) j = parent[j] = parent[parent[j]];
    return j;
  }
  void join(std::size_t a, std::size_t b) { parent[root(b)] = root(a); }
};

bool sharesRobot(const Cluster& c, const Track& t) {
  return std::any_of(c.robots.begin(), c.robots.end(), [&](int r) {
    return std::find(t.last_robots.begin(), t.last_robots.end(), r) != t.last_robots.end();
  });
}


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

namespace {

double median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

Trajectory readTrajectory(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw InputError(fmt::format("{}: cannot read the trajectory", csv.string()));
  const auto where = [&](long long line) { return fmt::format("{}:{}", csv.string(), line); };
  std::string line;
  if (!std::getline(in, line)) throw InputError(fmt::format("{}: empty file, no header", csv.string()));
  std::map<std::string, std::size_t> column;
  {
    const auto names = csvCells(line);
    for (std::size_t k = 0; k < names.size(); ++k) column.emplace(names[k], k);
  }
  for (const char* name : {"time", "robot", "s", "speed"}) {
    if (!column.count(name)) {
      throw InputError(fmt::format("{}: no '{}' column in the header (analyze needs time, robot, s and speed)",
                                   csv.string(), name));
    }
  }
  const bool has_distance = column.count("distance") > 0;
  const bool has_group = column.count("group") > 0;

  Trajectory t;
  std::map<std::string, int> robot_index;
  std::map<double, std::vector<Sample>> by_time;
  long long line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    const auto cells = csvCells(line);
    const auto cell = [&](const char* name) -> const std::string& {
      const std::size_t k = column.at(name);
      if (k >= cells.size()) {
        throw InputError(fmt::format("{}: not a trajectory row: {} cells, but '{}' is column {}", where(line_number),
                                     cells.size(), name, k + 1));
      }
      return cells[k];
    };
    const auto number = [&](const char* name) {
      const std::string& text = cell(name);
      const std::optional<double> parsed = parseWholeNumber(text);
      if (!parsed) {
        throw InputError(fmt::format("{}: not a trajectory row: {} '{}' is not a number", where(line_number), name, text));
      }
      const double value = *parsed;
      if (!std::isfinite(value)) {
        throw InputError(fmt::format("{}: {} is {}, not a finite number", where(line_number), name, text));
      }
      return value;
    };
    const std::string& id = cell("robot");
    if (id.empty()) throw InputError(fmt::format("{}: the robot id is empty", where(line_number)));
    const auto [entry, added] = robot_index.emplace(id, static_cast<int>(t.robot_ids.size()));
    if (added) t.robot_ids.push_back(id);
    if (has_group) {
      const std::string& group = cell("group");
      if (group.empty()) throw InputError(fmt::format("{}: the group of robot '{}' is empty", where(line_number), id));
      if (added) {
        t.robot_groups.push_back(group);
      } else if (t.robot_groups[static_cast<std::size_t>(entry->second)] != group) {
        throw InputError(fmt::format("{}: robot '{}' is in group '{}' here and in '{}' before", where(line_number), id,
                                     group, t.robot_groups[static_cast<std::size_t>(entry->second)]));
      }
    }
    Sample x{number("time"), entry->second, number("s"), number("speed"),
             has_distance ? number("distance") : std::numeric_limits<double>::quiet_NaN()};
    by_time[x.time].push_back(x);
  }
  if (by_time.empty()) throw InputError(fmt::format("{}: no rows after the header", csv.string()));

  for (auto& [time, samples] : by_time) {
    std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.robot < b.robot; });
    for (std::size_t k = 1; k < samples.size(); ++k) {
      if (samples[k].robot == samples[k - 1].robot) {
        throw InputError(fmt::format("{}: robot '{}' appears twice at time {} s", csv.string(),
                                     t.robot_ids[static_cast<std::size_t>(samples[k].robot)], time));
      }
    }
    t.times.push_back(time);
    t.steps.push_back(std::move(samples));
  }
  return t;
}

LoopEvidence loopEvidence(const Trajectory& trajectory) {
  LoopEvidence e;
  std::vector<double> implied;
  bool by_odometer = true;
  std::map<int, Sample> last;  // each robot's sample of the step before, if it had one
  for (std::size_t k = 0; k < trajectory.steps.size(); ++k) {
    for (const Sample& x : trajectory.steps[k]) {
      e.longest_position = std::max(e.longest_position, x.s);
      const auto seen = last.find(x.robot);
      const bool consecutive = k > 0 && seen != last.end() && seen->second.time == trajectory.times[k - 1];
      const Sample before = consecutive ? seen->second : x;
      last[x.robot] = x;
      if (!consecutive || x.s >= before.s) continue;  // robots drive forward only: a fall in s is a pass of s = 0
      by_odometer = by_odometer && std::isfinite(x.distance);
      const double driven = std::isfinite(x.distance) ? x.distance - before.distance
                                                      : x.speed * (trajectory.times[k] - trajectory.times[k - 1]);
      implied.push_back(before.s - x.s + driven);
    }
  }
  e.wraps = static_cast<long long>(implied.size());
  if (!implied.empty()) e.implied = median(implied);
  // The odometer is written to 0.1 mm; speed × Δt is exact under SUMO's Euler update and
  // within a step's change of speed under the ballistic one.
  e.tolerance = by_odometer ? 0.01 + 1e-4 * e.implied : 0.5 + 0.02 * e.implied;
  return e;
}

double checkedPerimeter(const Trajectory& trajectory, std::optional<double> given, std::string_view given_by) {
  const LoopEvidence e = loopEvidence(trajectory);
  if (!given) {
    if (e.wraps == 0) {
      throw InputError("no robot passes s = 0 in the trajectory, so its loop length cannot be inferred; give --perimeter");
    }
    return e.implied;
  }
  const double tolerance = e.wraps > 0 ? e.tolerance : 0.01 + 1e-4 * *given;
  if (e.longest_position > *given + tolerance) {
    throw InputError(fmt::format("{} = {} m is shorter than the positions in the trajectory (s up to {} m)", given_by,
                                 *given, e.longest_position));
  }
  if (e.wraps > 0 && std::abs(e.implied - *given) > e.tolerance) {
    throw InputError(fmt::format("{} = {} m does not match the trajectory: its robots pass s = 0 every {:.2f} m",
                                 given_by, *given, e.implied));
  }
  return *given;
}

Trajectory timeWindow(const Trajectory& trajectory, std::optional<double> from, std::optional<double> until) {
  Trajectory part;
  part.robot_ids = trajectory.robot_ids;
  part.robot_groups = trajectory.robot_groups;
  for (std::size_t k = 0; k < trajectory.steps.size(); ++k) {
    const double time = trajectory.times[k];
    if ((from && time < *from) || (until && time > *until)) continue;
    part.times.push_back(time);
    part.steps.push_back(trajectory.steps[k]);
  }
  return part;
}

JamMetrics analyze(const Trajectory& trajectory, const JamParameters& p) {
  JamMetrics m;
  std::vector<Track> tracks;
  JamGroups groups;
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

    // Link this time's clusters to the open tracks they share a robot with. A track goes on
    // with the cluster whose front is nearest its own (so a split leaves the front where it
    // was instead of jumping to another fragment); the other clusters sharing robots with
    // it start tracks of the same jam, and a cluster sharing robots with several tracks
    // joins their jams. A cluster sharing none starts a new jam.
    const std::vector<Cluster> clusters = clustersAt(trajectory.steps[k], p);
    const std::size_t open_before = tracks.size();
    std::vector<std::vector<std::size_t>> sharing(clusters.size());  // open tracks each cluster shares robots with
    std::vector<std::tuple<double, std::size_t, std::size_t>> links;  // front distance, cluster, track
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      jammed_steps += k > 0 ? clusters[c].size : 0;
      for (std::size_t j = 0; j < open_before; ++j) {
        if (!tracks[j].open || !sharesRobot(clusters[c], tracks[j])) continue;
        sharing[c].push_back(j);
        const double last = tracks[j].fronts.back().second;
        links.emplace_back(std::abs(std::remainder(clusters[c].front - last, p.perimeter)), c, j);
      }
    }
    std::sort(links.begin(), links.end());
    std::vector<std::size_t> track_of(clusters.size(), tracks.size() + clusters.size());  // none yet
    std::vector<bool> continued(open_before, false);
    for (const auto& [distance, c, j] : links) {
      if (continued[j] || track_of[c] < tracks.size()) continue;
      continued[j] = true;
      track_of[c] = j;
    }
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      const Cluster& cluster = clusters[c];
      if (track_of[c] >= tracks.size()) {
        Track fresh;
        double front = cluster.front;
        if (sharing[c].empty()) {
          // A jam whose slow cluster vanished for a few steps (every robot in it briefly above
          // slow_speed) comes back where its front would be by now: the same jam.
          const Track* resumed = nullptr;
          for (const Track& t : tracks) {
            const double gap = time - t.fronts.back().first;
            if (t.open || gap > p.min_duration / 4.0 || t.fronts.size() < 2) continue;
            const double expected = t.fronts.back().second + slope(t.fronts) * gap;
            if (std::abs(std::remainder(cluster.front - expected, p.perimeter)) <= p.cluster_gap) resumed = &t;
          }
          if (resumed) {
            fresh.jam = resumed->jam;
            front = resumed->fronts.back().second + std::remainder(cluster.front - resumed->fronts.back().second, p.perimeter);
          } else {
            fresh.jam = groups.add();
          }
        } else {
          // A fragment: unwrapped beside the track it split from, so the jam's fronts stay comparable.
          const Track& from = tracks[sharing[c].front()];
          fresh.jam = from.jam;
          front = from.fronts.back().second + std::remainder(cluster.front - from.fronts.back().second, p.perimeter);
        }
        fresh.fronts.emplace_back(time, front);
        tracks.push_back(std::move(fresh));
        track_of[c] = tracks.size() - 1;
      } else {
        Track& t = tracks[track_of[c]];
        const double previous = t.fronts.back().second;
        // Unwrap: the front moves less than half a loop per step.
        t.fronts.emplace_back(time, previous + std::remainder(cluster.front - previous, p.perimeter));
      }
      Track& t = tracks[track_of[c]];
      for (std::size_t j : sharing[c]) groups.join(t.jam, tracks[j].jam);
      t.max_size = std::max(t.max_size, cluster.size);
      t.last_robots = cluster.robots;
    }
    for (std::size_t j = 0; j < open_before; ++j) {
      if (!continued[j]) tracks[j].open = false;
    }
  }

  // One jam per group of tracks: from its first track's start to its last one's end, its
  // front speed the slope of a line through all its fronts (so short fragments count by
  // how long they last). The headline speed weights jams by duration.
  std::map<std::size_t, std::vector<const Track*>> jams_of;
  for (const Track& t : tracks) jams_of[groups.root(t.jam)].push_back(&t);
  double weighted = 0.0, total_duration = 0.0;
  for (const auto& [root, parts] : jams_of) {
    Jam jam{parts.front()->fronts.front().first, parts.front()->fronts.back().first, 0, 0.0};
    // All its fronts, fragments' too, on one line: in time order, each unwrapped to the
    // image nearest the one before (fragments lie metres apart, never half a loop).
    std::vector<std::pair<double, double>> fronts;
    for (const Track* t : parts) {
      jam.start = std::min(jam.start, t->fronts.front().first);
      jam.end = std::max(jam.end, t->fronts.back().first);
      jam.max_size = std::max(jam.max_size, t->max_size);
      fronts.insert(fronts.end(), t->fronts.begin(), t->fronts.end());
    }
    const double duration = jam.end - jam.start;
    if (duration < p.min_duration) continue;
    std::stable_sort(fronts.begin(), fronts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t k = 1; k < fronts.size(); ++k) {
      fronts[k].second = fronts[k - 1].second + std::remainder(fronts[k].second - fronts[k - 1].second, p.perimeter);
    }
    jam.front_speed = slope(fronts);
    m.jams.push_back(jam);
    weighted += jam.front_speed * duration;
    total_duration += duration;
  }
  std::sort(m.jams.begin(), m.jams.end(), [](const Jam& a, const Jam& b) { return a.start < b.start; });
  m.jam_front_speed = total_duration > 0.0 ? weighted / total_duration : 0.0;
  m.jam_present = !m.jams.empty();
  m.jam_front_speed = total_duration > 0.0 ? weighted / total_duration : 0.0;
  m.jammed_fraction = robot_steps > 0 ? static_cast<double>(jammed_steps) / static_cast<double>(robot_steps) : 0.0;
  if (robot_steps > 0) {
    m.mean_speed = sum / static_cast<double>(robot_steps);
    m.speed_stddev = std::sqrt(std::max(0.0, sum_squares / static_cast<double>(robot_steps) - m.mean_speed * m.mean_speed));
  }
  const double span = trajectory.times.empty() ? 0.0 : trajectory.times.back() - trajectory.times.front();
  m.throughput = span > 0.0 ? static_cast<double>(passes) / (span / 3600.0) : 0.0;
  // Robots on the loop: the most at any one time (vehicles may come and go, as in SUMO's fcd output).
  std::size_t robots = 0;
  for (const auto& step : trajectory.steps) robots = std::max(robots, step.size());
  m.density = static_cast<double>(robots) / (p.perimeter / 1000.0);
  m.flow = m.density * m.mean_speed * 3.6;
  return m;
}

std::vector<std::pair<std::string, JamMetrics>> analyzeGroups(const Trajectory& trajectory, const JamParameters& p) {
  std::vector<std::pair<std::string, JamMetrics>> result;
  std::vector<std::string> names;
  for (const std::string& group : trajectory.robot_groups) {
    if (std::find(names.begin(), names.end(), group) == names.end()) names.push_back(group);
  }
  for (const std::string& name : names) {
    Trajectory part;
    part.robot_ids = trajectory.robot_ids;
    part.robot_groups = trajectory.robot_groups;
    for (std::size_t k = 0; k < trajectory.steps.size(); ++k) {
      std::vector<Sample> step;
      for (const Sample& x : trajectory.steps[k]) {
        if (trajectory.robot_groups[static_cast<std::size_t>(x.robot)] == name) step.push_back(x);
      }
      if (step.empty()) continue;
      part.times.push_back(trajectory.times[k]);
      part.steps.push_back(std::move(step));
    }
    result.emplace_back(name, analyze(part, p));
  }
  return result;
}

nlohmann::ordered_json toJson(const JamMetrics& m) {
  auto jams = nlohmann::ordered_json::array();
  for (const Jam& j : m.jams) {
    jams.push_back({{"start", j.start}, {"end", j.end}, {"max_size", j.max_size}, {"front_speed", j.front_speed}});
  }
  // No jam, no front: null rather than a 0.0 that reads as a standing jam.
  const auto front = [&](double scale) { return m.jam_present ? nlohmann::ordered_json(m.jam_front_speed * scale) : nullptr; };
  return {{"jam_present", m.jam_present},
          {"jam_front_speed", front(1.0)},
          {"jam_front_speed_kmh", front(3.6)},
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
