// Fuzzes loadExperimentText. The input is an experiment file, optionally followed by a
// line "%%" and one `--set` override per line. The file is named as if it sat in
// experiments/, so the corpus's relative network paths resolve as the real files' do.
// An InputError is the loader refusing bad input, as it should; any other exception
// escapes and libFuzzer reports it, like a crash or a sanitizer report.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/errors.hpp"
#include "config/experiment.hpp"

#ifndef JAMLAB_SOURCE_DIR
#error "JAMLAB_SOURCE_DIR must name the source tree"
#endif

namespace {

constexpr std::string_view kOverridesMark = "\n%%\n";

std::vector<std::string> overrideLines(std::string_view text) {
  std::vector<std::string> lines;
  while (!text.empty()) {
    const auto end = text.find('\n');
    lines.emplace_back(text.substr(0, end));
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
  }
  return lines;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const auto mark = input.find(kOverridesMark);
  const std::string_view file_text = input.substr(0, mark);
  const std::vector<std::string> overrides =
      mark == std::string_view::npos ? std::vector<std::string>{} : overrideLines(input.substr(mark + kOverridesMark.size()));
  try {
    const jamlab::config::Experiment experiment = jamlab::config::loadExperimentText(
        file_text, std::string(JAMLAB_SOURCE_DIR) + "/experiments/fuzz-input.toml", overrides);
    // Everything a run would read first must be consistent with what was validated.
    (void)jamlab::config::resolvedConfiguration(experiment).dump();
  } catch (const jamlab::InputError&) {
  }
  return 0;
}
