// libFuzzer target: a genome file (text format or JSON) read, validated, compiled and checked
// as a ribbon CPPN, as `ribo-worker eval GENOME` does.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/cppn/network.h"
#include "common/proto/convert.h"
#include "common/proto/message_io.h"
#include "common/ribbon/decode.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ribo::v1::Genome message;
  if (!ribo::ParseMessage(text, "genome", &message)) return 0;
  ribo::Result<ribo::Genome> genome = ribo::GenomeFromProto(message);
  if (!genome) return 0;
  ribo::Result<ribo::Network> network = ribo::Network::Compile(*genome);
  if (!network) return 0;
  ribo::RibbonLayout layout;
  if (ribo::CheckRibbonNetwork(*network, layout, ribo::Controller::kAntiphase).ok()) {
    (void)ribo::DecodeRibbon(*network, layout, 0.4);
  }
  return 0;
}
