#include "network/loop_network.hpp"

#include <fmt/format.h>
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>

namespace jamlab::network {
namespace {

namespace fs = std::filesystem;

struct Lane {
  std::string edge;
  double length = 0.0;  // m
  double speed = std::numeric_limits<double>::infinity();  // m/s, its limit (none written: none)
};

struct EdgeEntry {
  std::string id;
  bool normal = true;       // not internal, crossing, walking area or connector
  std::string first_lane;   // id of its lane of index 0
};

struct Connection {
  std::string from;
  std::string to;
  std::string from_lane;
  std::string via;  // internal lane id; empty when none
};

struct Network {
  std::vector<EdgeEntry> edges;  // in file order
  std::map<std::string, std::size_t, std::less<>> edge_index;
  std::map<std::string, Lane, std::less<>> lanes;
  std::vector<Connection> connections;
};

std::string attribute(xmlNode* node, const char* name) {
  xmlChar* value = xmlGetProp(node, reinterpret_cast<const xmlChar*>(name));
  if (!value) return {};
  std::string text(reinterpret_cast<const char*>(value));
  xmlFree(value);
  return text;
}

bool named(xmlNode* node, const char* name) {
  return node->type == XML_ELEMENT_NODE && xmlStrcmp(node->name, reinterpret_cast<const xmlChar*>(name)) == 0;
}

Network parse(const fs::path& net) {
  std::error_code ec;
  if (fs::is_directory(net, ec)) throw NetworkError(fmt::format("{} is a directory, not a network file", net.string()));
  if (!fs::is_regular_file(net, ec)) throw NetworkError(fmt::format("no network file {}", net.string()));
  const std::unique_ptr<xmlDoc, decltype(&xmlFreeDoc)> document(
      xmlReadFile(net.c_str(), nullptr, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_HUGE),
      &xmlFreeDoc);
  if (!document) {
    const xmlError* error = xmlGetLastError();
    std::string reason = error && error->message ? error->message : "unreadable";
    while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
    throw NetworkError(fmt::format("{} is not a SUMO network (not XML: {})", net.string(), reason));
  }
  xmlNode* root = xmlDocGetRootElement(document.get());
  if (!root || !named(root, "net")) {
    throw NetworkError(fmt::format("{} is not a SUMO network (no <net> element)", net.string()));
  }
  Network network;
  for (xmlNode* node = root->children; node; node = node->next) {
    if (named(node, "edge")) {
      EdgeEntry edge{attribute(node, "id"), true, {}};
      const std::string function = attribute(node, "function");
      edge.normal = function.empty() || function == "normal";
      for (xmlNode* lane = node->children; lane; lane = lane->next) {
        if (!named(lane, "lane")) continue;
        const std::string lane_id = attribute(lane, "id");
        const std::string length_text = attribute(lane, "length");
        char* end = nullptr;
        const double length = std::strtod(length_text.c_str(), &end);
        if (length_text.empty() || *end != '\0' || !std::isfinite(length) || length <= 0.0) {
          throw NetworkError(fmt::format("{}: lane '{}' has no positive length (length=\"{}\")", net.string(), lane_id,
                                         length_text));
        }
        const std::string speed_text = attribute(lane, "speed");
        const double speed = speed_text.empty() ? std::numeric_limits<double>::infinity()
                                                : std::strtod(speed_text.c_str(), &end);
        if (!speed_text.empty() && (*end != '\0' || !(speed > 0.0))) {
          throw NetworkError(fmt::format("{}: lane '{}' has no positive speed limit (speed=\"{}\")", net.string(), lane_id,
                                         speed_text));
        }
        network.lanes[lane_id] = {edge.id, length, speed};
        if (attribute(lane, "index") == "0") edge.first_lane = lane_id;
      }
      network.edge_index.emplace(edge.id, network.edges.size());
      network.edges.push_back(std::move(edge));
    } else if (named(node, "connection")) {
      network.connections.push_back(
          {attribute(node, "from"), attribute(node, "to"), attribute(node, "fromLane"), attribute(node, "via")});
    }
  }
  return network;
}

const EdgeEntry* findEdge(const Network& network, std::string_view id) {
  const auto at = network.edge_index.find(id);
  return at == network.edge_index.end() ? nullptr : &network.edges[at->second];
}

// The link from `from` (its lane `from_lane`) to `to`, lane 0 preferred: the robots drive
// lane 0 of a one-lane loop.
const Connection* findConnection(const Network& network, const std::string& from, const std::string& to,
                                 const std::string& from_lane) {
  const Connection* any = nullptr;
  for (const Connection& c : network.connections) {
    if (c.from != from || c.to != to) continue;
    if (c.from_lane == from_lane) return &c;
    if (!any) any = &c;
  }
  return any;
}

// The net's normal edges as one cycle, from its first edge in the file.
std::vector<std::string> onlyLoop(const Network& network, const fs::path& net) {
  std::map<std::string, std::set<std::string>, std::less<>> successors;
  std::vector<std::string> normal;
  for (const EdgeEntry& edge : network.edges) {
    if (edge.normal) normal.push_back(edge.id);
  }
  if (normal.empty()) throw LoopError(fmt::format("{} has no edges", net.string()));
  for (const Connection& c : network.connections) {
    const EdgeEntry* from = findEdge(network, c.from);
    const EdgeEntry* to = findEdge(network, c.to);
    if (from && to && from->normal && to->normal) successors[c.from].insert(c.to);
  }
  std::vector<std::string> loop{normal.front()};
  for (;;) {
    const auto& next = successors[loop.back()];
    if (next.size() != 1) {
      throw LoopError(fmt::format("{} is not one loop (edge '{}' leads on to {} edges); list the loop's edges in "
                                  "driving order",
                                  net.string(), loop.back(), next.size()));
    }
    if (*next.begin() == loop.front()) break;
    if (std::find(loop.begin(), loop.end(), *next.begin()) != loop.end() || loop.size() > normal.size()) {
      throw LoopError(fmt::format("{} is not one loop (edge '{}' does not lead back to '{}'); list the loop's edges "
                                  "in driving order",
                                  net.string(), loop.back(), loop.front()));
    }
    loop.push_back(*next.begin());
  }
  if (loop.size() != normal.size()) {
    throw LoopError(fmt::format("{} is not one loop ({} of its {} edges lie on the loop from '{}'); list the loop's "
                                "edges in driving order",
                                net.string(), loop.size(), normal.size(), loop.front()));
  }
  return loop;
}

}  // namespace

Where Loop::locate(double s) const {
  const auto after = std::upper_bound(segments.begin(), segments.end(), s,
                                      [](double x, const Segment& segment) { return x < segment.offset; });
  const auto index = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, after - segments.begin() - 1));
  return {index, s - segments[index].offset};
}

