// The resolve stage: what the user wrote (ExperimentSpec) becomes the experiment as it runs,
// with what the loader derives from it beside it, never written back: the robot count, the
// fleets' members (fleets.cpp), the circuit's loop (its edges in driving order, lengths and
// junction lanes, read from the net: the one net file the loader opens); the laws as the run
// takes them (the [law] table that applies, a user law's digest); and what the laws read.

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "config/file_digest.hpp"
#include "config/key_table.hpp"
#include "config/law_contexts.hpp"
#include "config/loading.hpp"
#include "network/loop_network.hpp"

namespace jamlab::config {
namespace {

// The control as the run takes it: the [law] table that applies (leavesOutLawTable's rule),
// a user law's digest.
ResolvedLaw resolveLaw(const LawChoice& control, LawOverrides overrides) {
  ResolvedLaw law;
  static_cast<LawChoice&>(law) = control;
  if (leavesOutLawTable(control, overrides)) {
    for (const auto& [parameter, value] : control.parameters) law.left_out.push_back(parameter);
    law.parameters.clear();
  }
  if (law.userLaw()) law.sha256 = sha256OfFile(law.userLawFile());
  return law;
}

}  // namespace

Experiment resolve(ExperimentSpec spec, const Origins& origins) {
  Experiment e;
  static_cast<ExperimentSpec&>(e) = std::move(spec);
  // With [[fleet]] groups their counts decide (assignFleetMembers).
  e.robots = e.run.scenario == ScenarioKind::plant ? e.plant.robots : e.circuit.robots;
  validate(e, origins);
  e.law = resolveLaw(e.run.control, lawOverrides(origins, ""));
  for (const FleetSettings& fleet : e.fleets) {
    e.fleet_laws.push_back(resolveLaw(fleet.control, lawOverrides(origins, fleetKeyPrefix(fleet.name))));
  }
  return e;
}

// Reads the loop from the net (its edges in driving order, each edge's length, the
// junction-internal lanes between them) and derives the perimeter from it, so that any
// closed loop a user has runs as it is: no such file, not a SUMO network, an edge missing,
// consecutive edges not linked, or (edges not given) a net that is not one loop are errors.
// Without circuit.edges the loop is top, right, bottom, left where the net has that loop
// (the circuit's nets: the loop position keeps its origin), else the net's one loop of edges.
void resolveLoop(Experiment& e, const KeyFailure& fail) {
  const auto& c = e.circuit;
  try {
    if (fail.wasSet("circuit.edges")) {
      e.loop = network::readLoop(c.net, c.edges);
    } else {
      try {
        e.loop = network::readLoop(c.net, c.edges);
      } catch (const network::LoopError&) {
        e.loop = network::readLoop(c.net, {});
      }
    }
  } catch (const network::LoopError& error) {
    fail("circuit.edges", error.what());
  } catch (const network::NetworkError& error) {
    fail("circuit.net", error.what());
  }
  const network::Loop& loop = e.loop;
  // netconvert writes lengths to 0.01 m, so their sum is exact to far below a millimetre.
  if (c.perimeter && std::abs(*c.perimeter - loop.perimeter) > 1e-6) {
    fail("circuit.perimeter",
         fmt::format("is {} m, but the loop of {} is {} m long ({} edges{})", *c.perimeter, c.net.string(),
                     loop.perimeter, loop.edges.size(),
                     loop.internal_lanes ? fmt::format(" and {} junction lanes", loop.segments.size() - loop.edges.size())
                                         : ""));
  }
  // One speed rule for jamlab's laws and SUMO's models, on every lane of the loop (junction-
  // internal ones included): robot.speed_limit, which SUMO's models would not reach on a
  // slower lane while jamlab's laws ignore lanes. netconvert's default turning speed makes
  // junction lanes slow (3.9-4.2 m/s on a ring of 60-100 m edges).
  auto refuseSlowLanes = [&](double limit, const std::string& key) {
    const std::initializer_list<std::string_view> deciding = {"robot.speed_limit"};
    for (const network::Segment& segment : loop.segments) {
      if (segment.speed >= limit) continue;
      if (!segment.internal) {
        fail("circuit.net", fmt::format("edge '{}' of {} allows {} m/s, less than {} = {} m/s: SUMO's models would "
                                        "keep to the lane and jamlab's laws would not; give the lanes at least {} "
                                        "(scripts/make-ring --speed)",
                                        segment.id, c.net.string(), segment.speed, key, limit, key),
             deciding);
      }
      fail("circuit.net", fmt::format("junction lane '{}' of {} allows {} m/s, less than {} = {} m/s: SUMO's models "
                                      "would keep to the lane and jamlab's laws would not; build the net with "
                                      "netconvert --junctions.limit-turn-speed -1 (or give its lanes at least {})",
                                      segment.lane, c.net.string(), segment.speed, key, limit, key),
           deciding);
    }
  };
  refuseSlowLanes(e.control.speed_limit, "robot.speed_limit");
  for (std::size_t k = 0; k < e.fleets.size(); ++k) {
    refuseSlowLanes(e.fleets[k].parameters.speed_limit, fmt::format("fleet[{}].robot.speed_limit", k));
  }
}

namespace {

// What a law of vehicles with these car parameters and this length reads.
LawContext lawContextOf(const ExperimentSpec& e, const control::ControlParameters& parameters, double robot_length) {
  return LawContext{parameters, robot_length, e.run.step_length, e.run.seed, e.source};
}

}  // namespace

LawContext lawContext(const ExperimentSpec& experiment) {
  return lawContextOf(experiment, experiment.control, experiment.robot.length);
}

LawContext lawContext(const ExperimentSpec& experiment, const FleetSettings& fleet) {
  return lawContextOf(experiment, fleet.parameters, fleet.robot.length);
}

}  // namespace jamlab::config
