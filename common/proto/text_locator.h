// TextLocator: where a protobuf text-format file wrote each of its fields, so that an error about
// a value can name its file, line and column. Reads the ParseInfoTree that
// ParseTextWithLocations (message_io.h) fills.
#pragma once

#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

namespace ribo {

// One step of a path into a message: a field by name, and for a repeated field its element (-1
// for a singular field; on a repeated field, its first element).
struct FieldStep {
  const char* field;
  int index = -1;
};
using FieldPath = std::initializer_list<FieldStep>;

class TextLocator {
 public:
  // `root` describes the file's top message. Both `source` and `tree` must outlive the locator.
  TextLocator(std::string_view source, const google::protobuf::Descriptor* root,
              const google::protobuf::TextFormat::ParseInfoTree& tree)
      : source_(source), root_(root), tree_(tree) {}

  // "FILE:LINE:COLUMN" where the file wrote the last step of `path`, or nothing when it did not
  // (or the path names no field).
  std::optional<std::string> Exactly(FieldPath path) const;

  // "FILE:LINE:COLUMN" of the deepest step of `path` the file wrote; the file's name alone when
  // it wrote none.
  std::string Nearest(FieldPath path) const;

  // The path as a field name: "claim[2].comparisons.comparison[0].first".
  static std::string Name(FieldPath path);

 private:
  // Calls visit(written, location) for each step of `path` in turn, until a step names no
  // field; `written` is false from the first step the file did not write.
  template <typename Visit>
  void Walk(FieldPath path, Visit visit) const;

  std::string Format(int line, int column) const;

  std::string_view source_;
  const google::protobuf::Descriptor* root_;
  const google::protobuf::TextFormat::ParseInfoTree& tree_;
};

}  // namespace ribo
