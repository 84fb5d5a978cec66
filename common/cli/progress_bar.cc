#include "common/cli/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <utility>

namespace ribo {

constexpr std::size_t kCells = 30;

ProgressBar::ProgressBar(std::string label, std::FILE* stream)
    : label_(std::move(label)), stream_(stream), drawing_(isatty(fileno(stream)) == 1) {}

ProgressBar::~ProgressBar() {
  if (drawing_ && !last_.empty()) std::fputc('\n', stream_);
}

std::string ProgressBar::Text(const std::string& label, std::size_t done, std::size_t total,
                              std::size_t width) {
  const std::size_t filled = total == 0 ? width : std::min(width, done * width / total);
  return label + " [" + std::string(filled, '#') + std::string(width - filled, '.') + "] " +
         std::to_string(done) + "/" + std::to_string(total);
}

void ProgressBar::Update(std::size_t done, std::size_t total) {
  if (!drawing_) return;
  std::string text = Text(label_, done, total, kCells);
  if (text == last_) return;
  std::fprintf(stream_, "\r%s", text.c_str());
  // A full bar ends its line, so that what is printed next starts on its own.
  if (done >= total) {
    std::fputc('\n', stream_);
    drawing_ = false;
  }
  std::fflush(stream_);
  last_ = std::move(text);
}

}  // namespace ribo
