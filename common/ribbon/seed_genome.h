// The seed CPPN of the ribbon encoding (paper, section 4.2): d and the bias connect to every
// output, x is unconnected. Node ids: 0 x, 1 d, 2 bias, 3 ud, 4 lr, 5 m (variable length), then
// phase and amplitude (Controller::kCppnPhase) on the next two ids.
#pragma once

#include "common/cppn/genome.h"
#include "common/sim/motor_drive.h"

namespace ribo {

inline constexpr std::uint32_t kNodeX = 0;
inline constexpr std::uint32_t kNodeD = 1;
inline constexpr std::uint32_t kNodeBias = 2;
inline constexpr std::uint32_t kNodeUpDown = 3;
inline constexpr std::uint32_t kNodeLeftRight = 4;
inline constexpr std::uint32_t kNodeLength = 5;

// Outputs use the bipolar sigmoid; every link starts with `weight`. Innovation numbers are
// 0, 1, ... in the order d -> ud, bias -> ud, d -> lr, bias -> lr (, d -> m, bias -> m), then
// the same for phase and amplitude: the paper's seed is a prefix of the co-evolved one's.
Genome RibbonSeedGenome(bool variable_length, double weight,
                        Controller controller = Controller::kAntiphase);

}  // namespace ribo
