// Where the circuit's robots stand at the start (circuit.placement), and the rules that they
// stand clear of each other there, all checked when the experiment loads, before any output.

#include "config/placement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "config/key_table.hpp"
#include "config/loading.hpp"

namespace jamlab::config {
namespace {

// Tells the placement's random stream apart from the others seeded by run.seed.
constexpr std::uint64_t kPlacementStream = 0x706c616365;  // "place"

// On a loop with junction lanes, robots are placed along its edges alone (SUMO inserts
// vehicles on edges only): `along` [m, in [0, edges' total length)] -> loop position [m].
double loopPosition(const network::Loop& loop, double along) {
  const network::Segment* last = nullptr;
  for (const network::Segment& segment : loop.segments) {
    if (segment.internal) continue;
    if (along < segment.length) return segment.offset + along;
    along -= segment.length;
    last = &segment;
  }
  return last->offset + last->length;  // rounding at the very end of the last edge
}

}  // namespace

std::vector<double> placeRobots(const Experiment& e, const KeyFailure& fail) {
  const auto& c = e.circuit;
  const double perimeter = e.loop.perimeter;  // m, of the loop read from the net
  const auto n = static_cast<std::size_t>(e.robots);
  std::vector<double> positions(n);
  // Where robots may stand: the whole loop, or its edges alone when it has junction lanes.
  double room = perimeter;
  if (e.loop.internal_lanes) {
    room = 0.0;
    for (const network::Segment& segment : e.loop.segments) room += segment.internal ? 0.0 : segment.length;
  }
  const auto place = [&](double along) { return e.loop.internal_lanes ? loopPosition(e.loop, along) : along; };
  const auto internalAt = [&](double s) -> const network::Segment* {
    const network::Segment& segment = e.loop.segments[e.loop.locate(s).segment];
    return segment.internal ? &segment : nullptr;
  };
  switch (c.placement) {
    case Placement::even: {
      // The placement error has a stream of its own, so it never shifts the noise's draws.
      std::seed_seq seeds{e.run.seed, kPlacementStream};
      std::mt19937_64 source(seeds);
      std::uniform_real_distribution<double> error(-c.placement_jitter, c.placement_jitter);
      for (std::size_t k = 0; k < n; ++k) {
        double along = room * static_cast<double>(k) / static_cast<double>(n);
        if (c.placement_jitter > 0.0) along = std::fmod(along + error(source) + room, room);
        positions[k] = place(along);
      }
      break;
    }
    case Placement::queue: {
      double head = c.queue_head;  // along the edges alone, on a loop with junction lanes
      if (const network::Segment* lane = internalAt(c.queue_head)) {
        fail("circuit.queue_head", fmt::format("{} m lies on the junction lane '{}' [{}, {}) m; SUMO "
                                     "inserts vehicles on edges only", c.queue_head, lane->id, lane->offset, lane->offset + lane->length));
      }
      for (const network::Segment& segment : e.loop.segments) {
        if (segment.internal && segment.offset < c.queue_head) head -= segment.length;
      }
      for (std::size_t k = 0; k < n; ++k) {
        const double along = head - static_cast<double>(k) * (e.robot.length + c.queue_gap);
        positions[k] = place(std::fmod(std::fmod(along, room) + room, room));
      }
      break;
    }
    case Placement::insert:
      // Robot 0 alone at the start; the others enter later at the same place (the run).
      if (const network::Segment* lane = internalAt(c.insert_position)) {
        fail("circuit.insert_position", fmt::format("{} m lies on the junction lane '{}' [{}, {}) m; "
                                     "SUMO inserts vehicles on edges only", c.insert_position, lane->id, lane->offset,
                                     lane->offset + lane->length));
      }
      return {c.insert_position};
    case Placement::list:
      positions = c.positions;
      for (std::size_t k = 0; k < n; ++k) {
        if (const network::Segment* lane = internalAt(positions[k])) {
          fail("circuit.positions", fmt::format("robot {} at {} m lies on the junction lane '{}' [{}, {}) "
                                       "m; SUMO inserts vehicles on edges only", k, positions[k], lane->id, lane->offset,
                                       lane->offset + lane->length));
        }
      }
      break;
  }
  if (e.loop.internal_lanes && n > 1) {
    // The edges alone hold less than the loop, so robots that fit the loop may not fit them.
    std::vector<double> sorted = positions;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 0; k < n; ++k) {
      const double gap = std::fmod(sorted[(k + 1) % n] - sorted[k] + perimeter, perimeter) - e.robot.length;
      if (gap < e.control.min_safety_distance - 1e-9) {
        fail("circuit.robots", fmt::format("{} robots placed on the loop's edges (its junction lanes, "
                                     "where SUMO inserts no vehicle, left out: {} m of {} m) come within d_min = {} m "
                                     "of each other at {} m", n, room, perimeter, e.control.min_safety_distance, sorted[k]));
      }
    }
  }
  return positions;
}

