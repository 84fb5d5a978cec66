// Numbers and counts as the project's files and messages write them. Pure.
#pragma once

#include <cstdint>
#include <string>

namespace ribo {

// Every bit of a double, so that reading the text back gives the same value: "%.17g". For the
// CSVs that tests and readers compare bit for bit.
std::string RoundTrip(double v);

// `digits` places after the point: "%.*f".
std::string Fixed(double v, int digits);

// "1 motor", "3 motors": a count and its noun, plural unless the count is one.
std::string Count(std::uint64_t n, const std::string& noun);

}  // namespace ribo
