#include "scenario/sumo_files.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>

#include "config/sumo_vocabulary.hpp"

namespace jamlab::scenario {

std::string robotVType(const config::Experiment& e) { return robotVType(e, "robot", e.run.control); }

std::string robotVType(const config::Experiment& e, std::string_view id, const config::LawChoice& driver) {
  const auto& p = e.control;
  const auto& run = e.run;
  // With a SUMO model the experiment's own model and its parameters; else SUMO's default
  // (Krauss, sigma 0), which drives only when nobody overrides the speed.
  std::string model;
  if (driver.drivenBySumo()) {
    model = fmt::format(" carFollowModel=\"{}\"", driver.sumo_model);
    for (const auto& [attribute, value] : run.sumo_parameters) model += fmt::format(" {}=\"{}\"", attribute, value);
  }
  return fmt::format(
      "    <vType id=\"{}\" length=\"{}\" width=\"0.4\" minGap=\"{}\" maxSpeed=\"{}\" accel=\"{}\" decel=\"{}\" "
      "emergencyDecel=\"{}\" tau=\"{}\" sigma=\"{}\" speedFactor=\"1\" speedDev=\"0\"{}/>\n",
      id, e.robot.length, p.min_safety_distance, p.speed_limit,
      *std::max_element(p.acceleration.accelerations.begin(), p.acceleration.accelerations.end()), p.braking_rate,
      p.braking_rate, std::max(p.response_time, e.run.step_length), driver.drivenBySumo() ? run.sumo_sigma : 0.0,
      model);
}

std::string robotVTypes(const config::Experiment& e, std::vector<std::string_view>& type_of) {
  type_of.assign(static_cast<std::size_t>(e.robots), "robot");
  if (e.fleets.empty()) return robotVType(e);
  std::string types;
  for (std::size_t k = 0; k < e.fleets.size(); ++k) {
    const config::FleetSettings& fleet = e.fleets[k];
    const config::LawChoice* model = fleet.sumoModelAtStart();
    types += robotVType(config::fleetExperiment(e, fleet), fleet.name, model ? *model : fleet.control);
    for (int i : e.fleet_members[k]) type_of[static_cast<std::size_t>(i)] = fleet.name;
  }
  return types;
}

void writeGuiSettings(const std::filesystem::path& path, const config::Experiment& e) {
  const double limit = e.control.speed_limit;  // m/s
  auto out = fmt::output_file(path.string());
  // vehicleMode 8 is sumo-gui's "by speed" colouring; the scheme below replaces its colours.
  out.print(
      "<viewsettings>\n"
      "    <scheme name=\"jamlab: by speed\">\n"
      "        <vehicles vehicleMode=\"8\" vehicleQuality=\"2\" minVehicleSize=\"1.00\" vehicleExaggeration=\"{:.2f}\">\n"
      "            <colorScheme name=\"by speed\" interpolated=\"1\">\n"
      "                <entry color=\"red\" threshold=\"0.00\"/>\n"
      "                <entry color=\"yellow\" threshold=\"{:.3f}\"/>\n"
      "                <entry color=\"green\" threshold=\"{:.3f}\"/>\n"
      "            </colorScheme>\n"
      "        </vehicles>\n"
      "    </scheme>\n"
      "</viewsettings>\n",
      std::max(1.0, 2.0 / e.robot.length), limit / 2.0, limit);
}

void writeSumoConfiguration(const std::filesystem::path& path, const config::Experiment& e, const SumoConfiguration& files) {
  auto out = fmt::output_file(path.string());
  out.print(R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by jamlab for experiment {name}. Opens in sumo-gui as it is; without jamlab the
     robots drive by SUMO's default model (Krauss) instead of the experiment's control. -->
<configuration>
    <input>
        <net-file value="{net}"/>
        <route-files value="{routes}"/>
)",
            fmt::arg("name", e.name), fmt::arg("net", files.net), fmt::arg("routes", files.routes));
  if (!files.additional.empty()) out.print("        <additional-files value=\"{}\"/>\n", files.additional);
  out.print("    </input>\n");
  if (!files.stop_output.empty() || e.output.fcd || !e.output.sumo.empty()) {
    out.print("    <output>\n");
    if (!files.stop_output.empty()) out.print("        <stop-output value=\"{}\"/>\n", files.stop_output);
    if (e.output.fcd) out.print("        <fcd-output value=\"fcd.xml\"/>\n");
    for (const std::string& name : e.output.sumo) {
      out.print("        <{} value=\"{}.xml\"/>\n", config::sumoOutputOption(name), name);
      // Robots circulate until the run ends and never arrive: without this, tripinfo were empty.
      if (name == "tripinfo") out.print("        <tripinfo-output.write-unfinished value=\"true\"/>\n");
    }
    out.print("    </output>\n");
  }
  out.print(R"(    <time>
        <step-length value="{step}"/>
    </time>
    <processing>
        <collision.action value="warn"/>
        <collision.mingap-factor value="0"/>
        <collision.check-junctions value="false"/>
        <time-to-teleport value="-1"/>
{internal_links}    </processing>
    <random_number>
        <seed value="{seed}"/>
    </random_number>
</configuration>
)",
            fmt::arg("step", e.run.step_length), fmt::arg("seed", e.run.seed % 2147483648ULL),
            fmt::arg("internal_links", files.internal_links ? "" : "        <no-internal-links value=\"true\"/>\n"));
}

}  // namespace jamlab::scenario
