#pragma once
// `jamlab analyze TRAJECTORY`: prints what output::analyzeFile finds (output/file_analysis.hpp).

#include "output/file_analysis.hpp"

namespace jamlab::app {

// Prints the metrics, as text or as JSON; 0. Throws as output::analyzeFile.
int analyzeTrajectory(const output::AnalyzeRequest& request, bool as_json);

}  // namespace jamlab::app
