#include "sweep/results_csv.hpp"

#include <fmt/format.h>
#include <fmt/os.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <optional>
#include <vector>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "output/summary.hpp"

namespace jamlab::sweep {

namespace fs = std::filesystem;

void writeResults(const SweepPlan& plan, const std::map<std::size_t, std::string>& errors,
                  const std::map<std::size_t, std::string>& missing) {
  std::vector<std::string> columns;
  std::vector<nlohmann::ordered_json> results(plan.runs.size());
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    // Only runs the sweep would reuse: a stale one (sweep --collect after an edit) is missing.
    if (!runFinished(plan, k)) continue;
    const fs::path directory = plan.out / "runs" / plan.runs[k].name;
    const std::optional<output::RunSummary> summary = output::readSummary(directory);
    if (!summary) throw SimulationError(fmt::format("{}: not a summary jamlab wrote", output::summaryPath(directory).string()));
    results[k] = summary->results;
    // The circuit's jam metrics as columns of their own, "jam_metrics.<name>"; wall time last.
    if (results[k].contains("jam_metrics")) {
      const nlohmann::ordered_json jam_metrics = results[k]["jam_metrics"];
      for (const auto& [key, value] : jam_metrics.items()) {
        if (value.is_primitive()) results[k]["jam_metrics." + key] = value;
      }
    }
    for (const auto& [key, value] : results[k].items()) {
      if (value.is_primitive() && key != "status" && key != "error" && key != "wall_time" &&
          std::find(columns.begin(), columns.end(), key) == columns.end()) {
        columns.push_back(key);
      }
    }
  }
  columns.push_back("wall_time");
  const fs::path final_path = plan.out / "results.csv";
  fs::path partial = final_path;
  partial += ".partial";
  {
    auto out = fmt::output_file(partial.string());
    std::string header;
    for (const auto& axis : plan.axes) header += csvCell(axis) + ",";
    header += "status";
    for (const auto& c : columns) {
      header += ',';
      header += c;
    }
    out.print("{},error,run\n", header);
    for (std::size_t k = 0; k < plan.runs.size(); ++k) {
      std::string row;
      for (const auto& v : plan.runs[k].values) row += csvCell(v) + ",";
      if (results[k].is_null()) {
        const auto error = errors.find(k);
        row += error != errors.end() ? "failed" : "missing";
        for (std::size_t c = 0; c < columns.size(); ++c) row += ",";
        row += ',';
        const auto why_missing = missing.find(k);
        row += csvCell(error != errors.end() ? error->second : why_missing != missing.end() ? why_missing->second : "");
      } else {
        row += results[k].value("status", "completed");
        for (const auto& c : columns) {
          row += ',';
          if (results[k].contains(c) && !results[k][c].is_null()) row += results[k][c].dump();  // null: no value
        }
        row += ',';
        row += csvCell(results[k].value("error", ""));  // a failed run's summary says why
      }
      out.print("{},{}\n", row, csvCell("runs/" + plan.runs[k].name));
    }
  }
  fs::rename(partial, final_path);
}

}  // namespace jamlab::sweep
