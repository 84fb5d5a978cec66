// ProgressBar: long work's progress on a terminal, redrawn in place on one line
// ("label [#######.....] 120/375"), and nothing when the stream is not a terminal (a log
// file, a pipe), where the caller's summary line says what was done.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace ribo {

class ProgressBar {
 public:
  // Draws on `stream` if it is a terminal.
  ProgressBar(std::string label, std::FILE* stream);
  ~ProgressBar();  // Ends the line if one was drawn.
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // `done` of `total` finished; redraws only when the bar or the count changes. The full bar
  // ends the line, and nothing is drawn after it.
  void Update(std::size_t done, std::size_t total);

  // The bar's text, for tests: `width` cells filled in proportion.
  static std::string Text(const std::string& label, std::size_t done, std::size_t total,
                          std::size_t width);

 private:
  std::string label_;
  std::FILE* stream_;
  bool drawing_;
  std::string last_;
};

}  // namespace ribo
