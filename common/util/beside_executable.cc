// Paths relative to /proc/self/exe.
#include "common/util/beside_executable.h"

#include <filesystem>

namespace ribo {

std::optional<std::string> FindBesideExecutable(
    std::initializer_list<std::string_view> relative_paths) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (error) return std::nullopt;
  for (std::string_view relative : relative_paths) {
    const fs::path candidate = (self.parent_path() / relative).lexically_normal();
    if (fs::exists(candidate, error)) return candidate.string();
  }
  return std::nullopt;
}

}  // namespace ribo
