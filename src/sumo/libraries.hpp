#pragma once
// The two compilations of session.cpp, one per SUMO library; openSession picks one.

#include <memory>
#include <string>

#include "sumo/session.hpp"

namespace jamlab::sumo::in_process {
std::unique_ptr<Session> open(const SessionOptions& options);  // libsumo: SUMO inside jamlab
std::string version();
}  // namespace jamlab::sumo::in_process

namespace jamlab::sumo::over_traci {
std::unique_ptr<Session> open(const SessionOptions& options);  // libtraci: a sumo-gui jamlab starts
}  // namespace jamlab::sumo::over_traci
