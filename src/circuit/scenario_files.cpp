#include "circuit/scenario_files.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "common/errors.hpp"
#include "scenario/sumo_files.hpp"

namespace jamlab::circuit {
namespace fs = std::filesystem;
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

std::vector<double> initialPositions(const config::Experiment& e) {
  const auto& c = e.circuit;
  const auto n = static_cast<std::size_t>(c.robots);
  std::vector<double> positions(n);
  // Where robots may stand: the whole loop, or its edges alone when it has junction lanes.
  double room = c.perimeter;
  if (c.loop.internal_lanes) {
    room = 0.0;
    for (const network::Segment& segment : c.loop.segments) room += segment.internal ? 0.0 : segment.length;
  }
  const auto place = [&](double along) { return c.loop.internal_lanes ? loopPosition(c.loop, along) : along; };
  const auto internalAt = [&](double s) -> const network::Segment* {
    const network::Segment& segment = c.loop.segments[c.loop.locate(s).segment];
    return segment.internal ? &segment : nullptr;
  };
  switch (c.placement) {
    case config::Placement::even: {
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
    case config::Placement::queue: {
      double head = c.queue_head;  // along the edges alone, on a loop with junction lanes
      if (const network::Segment* lane = internalAt(c.queue_head)) {
        throw InputError(fmt::format("{}: circuit.queue_head: {} m lies on the junction lane '{}' [{}, {}) m; SUMO "
                                     "inserts vehicles on edges only",
                                     e.source.string(), c.queue_head, lane->id, lane->offset, lane->offset + lane->length));
      }
      for (const network::Segment& segment : c.loop.segments) {
        if (segment.internal && segment.offset < c.queue_head) head -= segment.length;
      }
      for (std::size_t k = 0; k < n; ++k) {
        const double along = head - static_cast<double>(k) * (e.robot.length + c.queue_gap);
        positions[k] = place(std::fmod(std::fmod(along, room) + room, room));
      }
      break;
    }
    case config::Placement::insert:
      // Robot 0 alone at the start; the others enter later at the same place (the run).
      if (const network::Segment* lane = internalAt(c.insert_position)) {
        throw InputError(fmt::format("{}: circuit.insert_position: {} m lies on the junction lane '{}' [{}, {}) m; "
                                     "SUMO inserts vehicles on edges only",
                                     e.source.string(), c.insert_position, lane->id, lane->offset,
                                     lane->offset + lane->length));
      }
      return {c.insert_position};
    case config::Placement::list:
      positions = c.positions;
      for (std::size_t k = 0; k < n; ++k) {
        if (const network::Segment* lane = internalAt(positions[k])) {
          throw InputError(fmt::format("{}: circuit.positions: robot {} at {} m lies on the junction lane '{}' [{}, {}) "
                                       "m; SUMO inserts vehicles on edges only",
                                       e.source.string(), k, positions[k], lane->id, lane->offset,
                                       lane->offset + lane->length));
        }
      }
      break;
  }
  if (c.loop.internal_lanes && n > 1) {
    // The edges alone hold less than the loop, so robots that fit the loop may not fit them.
    std::vector<double> sorted = positions;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 0; k < n; ++k) {
      const double gap = std::fmod(sorted[(k + 1) % n] - sorted[k] + c.perimeter, c.perimeter) - e.robot.length;
      if (gap < e.control.min_safety_distance - 1e-9) {
        throw InputError(fmt::format("{}: circuit.robots: {} robots placed on the loop's edges (its junction lanes, "
                                     "where SUMO inserts no vehicle, left out: {} m of {} m) come within d_min = {} m "
                                     "of each other at {} m",
                                     e.source.string(), n, room, c.perimeter, e.control.min_safety_distance, sorted[k]));
      }
    }
  }
  return positions;
}

std::string vehicleId(std::size_t robot, std::size_t robots) {
  const auto width = fmt::formatted_size("{}", robots > 0 ? robots - 1 : 0);
  return fmt::format("r{:0{}}", robot, width);
}

namespace {

// The loop in driving order, as one route every robot shares (SUMO keeps one copy of a
// route's edge list however many vehicles use it).
std::string loop(const std::vector<std::string>& edges) {
  std::string route;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (k > 0) route += ' ';
    route += edges[k];
  }
  return route;
}

}  // namespace

fs::path writeScenarioFiles(const config::Experiment& e, const std::vector<double>& positions, const fs::path& directory) {
  const auto& c = e.circuit;

  std::error_code ec;
  fs::copy_file(c.net, directory / "circuit.net.xml", fs::copy_options::overwrite_existing, ec);
  if (ec) throw InputError(fmt::format("{}: circuit.net: cannot copy {}: {}", e.source.string(), c.net.string(), ec.message()));

  {
    auto out = fmt::output_file((directory / "circuit.rou.xml").string());
    // Free vType attributes (sumo.parameters) are checked against SUMO's schema, so that a
    // misspelt one is an error, not ignored; SUMO validates only a file that declares it, and
    // the check costs 50 M instructions, so only then.
    const bool free_attributes =
        !e.run.sumo_parameters.empty() || std::any_of(e.fleets.begin(), e.fleets.end(), [](const config::FleetSettings& f) {
          return !f.sumo_parameters.empty();
        });
    const char* schema = !free_attributes
                             ? ""
                             : " xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
                               "xsi:noNamespaceSchemaLocation=\"http://sumo.dlr.de/xsd/routes_file.xsd\"";
    out.print("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- Written by jamlab for experiment {} -->\n<routes{}>\n",
              e.name, schema);
    // One vType per [[fleet]] group, named after it, with the SUMO model that drives it at the start.
    std::vector<std::string_view> type(positions.size(), "robot");
    if (e.fleets.empty()) out.print("{}", scenario::robotVType(e));
    for (const config::FleetSettings& fleet : e.fleets) {
      const config::LawChoice* model = fleet.sumoModelAtStart();
      out.print("{}", scenario::robotVType(config::fleetExperiment(e, fleet), fleet.name, model ? *model : fleet.control));
      for (int i : fleet.members) type[static_cast<std::size_t>(i)] = fleet.name;
    }
    // Each robot enters the loop at its edge (departEdge, an index into the route). The route
    // repeats so that no robot reaches its end before the last one has done its laps: without
    // passing, odometers differ by less than one lap, and the start costs less than one more.
    out.print("    <route id=\"loop\" edges=\"{}\" repeat=\"{}\"/>\n", loop(c.edges), c.laps + 2);
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const network::Where where = c.loop.locate(positions[i]);
      const int edge = c.loop.segments[where.segment].edge;  // never internal (initialPositions)
      const double depart_pos = where.position;
      out.print(
          "    <vehicle id=\"{}\" type=\"{}\" route=\"loop\" depart=\"0\" departEdge=\"{}\" departLane=\"0\" "
          "departPos=\"{:.6f}\" departSpeed=\"0\"/>\n",
          vehicleId(i, static_cast<std::size_t>(c.robots)), type[i], edge, depart_pos);
    }
    out.print("</routes>\n");
  }

  // A net without internal lanes runs with no-internal-links: the loop is then exactly its
  // edges, and SUMO skips its per-step junction-blocking check, which would be wasted (6 % of
  // its step on the 20-robot circuit). A net with them (a plain netconvert ring) drives them,
  // and the loop position counts them.
  const fs::path sumocfg = directory / "circuit.sumocfg";
  scenario::writeSumoConfiguration(sumocfg, e, {"circuit.net.xml", "circuit.rou.xml", "", "", c.loop.internal_lanes});
  return sumocfg;
}

}  // namespace jamlab::circuit
