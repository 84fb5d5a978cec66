// Finding the project's other programs and files where the build or an install puts them: in
// the running executable's directory or a sibling of it.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

namespace ribo {

// The first of `relative_paths` (relative to the running executable's directory) that exists,
// normalised; nothing when none does or the executable's path cannot be read.
std::optional<std::string> FindBesideExecutable(
    std::initializer_list<std::string_view> relative_paths);

}  // namespace ribo
