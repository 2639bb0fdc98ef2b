#pragma once
// One TOML value of an experiment file or a `--set`, read with everything an error message
// needs: where it came from and the key it sits under. The checks on one value live here;
// checks across keys are checks.cpp's (declared in loading.hpp). Internal to the loader.

#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace jamlab::config {

// Where a value came from: the experiment file or an override of it.
struct Origin {
  std::string where;             // printed first in every error
  std::filesystem::path base;    // relative paths resolve against this directory
};

class Value {
 public:
  Value(const toml::node& node, const Origin& origin, std::string_view key) : node_(node), origin_(origin), key_(key) {}

  // Throws InputError "<where>: <key>: <problem>".
  [[noreturn]] void fail(std::string_view problem) const;

  double real() const;  // an integer or a float, never NaN
  std::int64_t integer() const;
  bool boolean() const;
  std::string text() const;

  // The directory a relative path in this value resolves against.
  const std::filesystem::path& base() const { return origin_.base; }
  std::filesystem::path path() const;  // text() resolved against base(), absolute

  // check, if given, runs on each element so an error names it (key[k]).
  std::vector<double> reals(void (*check)(const Value&, double) = nullptr) const;
  std::vector<int> integers() const;
  std::vector<std::string> texts() const;

  bool isNumber() const { return node_.is_integer() || node_.is_floating_point(); }
  std::string_view typeName() const;

 private:
  void forEachElement(const std::function<void(const Value&)>& visit) const;

  const toml::node& node_;
  const Origin& origin_;
  std::string_view key_;
};

// Checks on one number, failing with the value's key.
void requireFinite(const Value& v, double x);
void requirePositive(const Value& v, double x);
void requireNonNegative(const Value& v, double x);
int requireInt(const Value& v, std::int64_t x, std::int64_t minimum);  // at least minimum, fits an int

double positiveReal(const Value& v);
double nonNegativeReal(const Value& v);
double probability(const Value& v);          // in [0, 1]
double probabilityBelowOne(const Value& v);  // in [0, 1), where 1 would mean "never" for good

// A reading of the law: one of the names parse knows, listed in the error otherwise.
template <class Reading>
auto reading(bool (*parse)(std::string_view, Reading&), const char* known) {
  return [parse, known](const Value& v) {
    const std::string s = v.text();
    Reading r{};
    if (!parse(s, r)) v.fail(fmt::format("unknown reading '{}' (known: {})", s, known));
    return r;
  };
}

}  // namespace jamlab::config
