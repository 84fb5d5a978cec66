// libFuzzer target: a sweep file and a claims file, parsed and checked as `ribo-master run` and
// `ribo-master report` read them.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "master/report/claims_file.h"
#include "master/sweep/sweep_plan.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)ribo::ParseSweep(text, "sweep.txtpb");
  (void)ribo::ParseClaims(text, "claims.txtpb");
  return 0;
}
