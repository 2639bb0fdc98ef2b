#pragma once
// results.csv (docs/file-formats.md): a sweep's runs, one row each in the cross product's
// order, their axis values, status and results. Its one writer.

#include <cstddef>
#include <map>
#include <string>

#include "sweep/sweep.hpp"

namespace jamlab::sweep {

// Collects the finished runs' summaries into results.csv, written whole and renamed into
// place. Its last column names each run's directory (relative to the sweep's), so that
// nothing reading it has to know how run names are made. A run without a summary is
// "failed" with its `errors` entry, else "missing" with its `missing` entry (why) if any.
void writeResults(const SweepPlan& plan, const std::map<std::size_t, std::string>& errors,
                  const std::map<std::size_t, std::string>& missing = {});

}  // namespace jamlab::sweep
