// Seconds as a floating-point std::chrono duration: how the configuration gives intervals
// (heartbeat_interval_s, backup_after x a median job time), added to clocks' time points.
#pragma once

#include <chrono>

namespace ribo {

inline std::chrono::duration<double> Seconds(double s) { return std::chrono::duration<double>(s); }

}  // namespace ribo
