#include "plant/layout.hpp"

#include <algorithm>
#include <stdexcept>

#include "plant/geometry.hpp"

namespace jamlab::plant {
namespace {

// Per side: its main edge, the intermediate lane out to its passing stretch, the passing
// stretch itself, the intermediate lane back in at its far end, and the corner edges that
// continue the passing lane to the next side's stretch.
struct Side {
  std::string_view main;
  std::string_view out;
  std::string_view passing;
  std::string_view in;
  std::vector<std::string_view> corner_to_next;
};

const std::array<Side, kSides>& sides() {
  static const std::array<Side, kSides> table = {{
      {"right", "link_ne_out", "pass_right", "link_e_in", {"pass_right_corner", "pass_bottom_corner"}},
      {"bottom", "link_s1_out", "pass_bottom", "link_s2_in", {"pass_left_corner_a", "pass_left_corner_b"}},
      {"left", "link_w_out", "pass_left", "link_nw_in", {}},
  }};
  return table;
}

}  // namespace

std::string_view laneKindName(LaneKind kind) {
  switch (kind) {
    case LaneKind::main: return "main";
    case LaneKind::passing: return "passing";
    case LaneKind::intermediate: return "intermediate";
  }
  return "?";
}

int sideOfStation(int station) {
  if (station < 1 || station > kStations) throw std::out_of_range("no such station");
  return (station - 1) / kStationsPerSide;
}

const std::vector<EdgeInfo>& plantEdges() {
  // Loop positions of the main lane's corners [m], clockwise from the north-west one at 0.
  constexpr double ne = kSideLength, se = 2.0 * kSideLength, sw = 3.0 * kSideLength, nw = kMainLoopLength;
  static const std::vector<EdgeInfo> edges = {
      {"top", LaneKind::main, 0.0, ne},
      {"right", LaneKind::main, ne, se},
      {"bottom", LaneKind::main, se, sw},
      {"left", LaneKind::main, sw, nw},
      {"pass_right", LaneKind::passing, ne, se},
      {"pass_right_corner", LaneKind::passing, se, se},
      {"pass_bottom_corner", LaneKind::passing, se, se},
      {"pass_bottom", LaneKind::passing, se, sw},
      {"pass_left_corner_a", LaneKind::passing, sw, sw},
      {"pass_left_corner_b", LaneKind::passing, sw, sw},
      {"pass_left", LaneKind::passing, sw, nw},
      {"link_ne_out", LaneKind::intermediate, ne, ne},
      {"link_ne_in", LaneKind::intermediate, ne, ne},
      {"link_e_out", LaneKind::intermediate, se, se},
      {"link_e_in", LaneKind::intermediate, se, se},
      {"link_s1_out", LaneKind::intermediate, se, se},
      {"link_s1_in", LaneKind::intermediate, se, se},
      {"link_s2_out", LaneKind::intermediate, sw, sw},
      {"link_s2_in", LaneKind::intermediate, sw, sw},
      {"link_w_out", LaneKind::intermediate, sw, sw},
      {"link_w_in", LaneKind::intermediate, sw, sw},
      {"link_nw_out", LaneKind::intermediate, 0.0, 0.0},
      {"link_nw_in", LaneKind::intermediate, 0.0, 0.0},
  };
  return edges;
}

const EdgeInfo* findEdge(std::string_view id) {
  for (const EdgeInfo& e : plantEdges()) {
    if (e.id == id) return &e;
  }
  return nullptr;
}

std::vector<std::string> taskRoute(const std::vector<int>& stations, bool use_passing_lanes) {
  std::array<bool, kSides> visits{};
  for (int station : stations) visits[static_cast<std::size_t>(sideOfStation(station))] = true;

  std::vector<std::string> route{"top"};
  bool on_passing = false;
  for (std::size_t k = 0; k < kSides; ++k) {
    const Side& side = sides()[k];
    if (visits[k] || !use_passing_lanes) {
      if (on_passing) route.emplace_back(sides()[k - 1].in);  // back in at the previous side's far end
      route.emplace_back(side.main);
      on_passing = false;
    } else {
      if (on_passing) {
        for (auto corner : sides()[k - 1].corner_to_next) route.emplace_back(corner);
      } else {
        route.emplace_back(side.out);
      }
      route.emplace_back(side.passing);
      on_passing = true;
    }
  }
  if (on_passing) route.emplace_back(sides().back().in);
  route.emplace_back("top");
  return route;
}

}  // namespace jamlab::plant
