#include "config/experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>
#include <string_view>
#include <system_error>

#include <toml++/toml.h>

#include "common/errors.hpp"

#ifndef JAMLAB_DATA_DIR
#error "JAMLAB_DATA_DIR must name the directory holding net/"
#endif

namespace jamlab::config {
namespace {

namespace fs = std::filesystem;

// Where a value came from: the experiment file or an override of it.
struct Origin {
  std::string where;  // printed first in every error
  fs::path base;      // relative paths resolve against this directory
};

class Value;
void requirePositive(const Value& v, double x);
void requireNonNegative(const Value& v, double x);

// One value being read, with everything an error message needs.
class Value {
 public:
  Value(const toml::node& node, const Origin& origin, std::string_view key) : node_(node), origin_(origin), key_(key) {}

  [[noreturn]] void fail(std::string_view problem) const {
    throw InputError(fmt::format("{}: {}: {}", origin_.where, key_, problem));
  }

  double real() const {
    std::optional<double> value;
    if (const auto* f = node_.as_floating_point()) value = f->get();
    if (const auto* i = node_.as_integer()) value = static_cast<double>(i->get());
    if (!value) fail(fmt::format("expected a number, got {}", typeName()));
    if (std::isnan(*value)) fail("expected a number, got nan");
    return *value;
  }

  std::int64_t integer() const {
    const auto* i = node_.as_integer();
    if (!i) fail(fmt::format("expected an integer, got {}", typeName()));
    return i->get();
  }

  bool boolean() const {
    const auto* b = node_.as_boolean();
    if (!b) fail(fmt::format("expected true or false, got {}", typeName()));
    return b->get();
  }

  std::string text() const {
    const auto* s = node_.as_string();
    if (!s) fail(fmt::format("expected a string, got {}", typeName()));
    return s->get();
  }

  fs::path path() const {
    const fs::path given = text();
    return fs::absolute(origin_.base / given).lexically_normal();
  }

  // check, if given, runs on each element so an error names it (key[k]).
  std::vector<double> reals(void (*check)(const Value&, double) = nullptr) const {
    std::vector<double> values;
    forEachElement([&](const Value& element) {
      values.push_back(element.real());
      if (check) check(element, values.back());
    });
    return values;
  }

  std::vector<std::string> texts() const {
    std::vector<std::string> values;
    forEachElement([&](const Value& element) { values.push_back(element.text()); });
    return values;
  }

 private:
  void forEachElement(const std::function<void(const Value&)>& visit) const {
    const auto* array = node_.as_array();
    if (!array) fail(fmt::format("expected an array, got {}", typeName()));
    for (std::size_t k = 0; k < array->size(); ++k) {
      const std::string element_key = fmt::format("{}[{}]", key_, k);
      visit(Value((*array)[k], origin_, element_key));
    }
  }

  std::string_view typeName() const {
    switch (node_.type()) {
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      default: return "a date or time";
    }
  }