Loop readLoop(const fs::path& net, const std::vector<std::string>& edges) {
  const Network network = parse(net);
  Loop loop;
  loop.edges = edges.empty() ? onlyLoop(network, net) : edges;
  for (const std::string& id : loop.edges) {
    const EdgeEntry* edge = findEdge(network, id);
    if (!edge || !edge->normal) throw LoopError(fmt::format("no edge '{}' in {}", id, net.string()));
    if (edge->first_lane.empty()) throw NetworkError(fmt::format("{}: edge '{}' has no lane 0", net.string(), id));
  }
  double around = 0.0;
  auto append = [&](const std::string& id, const std::string& lane_id, const Lane& lane, bool internal, int edge) {
    loop.segments.push_back({id, lane.length, around, internal, edge, lane.speed, lane_id});
    around += lane.length;
  };
  for (std::size_t k = 0; k < loop.edges.size(); ++k) {
    const std::string& id = loop.edges[k];
    const std::string& next = loop.edges[(k + 1) % loop.edges.size()];
    const std::string& first_lane = findEdge(network, id)->first_lane;
    append(id, first_lane, network.lanes.at(first_lane), false, static_cast<int>(k));
    // From the edge's lane over any internal lanes (several with internal junctions) to the next edge.
    const Connection* link = findConnection(network, id, next, "0");
    if (!link) {
      throw LoopError(fmt::format("edge '{}' does not lead on to '{}' in {}, so the edges do not close a loop", id,
                                  next, net.string()));
    }
    for (std::size_t hops = 0; !link->via.empty(); ++hops) {
      const auto via = network.lanes.find(link->via);
      if (via == network.lanes.end() || hops > network.lanes.size()) {
        throw NetworkError(fmt::format("{}: the link from '{}' to '{}' runs via '{}', which is no lane of it",
                                       net.string(), id, next, link->via));
      }
      append(via->second.edge, via->first, via->second, true, -1);
      loop.internal_lanes = true;
      const std::string lane_index = link->via.substr(link->via.rfind('_') + 1);
      link = findConnection(network, via->second.edge, next, lane_index);
      if (!link) {
        throw NetworkError(fmt::format("{}: the internal lane '{}' between '{}' and '{}' leads nowhere", net.string(),
                                       via->first, id, next));
      }
    }
  }
  loop.perimeter = around;
  return loop;
}

}  // namespace jamlab::network
