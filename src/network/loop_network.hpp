#pragma once
// The loop of a SUMO network as the circuit drives it, read from the network file alone
// (no SUMO): its edges in driving order, each edge's length, and the junction-internal lanes
// between consecutive edges when the net has them. The loop position s runs from the start
// of the first edge over every segment, internal lanes included, so the perimeter is the
// sum of all their lengths.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace jamlab::network {

// What is wrong with a network file, in words that name the file or the edge.
class NetworkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The network mistake lies in the edge list rather than the file (a missing edge, edges that
// do not close a loop, a net whose loop is not unique).
class LoopError : public NetworkError {
 public:
  using NetworkError::NetworkError;
};

struct Segment {
  std::string id;         // SUMO's edge id (internal edges start with ':')
  double length = 0.0;    // m, of its first lane
  double offset = 0.0;    // m, loop position of its start
  bool internal = false;  // a junction-internal edge between two of the loop's edges
  int edge = -1;          // index into Loop::edges, or -1 for an internal segment
  double speed = 0.0;     // m/s, its first lane's speed limit (+inf where the net gives none)
  std::string lane;       // the id of that lane (the `via` lane for an internal segment)
};

struct Where {
  std::size_t segment = 0;  // index into Loop::segments
  double position = 0.0;    // m from the segment's start
};

struct Loop {
  std::vector<std::string> edges;  // the loop's normal edges, in driving order
  std::vector<Segment> segments;   // every edge and internal lane, in driving order
  double perimeter = 0.0;          // m, the sum of all segment lengths
  bool internal_lanes = false;     // the net links its edges through internal lanes

  // The segment holding loop position s [m, in [0, perimeter)].
  Where locate(double s) const;
};

// Reads `net` and follows `edges` (in driving order) round the loop. With `edges` empty, the
// loop is the net's normal edges, which must then form exactly one cycle; it starts at the
// first edge in the file.
Loop readLoop(const std::filesystem::path& net, const std::vector<std::string>& edges);

}  // namespace jamlab::network