  const toml::node& node_;
  const Origin& origin_;
  std::string_view key_;
};

// --- checks on one value --------------------------------------------------------------

void requireFinite(const Value& v, double x) {
  if (!std::isfinite(x)) v.fail(fmt::format("must be finite, got {}", x));
}
void requirePositive(const Value& v, double x) {
  requireFinite(v, x);
  if (!(x > 0.0)) v.fail(fmt::format("must be positive, got {}", x));
}
void requireNonNegative(const Value& v, double x) {
  requireFinite(v, x);
  if (x < 0.0) v.fail(fmt::format("must not be negative, got {}", x));
}
int requireInt(const Value& v, std::int64_t x, std::int64_t minimum) {
  if (x < minimum) v.fail(fmt::format("must be at least {}, got {}", minimum, x));
  if (x > std::numeric_limits<int>::max()) v.fail(fmt::format("is too large, got {}", x));
  return static_cast<int>(x);
}

// --- the one table of keys ------------------------------------------------------------

nlohmann::ordered_json toJson(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}
nlohmann::ordered_json toJson(const std::vector<double>& xs) {
  auto array = nlohmann::ordered_json::array();
  for (double x : xs) array.push_back(toJson(x));
  return array;
}
template <class T>
nlohmann::ordered_json toJson(const T& x) {
  return x;
}
nlohmann::ordered_json toJson(const fs::path& p) { return p.string(); }
nlohmann::ordered_json toJson(control::Law law) { return std::string(control::lawName(law)); }

std::string_view placementName(Placement p) {
  switch (p) {
    case Placement::even: return "even";
    case Placement::queue: return "queue";
    case Placement::list: return "list";
  }
  return "?";
}
nlohmann::ordered_json toJson(Placement p) { return std::string(placementName(p)); }

struct Binding {
  std::string_view key;
  std::function<void(const Value&, Experiment&)> read;
  std::function<nlohmann::ordered_json(const Experiment&)> write;
};

// access: a generic lambda returning a reference to the field of an Experiment;
// read: converts and checks a Value into the field's type.
template <class Access, class Read>
Binding bind(std::string_view key, Access access, Read read) {
  return {key, [access, read](const Value& v, Experiment& e) { access(e) = read(v); },
          [access](const Experiment& e) { return toJson(access(e)); }};
}

double positiveReal(const Value& v) {
  const double x = v.real();
  requirePositive(v, x);
  return x;
}
double nonNegativeReal(const Value& v) {
  const double x = v.real();
  requireNonNegative(v, x);
  return x;
}

#define JAMLAB_FIELD(member) [](auto& e) -> auto& { return e.member; }

const std::vector<Binding>& bindings() {
  static const std::vector<Binding> table = {
      bind("scenario", JAMLAB_FIELD(run.scenario),
           [](const Value& v) {
             std::string s = v.text();
             if (s != "circuit") v.fail(fmt::format("unknown scenario '{}' (known: circuit)", s));
             return s;
           }),
      bind("control", JAMLAB_FIELD(run.control),
           [](const Value& v) {
             const std::string s = v.text();
             control::Law law{};
             if (!control::parseLaw(s, law)) v.fail(fmt::format("unknown control '{}' (known: previous, acc1, acc2)", s));
             return law;
           }),
      bind("seed", JAMLAB_FIELD(run.seed),
           [](const Value& v) {
             const std::int64_t x = v.integer();
             if (x < 0) v.fail(fmt::format("must not be negative, got {}", x));
             return static_cast<std::uint64_t>(x);
           }),
      bind("step_length", JAMLAB_FIELD(run.step_length), positiveReal),
      bind("max_time", JAMLAB_FIELD(run.max_time), positiveReal),
      bind("duration", JAMLAB_FIELD(run.duration), positiveReal),

      bind("circuit.robots", JAMLAB_FIELD(circuit.robots), [](const Value& v) { return requireInt(v, v.integer(), 1); }),
      bind("circuit.laps", JAMLAB_FIELD(circuit.laps), [](const Value& v) { return requireInt(v, v.integer(), 1); }),
      bind("circuit.net", JAMLAB_FIELD(circuit.net), [](const Value& v) { return v.path(); }),
      bind("circuit.edges", JAMLAB_FIELD(circuit.edges),
           [](const Value& v) {
             auto edges = v.texts();
             if (edges.empty()) v.fail("must list at least one edge");
             return edges;
           }),
      bind("circuit.perimeter", JAMLAB_FIELD(circuit.perimeter), positiveReal),
      bind("circuit.placement", JAMLAB_FIELD(circuit.placement),
           [](const Value& v) {
             const std::string s = v.text();
             for (Placement p : {Placement::even, Placement::queue, Placement::list}) {
               if (s == placementName(p)) return p;
             }
             v.fail(fmt::format("unknown placement '{}' (known: even, queue, list)", s));
           }),
      bind("circuit.queue_head", JAMLAB_FIELD(circuit.queue_head), nonNegativeReal),
      bind("circuit.queue_gap", JAMLAB_FIELD(circuit.queue_gap), nonNegativeReal),
      bind("circuit.positions", JAMLAB_FIELD(circuit.positions),
           [](const Value& v) {
             return v.reals(requireNonNegative);
           }),

      bind("robot.length", JAMLAB_FIELD(robot.length), positiveReal),
      bind("robot.min_safety_distance", JAMLAB_FIELD(control.min_safety_distance), positiveReal),
      bind("robot.response_time", JAMLAB_FIELD(control.response_time), nonNegativeReal),
      bind("robot.braking_rate", JAMLAB_FIELD(control.braking_rate), positiveReal),
      bind("robot.speed_limit", JAMLAB_FIELD(control.speed_limit), positiveReal),
      bind("robot.acceleration_band_speeds", JAMLAB_FIELD(control.acceleration.band_speeds),
           [](const Value& v) {
             auto xs = v.reals(requirePositive);
             if (!std::is_sorted(xs.begin(), xs.end(), std::less_equal<>())) v.fail("must be strictly increasing");
             return xs;
           }),
      bind("robot.accelerations", JAMLAB_FIELD(control.acceleration.accelerations),
           [](const Value& v) {
             auto xs = v.reals(requirePositive);
             if (xs.empty()) v.fail("must list at least one acceleration");
             return xs;
           }),

      bind("damper.stopped_gain", JAMLAB_FIELD(control.stopped_damper_gain), nonNegativeReal),
      bind("damper.moving", JAMLAB_FIELD(control.moving_damper), nonNegativeReal),
      bind("damper.stopped_speed", JAMLAB_FIELD(control.stopped_speed), nonNegativeReal),

      bind("perturbation.robot", JAMLAB_FIELD(perturbation.robot), [](const Value& v) { return requireInt(v, v.integer(), 0); }),
      bind("perturbation.start", JAMLAB_FIELD(perturbation.start), nonNegativeReal),
      bind("perturbation.duration", JAMLAB_FIELD(perturbation.duration), nonNegativeReal),

      bind("noise.sigma", JAMLAB_FIELD(noise.sigma), nonNegativeReal),

      bind("output.trajectory", JAMLAB_FIELD(output.trajectory), [](const Value& v) { return v.boolean(); }),
      bind("output.trajectory_from", JAMLAB_FIELD(output.trajectory_from), nonNegativeReal),
      bind("output.trajectory_until", JAMLAB_FIELD(output.trajectory_until),
           [](const Value& v) {
             const double x = v.real();
             if (x < 0.0) v.fail(fmt::format("must not be negative, got {}", x));
             return x;
           }),
  };
  return table;
}

#undef JAMLAB_FIELD

// --- unknown keys -----------------------------------------------------------------------

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

const Binding& findBinding(std::string_view key, const Origin& origin) {
  const Binding* nearest = nullptr;
  std::size_t nearest_distance = std::numeric_limits<std::size_t>::max();
  for (const Binding& b : bindings()) {
    if (b.key == key) return b;
    const std::size_t d = editDistance(key, b.key);
    if (d < nearest_distance) {
      nearest_distance = d;
      nearest = &b;
    }
  }
  const bool close = nearest && nearest_distance <= std::max<std::size_t>(2, key.size() / 4);
  throw InputError(close ? fmt::format("{}: unknown key '{}' (did you mean '{}'?)", origin.where, key, nearest->key)
                         : fmt::format("{}: unknown key '{}'", origin.where, key));
}

// Applies every leaf of a TOML table, tables flattened to dotted keys.
void applyTable(const toml::table& table, const std::string& prefix, const Origin& origin, Experiment& e) {
  for (const auto& [name, node] : table) {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (const auto* sub = node.as_table()) {
      applyTable(*sub, key, origin, e);
      continue;
    }
    findBinding(key, origin).read(Value(node, origin, key), e);
  }
}

toml::table parseOverride(const std::string& assignment, const Origin& origin) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError(fmt::format("{}: expected key=value", origin.where));
  }
  const std::string key = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  toml::table wrapped;
  try {
    toml::table parsed = toml::parse("v = " + value);
    wrapped.insert("v", *parsed.get("v"));
  } catch (const toml::parse_error&) {
    wrapped.insert("v", value);  // a bare word: take it as a string
  }
  toml::table result;
  result.insert(key, *wrapped.get("v"));  // a dotted key stays one key, split below
  return result;
}

