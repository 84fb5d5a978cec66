#include "worker/cli/write_output.h"

#include <fstream>
#include <iostream>

namespace ribo {

Status WriteOutput(const std::string& path, const std::string& bytes) {
  if (path == "-") {
    std::cout << bytes << std::flush;
    if (!std::cout) return Failure("cannot write to stdout");
    return Status::Ok();
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  out.close();
  if (!out) return Error{"--out " + path + ": cannot write the file"};
  return Status::Ok();
}

}  // namespace ribo
