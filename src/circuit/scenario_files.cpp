#include "circuit/scenario_files.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>

#include "common/errors.hpp"
#include "scenario/sumo_files.hpp"

namespace jamlab::circuit {
namespace fs = std::filesystem;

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
    std::vector<std::string_view> type;
    out.print("{}", scenario::robotVTypes(e, type));
    // Each robot enters the loop at its edge (departEdge, an index into the route). The route
    // repeats so that no robot reaches its end before the last one has done its laps: without
    // passing, odometers differ by less than one lap, and the start costs less than one more.
    out.print("    <route id=\"loop\" edges=\"{}\" repeat=\"{}\"/>\n", loop(e.loop.edges), c.laps + 2);
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const network::Where where = e.loop.locate(positions[i]);
      const int edge = e.loop.segments[where.segment].edge;  // never internal (initialPositions)
      const double depart_pos = where.position;
      out.print(
          "    <vehicle id=\"{}\" type=\"{}\" route=\"loop\" depart=\"0\" departEdge=\"{}\" departLane=\"0\" "
          "departPos=\"{:.6f}\" departSpeed=\"0\"/>\n",
          vehicleId(i, static_cast<std::size_t>(e.robots)), type[i], edge, depart_pos);
    }
    out.print("</routes>\n");
  }

  // A net without internal lanes runs with no-internal-links: the loop is then exactly its
  // edges, and SUMO skips its per-step junction-blocking check, which would be wasted (6 % of
  // its step on the 20-robot circuit). A net with them (a plain netconvert ring) drives them,
  // and the loop position counts them.
  const fs::path sumocfg = directory / "circuit.sumocfg";
  scenario::writeSumoConfiguration(sumocfg, e, {"circuit.net.xml", "circuit.rou.xml", "", "", e.loop.internal_lanes});
  return sumocfg;
}

}  // namespace jamlab::circuit