// Robots queued at rest, d_min apart, must fit on a loop of `loop` m.
void requireRobotsFit(const Experiment& e, const KeyFailure& fail, std::string_view key, int robots, double loop) {
  const double slot = e.robot.length + e.control.min_safety_distance;  // m each robot needs at rest
  if (static_cast<double>(robots) * slot > loop + 1e-9) {
    fail(key, fmt::format("{} robots of {} m do not fit on the {} m loop at d_min = {} m (at most {})", robots,
                          e.robot.length, loop, e.control.min_safety_distance,
                          static_cast<int>(std::floor(loop / slot + 1e-9))));
  }
}

void checkFleetsFit(const Experiment& e, const KeyFailure& fail) {
  const auto& c = e.circuit;
  const double perimeter = e.loop.perimeter;  // m, of the loop read from the net
  std::vector<double> length(static_cast<std::size_t>(e.robots)), d_min(length.size());
  double needed = 0.0;
  for (std::size_t k = 0; k < e.fleets.size(); ++k) {
    const FleetSettings& f = e.fleets[k];
    for (int i : e.fleet_members[k]) {
      length[static_cast<std::size_t>(i)] = f.robot.length;
      d_min[static_cast<std::size_t>(i)] = f.parameters.min_safety_distance;
      needed += f.robot.length + f.parameters.min_safety_distance;
    }
  }
  if (needed > perimeter + 1e-9) {
    fail("fleet", fmt::format("the fleets' {} vehicles need {} m at rest (each its robot.length + "
                              "robot.min_safety_distance), more than the {} m loop",
                              e.robots, needed, perimeter));
  }
  const auto n = length.size();
  if (n < 2) return;
  if (c.placement == Placement::even) {
    const double spacing = perimeter / static_cast<double>(n) - 2.0 * c.placement_jitter;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t ahead = (k + 1) % n;  // the even placement puts vehicle k + 1 ahead of k
      if (spacing - length[ahead] < d_min[k] - 1e-9) {
        fail("circuit.robots", fmt::format("evenly placed, vehicle {} stands {} m behind vehicle {} ({} m long), less "
                                           "than its d_min = {} m",
                                           k, spacing - length[ahead], ahead, length[ahead], d_min[k]));
      }
    }
  } else {
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.positions[a] < c.positions[b]; });
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t self = order[k], ahead = order[(k + 1) % n];
      const double gap = std::fmod(c.positions[ahead] - c.positions[self] + perimeter, perimeter) - length[ahead];
      if (gap < d_min[self] - 1e-9) {
        fail("circuit.positions", fmt::format("vehicle {} at {} m stands {} m behind vehicle {}, less than its d_min = {} m",
                                              self, c.positions[self], gap, ahead, d_min[self]));
      }
    }
  }
}

