#pragma once
// A time or a speed in a message, one way everywhere: shortest text to 10 significant digits,
// so that the sum of fifty-one 0.1 s steps reads "5.1" (not "5.1000000000000005" or
// "5.100000") and 50 s reads "50".

#include <cstdio>
#include <string>

namespace jamlab {

inline std::string formatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

}  // namespace jamlab