// --- checks across keys ------------------------------------------------------------------

void validate(const Experiment& e) {
  const std::string where = e.source.string();
  auto fail = [&](std::string_view key, const std::string& problem) {
    throw InputError(fmt::format("{}: {}: {}", where, key, problem));
  };
  const auto& c = e.circuit;
  const double d_min = e.control.min_safety_distance;
  const double slot = e.robot.length + d_min;  // m of loop each robot needs at rest

  if (static_cast<double>(c.robots) * slot > c.perimeter + 1e-9) {
    fail("circuit.robots",
         fmt::format("{} robots of {} m do not fit on the {} m loop at d_min = {} m (at most {})", c.robots,
                     e.robot.length, c.perimeter, d_min, static_cast<int>(std::floor(c.perimeter / slot + 1e-9))));
  }
  if (e.control.acceleration.accelerations.size() != e.control.acceleration.band_speeds.size() + 1) {
    fail("robot.accelerations", fmt::format("needs one more entry than robot.acceleration_band_speeds ({}), got {}",
                                            e.control.acceleration.band_speeds.size(),
                                            e.control.acceleration.accelerations.size()));
  }
  if (!e.control.acceleration.band_speeds.empty() && e.control.acceleration.band_speeds.back() >= e.control.speed_limit) {
    fail("robot.acceleration_band_speeds", "must all lie below robot.speed_limit");
  }
  switch (c.placement) {
    case Placement::even: break;
    case Placement::queue:
      if (c.queue_gap < d_min) fail("circuit.queue_gap", fmt::format("must be at least d_min = {} m, got {}", d_min, c.queue_gap));
      if (c.queue_head >= c.perimeter) fail("circuit.queue_head", fmt::format("must lie on the loop [0, {})", c.perimeter));
      break;
    case Placement::list: {
      if (static_cast<int>(c.positions.size()) != c.robots) {
        fail("circuit.positions", fmt::format("lists {} positions for {} robots", c.positions.size(), c.robots));
      }
      for (double s : c.positions) {
        if (s >= c.perimeter) fail("circuit.positions", fmt::format("position {} lies off the loop [0, {})", s, c.perimeter));
      }
      std::vector<double> sorted = c.positions;
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t k = 0; k < sorted.size() && sorted.size() > 1; ++k) {
        const double ahead = k + 1 < sorted.size() ? sorted[k + 1] - sorted[k] : sorted[0] + c.perimeter - sorted[k];
        if (ahead - e.robot.length < d_min - 1e-9) {
          fail("circuit.positions", fmt::format("robots at {} m and {} m are closer than d_min = {} m", sorted[k],
                                                k + 1 < sorted.size() ? sorted[k + 1] : sorted[0], d_min));
        }
      }
      break;
    }
  }
  if (e.perturbation.duration > 0.0 && e.perturbation.robot >= c.robots) {
    fail("perturbation.robot", fmt::format("there is no robot {} among {} (robots count from 0)", e.perturbation.robot, c.robots));
  }
  if (e.output.trajectory_until < e.output.trajectory_from) {
    fail("output.trajectory_until", "must not come before output.trajectory_from");
  }
  std::ifstream net(c.net);
  if (!net) fail("circuit.net", fmt::format("cannot read the network file {}", c.net.string()));
}

}  // namespace

