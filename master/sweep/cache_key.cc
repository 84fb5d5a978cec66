// Cache keys from genomes: decoding as the worker's printer does it.
#include "master/sweep/cache_key.h"

#include "common/cppn/network.h"
#include "common/ribbon/decode.h"
#include "common/ribbon/self_avoiding.h"

namespace ribo {
namespace {

constexpr char kDrivesMark = '|';

}  // namespace

std::string CacheKey(const FoldPattern& pattern, const std::vector<MotorDrive>* drives) {
  std::string key = FormatFoldPattern(pattern);
  if (!drives) return key;
  key += kDrivesMark;
  for (const MotorDrive& drive : *drives) {
    for (const double value : {drive.phase_rad, drive.limit_scale}) {
      key.append(reinterpret_cast<const char*>(&value), sizeof value);
    }
  }
  return key;
}

std::string PatternOfKey(const std::string& key) { return key.substr(0, key.find(kDrivesMark)); }

Result<std::string> CacheKeyOfGenome(const Genome& genome, const TreatmentPlan& treatment) {
  Result<Network> network = Network::Compile(genome);
  if (!network) return network.failure();
  if (Status fits = CheckRibbonNetwork(*network, treatment.layout, treatment.controller); !fits)
    return fits.failure();
  const FoldPattern pattern = DesignFolds(network.value(), treatment.layout, treatment.folding);
  if (treatment.controller != Controller::kCppnPhase) return CacheKey(pattern, nullptr);
  const std::vector<MotorDrive> drives =
      QueryMotorDrives(network.value(), treatment.layout,
                       static_cast<std::uint32_t>(pattern.size()), ReadingOf(treatment.folding));
  return CacheKey(pattern, &drives);
}

}  // namespace ribo
