#include "common/util/number_text.h"

#include <cstdio>

namespace ribo {

std::string RoundTrip(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

std::string Fixed(double v, int digits) {
  char text[352];  // Room for the largest double in full.
  std::snprintf(text, sizeof(text), "%.*f", digits, v);
  return text;
}

std::string Count(std::uint64_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

}  // namespace ribo
