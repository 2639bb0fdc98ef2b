#include "config/toml_value.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include "common/errors.hpp"

namespace jamlab::config {

void Value::fail(std::string_view problem) const {
  throw InputError(fmt::format("{}: {}: {}", origin_.where, key_, problem));
}

double Value::real() const {
  std::optional<double> value;
  if (const auto* f = node_.as_floating_point()) value = f->get();
  if (const auto* i = node_.as_integer()) value = static_cast<double>(i->get());
  if (!value) fail(fmt::format("expected a number, got {}", typeName()));
  if (std::isnan(*value)) fail("expected a number, got nan");
  return *value;
}

std::int64_t Value::integer() const {
  const auto* i = node_.as_integer();
  if (!i) fail(fmt::format("expected an integer, got {}", typeName()));
  return i->get();
}

bool Value::boolean() const {
  const auto* b = node_.as_boolean();
  if (!b) fail(fmt::format("expected true or false, got {}", typeName()));
  return b->get();
}

std::string Value::text() const {
  const auto* s = node_.as_string();
  if (!s) fail(fmt::format("expected a string, got {}", typeName()));
  return s->get();
}

std::filesystem::path Value::path() const { return std::filesystem::absolute(origin_.base / text()).lexically_normal(); }

std::vector<double> Value::reals(void (*check)(const Value&, double)) const {
  std::vector<double> values;
  forEachElement([&](const Value& element) {
    values.push_back(element.real());
    if (check) check(element, values.back());
  });
  return values;
}

std::vector<int> Value::integers() const {
  std::vector<int> values;
  forEachElement([&](const Value& element) {
    const std::int64_t x = element.integer();
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) element.fail("is out of range");
    values.push_back(static_cast<int>(x));
  });
  return values;
}

std::vector<std::string> Value::texts() const {
  std::vector<std::string> values;
  forEachElement([&](const Value& element) { values.push_back(element.text()); });
  return values;
}

std::string_view Value::typeName() const {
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

void Value::forEachElement(const std::function<void(const Value&)>& visit) const {
  const auto* array = node_.as_array();
  if (!array) fail(fmt::format("expected an array, got {}", typeName()));
  for (std::size_t k = 0; k < array->size(); ++k) {
    const std::string element_key = fmt::format("{}[{}]", key_, k);
    visit(Value((*array)[k], origin_, element_key));
  }
}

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
double probability(const Value& v) {
  const double x = v.real();
  if (!(x >= 0.0 && x <= 1.0)) v.fail(fmt::format("must lie in [0, 1], got {}", x));
  return x;
}
double probabilityBelowOne(const Value& v) {
  const double x = v.real();
  if (!(x >= 0.0 && x < 1.0)) v.fail(fmt::format("must lie in [0, 1), got {} (1 would hold a standing robot for good)", x));
  return x;
}

}  // namespace jamlab::config
