#include "config/sumo_vocabulary.hpp"

#include <map>

namespace jamlab::config {
namespace {

// SUMO's standard outputs an experiment may switch on (output.sumo), by the name of their
// option without "-output". fcd has output.fcd; the plant writes stop-output itself.
struct SumoOutput {
  std::string_view name;
  const char* option;
};
constexpr SumoOutput kSumoOutputs[] = {
    {"summary", "summary-output"},     {"tripinfo", "tripinfo-output"},   {"vehroute", "vehroute-output"},
    {"emission", "emission-output"},   {"netstate", "netstate-dump"},     {"full", "full-output"},
    {"queue", "queue-output"},         {"amitran", "amitran-output"},     {"lanechange", "lanechange-output"},
    {"collision", "collision-output"}, {"statistic", "statistic-output"}, {"link", "link-output"},
    {"edgedata", "edgedata-output"},   {"lanedata", "lanedata-output"},   {"battery", "battery-output"},
};

}  // namespace

const char* sumoOutputOption(std::string_view name) {
  for (const SumoOutput& output : kSumoOutputs) {
    if (output.name == name) return output.option;
  }
  return nullptr;
}

std::vector<std::string_view> sumoOutputNames() {
  std::vector<std::string_view> names;
  for (const SumoOutput& output : kSumoOutputs) names.push_back(output.name);
  return names;
}

std::optional<std::string_view> vTypeAttributeSetByJamlab(std::string_view attribute) {
  // Every attribute scenario::robotVType writes, with the key that sets it.
  static const std::map<std::string_view, std::string_view> kSetByJamlab = {
      {"id", "it is always 'robot'"},
      {"length", "set robot.length"},
      {"width", "jamlab draws robots 0.4 m wide"},
      {"minGap", "set robot.min_safety_distance"},
      {"maxSpeed", "set robot.speed_limit"},
      {"accel", "set robot.accelerations"},
      {"decel", "set robot.braking_rate"},
      {"emergencyDecel", "it is robot.braking_rate"},
      {"tau", "set robot.response_time"},
      {"sigma", "set sumo.sigma"},
      {"speedFactor", "robots drive at robot.speed_limit exactly"},
      {"speedDev", "robots drive at robot.speed_limit exactly"},
      {"carFollowModel", "set control = \"sumo:<model>\""},
  };
  const auto taken = kSetByJamlab.find(attribute);
  if (taken == kSetByJamlab.end()) return std::nullopt;
  return taken->second;
}

std::optional<std::string> handOverProblem(std::string_view model) {
  if (model != "EIDM") return std::nullopt;
  return "SUMO's EIDM cannot hand its vehicles to a law: SUMO 1.15 aborts (an assertion in "
         "MSCFModel::applyStartupDelay) once a law has set the speed of a vehicle it drove; drive the "
         "group by another model until human_until (sumo:IDM)";
}

}  // namespace jamlab::config
