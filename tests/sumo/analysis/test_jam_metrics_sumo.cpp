// The jam metrics of a real SUMO run against an independent measurement of the same
// trajectory.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "support/csv.hpp"
#include "support/jamlab_binary.hpp"
#include "support/summary.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

// The front speed analyze reports, against an independent measurement on the same
// trajectory: the shift that best maps the speed profile along the loop at t onto the one at
// t + 20 s (cross-correlation over all t, no clusters and no thresholds), over 20 s.
double waveSpeedByCorrelation(const std::filesystem::path& csv, double perimeter) {
  std::map<double, std::vector<std::pair<double, double>>> steps;  // time → (s, speed) per car
  const CsvTable trajectory(csv);
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    steps[trajectory.number(k, "time")].emplace_back(trajectory.number(k, "s"), trajectory.number(k, "speed"));
  }
  // Each step's speed profile on 1 m bins, linear between consecutive cars, mean removed.
  const int bins = static_cast<int>(perimeter);
  std::vector<std::vector<double>> profiles;
  for (auto& [time, cars] : steps) {
    std::sort(cars.begin(), cars.end());
    std::vector<double> profile(bins);
    double mean = 0.0;
    for (int b = 0; b < bins; ++b) {
      const double s = b + 0.5;
      auto ahead = std::lower_bound(cars.begin(), cars.end(), std::make_pair(s, -1.0));
      const auto& next = ahead == cars.end() ? cars.front() : *ahead;
      const auto& last = ahead == cars.begin() ? cars.back() : *(ahead - 1);
      const double span = std::fmod(next.first - last.first + perimeter, perimeter);
      const double along = std::fmod(s - last.first + perimeter, perimeter);
      profile[b] = span > 0.0 ? last.second + (next.second - last.second) * along / span : last.second;
      mean += profile[b] / bins;
    }
    for (double& v : profile) v -= mean;
    profiles.push_back(profile);
  }
  const int lag = 20;  // steps of 1 s
  std::vector<double> score(bins, 0.0);
  for (std::size_t k = 0; k + lag < profiles.size(); ++k) {
    for (int shift = 0; shift < bins; ++shift) {
      for (int b = 0; b < bins; ++b) score[shift] += profiles[k][b] * profiles[k + lag][(b + shift) % bins];
    }
  }
  const int best = static_cast<int>(std::max_element(score.begin(), score.end()) - score.begin());
  // The peak to a fraction of a bin: a parabola through it and its neighbours.
  const double left = score[(best + bins - 1) % bins], mid = score[best], right = score[(best + 1) % bins];
  const double offset = 0.5 * (left - right) / (left - 2.0 * mid + right);
  double shift = best + offset;
  if (shift > bins / 2.0) shift -= bins;
  return shift / lag;
}

// 25 cars on a 245 m ring under SUMO's Krauss with sigma 0.5: the jam's front speed agrees
// with the correlation's within 3 %, and its fragments count as one jam at a time.
TEST(JamMetricsOnSumo, KraussRingFrontSpeedAgreesWithTheSpeedProfilesShift) {
  ScratchDirectory dir;
  const std::string make_ring = std::string(JAMLAB_SOURCE_DIR) + "/scripts/make-ring --perimeter 245 --edges 5 --out " +
                                dir.path().string() + " > /dev/null";
  ASSERT_EQ(std::system(make_ring.c_str()), 0);
  const std::string preset = std::string(JAMLAB_SOURCE_DIR) + "/experiments/sugiyama-ring.toml";
  for (const char* seed : {"1", "2"}) {
    const auto out = dir / (std::string("run") + seed);
    const auto run = runJamlab(dir, "run " + preset + " --set circuit.net=" + (dir / "ring.net.xml").string() +
                                        " --set circuit.perimeter=245.0 --set 'circuit.edges=[\"e0\",\"e1\",\"e2\",\"e3\",\"e4\"]'"
                                        " --set circuit.robots=25 --set duration=1000 --set seed=" + seed +
                                        " --out " + out.string());
    ASSERT_EQ(run.status, 0) << run.stderr_text;
    const auto jam = readRunSummary(out)["results"]["jam_metrics"];
    ASSERT_TRUE(jam["jam_present"].get<bool>()) << seed;
    const double independent = waveSpeedByCorrelation(out / "trajectories.csv", 245.0);
    EXPECT_LT(independent, -3.0) << seed;
    EXPECT_NEAR(jam["jam_front_speed"].get<double>(), independent, 0.03 * std::abs(independent)) << seed << ": " << jam.dump();
    // The ring's one big jam is one record to the end of the run, with no record of a
    // comparable size beside it (smaller clusters of slow cars elsewhere are jams of their own).
    const auto& jams = jam["jams"];
    const auto main = std::max_element(jams.begin(), jams.end(), [](const auto& a, const auto& b) {
      return a["end"].template get<double>() - a["start"].template get<double>() <
             b["end"].template get<double>() - b["start"].template get<double>();
    });
    EXPECT_EQ((*main)["end"], 1000.0) << seed << ": " << jams.dump();
    EXPECT_LT((*main)["start"].get<double>(), 300.0) << seed << ": " << jams.dump();
    for (const auto& other : jams) {
      if (other == *main || other["end"].get<double>() < (*main)["start"].get<double>()) continue;
      EXPECT_LT(2 * other["max_size"].get<int>(), (*main)["max_size"].get<int>()) << seed << ": " << jams.dump();
    }
  }
}

}  // namespace
}  // namespace jamlab