Experiment loadExperiment(const fs::path& file, const std::vector<std::string>& overrides) {
  Experiment e;
  e.source = file;
  e.name = file.stem().string();
  e.circuit.net = fs::path(JAMLAB_DATA_DIR) / "net" / "circuit.net.xml";

  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw InputError(fmt::format("{}: no such experiment file", file.string()));
  }
  toml::table table;
  try {
    table = toml::parse_file(file.string());
  } catch (const toml::parse_error& error) {
    throw InputError(fmt::format("{}:{}:{}: {}", file.string(), error.source().begin.line, error.source().begin.column,
                                 error.description()));
  }
  const Origin from_file{file.string(), file.parent_path()};
  applyTable(table, "", from_file, e);

  for (const std::string& assignment : overrides) {
    const Origin from_override{fmt::format("{} (--set {})", file.string(), assignment), fs::current_path()};
    const toml::table override_table = parseOverride(assignment, from_override);
    for (const auto& [key, node] : override_table) {
      const std::string name(key.str());
      if (node.is_table()) {
        throw InputError(fmt::format("{}: {}: a table cannot be set", from_override.where, name));
      }
      findBinding(name, from_override).read(Value(node, from_override, name), e);
    }
  }
  validate(e);
  return e;
}

nlohmann::ordered_json resolvedConfiguration(const Experiment& experiment) {
  nlohmann::ordered_json json;
  for (const Binding& b : bindings()) {
    nlohmann::ordered_json* target = &json;
    std::string_view rest = b.key;
    for (auto dot = rest.find('.'); dot != std::string_view::npos; dot = rest.find('.')) {
      target = &(*target)[std::string(rest.substr(0, dot))];
      rest.remove_prefix(dot + 1);
    }
    (*target)[std::string(rest)] = b.write(experiment);
  }
  return json;
}

}  // namespace jamlab::config
