#include "scenario/sumo_files.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>

namespace jamlab::scenario {

std::string robotVType(const config::Experiment& e) {
  const auto& p = e.control;
  return fmt::format(
      "    <vType id=\"robot\" length=\"{}\" width=\"0.4\" minGap=\"{}\" maxSpeed=\"{}\" accel=\"{}\" decel=\"{}\" "
      "emergencyDecel=\"{}\" tau=\"{}\" sigma=\"0\" speedFactor=\"1\" speedDev=\"0\"/>\n",
      e.robot.length, p.min_safety_distance, p.speed_limit,
      *std::max_element(p.acceleration.accelerations.begin(), p.acceleration.accelerations.end()), p.braking_rate,
      p.braking_rate, std::max(p.response_time, e.run.step_length));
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
  if (!files.stop_output.empty()) {
    out.print("    <output>\n        <stop-output value=\"{}\"/>\n    </output>\n", files.stop_output);
  }
  out.print(R"(    <time>
        <step-length value="{step}"/>
    </time>
    <processing>
        <collision.action value="warn"/>
        <collision.mingap-factor value="0"/>
        <collision.check-junctions value="false"/>
        <time-to-teleport value="-1"/>
    </processing>
    <random_number>
        <seed value="{seed}"/>
    </random_number>
</configuration>
)",
            fmt::arg("step", e.run.step_length), fmt::arg("seed", e.run.seed % 2147483648ULL));
}

}  // namespace jamlab::scenario
