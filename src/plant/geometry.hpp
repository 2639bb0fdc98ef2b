#pragma once
// The plant's lengths (IV-A, docs/plant.md), in one place: the main lane runs clockwise
// over four sides of kSideLength from the north-west corner, top first.

#include <iterator>

namespace jamlab::plant {

inline constexpr double kSideLength = 30.0;  // m
inline constexpr const char* kMainLoopEdges[] = {"top", "right", "bottom", "left"};
inline constexpr double kMainLoopLength = kSideLength * static_cast<double>(std::size(kMainLoopEdges));  // m

}  // namespace jamlab::plant