void checkPlacement(const Experiment& e, const KeyFailure& fail) {
  const auto& c = e.circuit;
  const double perimeter = e.loop.perimeter;  // m, of the loop read from the net
  const double d_min = e.control.min_safety_distance;
  if (e.fleets.empty()) requireRobotsFit(e, fail, "circuit.robots", e.robots, perimeter);
  if (c.placement_jitter > 0.0 && c.placement != Placement::even) {
    fail("circuit.placement_jitter", fmt::format("applies to the even placement only, not to '{}'", placementName(c.placement)));
  }
  switch (c.placement) {
    case Placement::even: {
      // Two neighbours displaced towards each other by the full jitter must still stand d_min apart.
      const double closest = perimeter / static_cast<double>(e.robots) - e.robot.length - 2.0 * c.placement_jitter;
      if (e.fleets.empty() && e.robots > 1 && c.placement_jitter > 0.0 && closest < d_min - 1e-9) {
        fail("circuit.placement_jitter", fmt::format("{} m could bring two of {} robots to a gap of {} m, less than "
                                                     "d_min = {} m",
                                                     c.placement_jitter, e.robots, closest, d_min));
      }
      break;
    }
    case Placement::queue: {
      if (c.queue_gap < d_min) fail("circuit.queue_gap", fmt::format("must be at least d_min = {} m, got {}", d_min, c.queue_gap));
      if (c.queue_head >= perimeter) fail("circuit.queue_head", fmt::format("must lie on the loop [0, {})", perimeter));
      // The queue's tail must not reach round the loop to within d_min of its head.
      const double tail_to_head = perimeter - static_cast<double>(e.robots) * (e.robot.length + c.queue_gap) + c.queue_gap;
      if (e.robots > 1 && tail_to_head < d_min - 1e-9) {
        fail("circuit.queue_gap", fmt::format("a queue of {} robots at {} m gaps leaves {} m from its tail round to its "
                                              "head, less than d_min = {} m",
                                              e.robots, c.queue_gap, tail_to_head, d_min));
      }
      break;
    }
    case Placement::insert: {
      if (!e.fleets.empty()) fail("circuit.placement", "insert does not take [[fleet]] groups; place them even or as a list");
      if (c.insert_position >= perimeter) {
        fail("circuit.insert_position", fmt::format("must lie on the loop [0, {})", perimeter));
      }
      const double gap = insertGap(e);
      if (gap < d_min - 1e-9) fail("circuit.insert_gap", fmt::format("must be at least d_min = {} m, got {}", d_min, gap));
      // The last robot enters with the gap free on both sides: every robot then holds its
      // length and the gap's bumper part.
      const double bumper_gap = e.control.inter_robot_distance == control::InterRobotDistance::centre ? gap - e.robot.length : gap;
      const double needs = static_cast<double>(e.robots) * (e.robot.length + bumper_gap);
      if (e.robots > 1 && needs > perimeter + 1e-9) {
        fail("circuit.insert_gap", fmt::format("{} robots of {} m entering {} m apart need {} m, more than the {} m loop",
                                               e.robots, e.robot.length, gap, needs, perimeter));
      }
      break;
    }
    case Placement::list: {
      if (static_cast<int>(c.positions.size()) != e.robots) {
        fail("circuit.positions", fmt::format("lists {} positions for {} robots", c.positions.size(), e.robots));
      }
      for (double s : c.positions) {
        if (s >= perimeter) fail("circuit.positions", fmt::format("position {} lies off the loop [0, {})", s, perimeter));
      }
      std::vector<double> sorted = c.positions;
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t k = 0; k < sorted.size() && sorted.size() > 1 && e.fleets.empty(); ++k) {
        const double ahead = k + 1 < sorted.size() ? sorted[k + 1] - sorted[k] : sorted[0] + perimeter - sorted[k];
        if (ahead - e.robot.length < d_min - 1e-9) {
          fail("circuit.positions", fmt::format("robots at {} m and {} m are closer than d_min = {} m", sorted[k],
                                                k + 1 < sorted.size() ? sorted[k + 1] : sorted[0], d_min));
        }
      }
      break;
    }
  }
  if (!e.fleets.empty()) checkFleetsFit(e, fail);
}

std::vector<double> initialPositions(const Experiment& e) {
  const Origins none;
  return placeRobots(e, KeyFailure(e.source, none));
}

}  // namespace jamlab::config
