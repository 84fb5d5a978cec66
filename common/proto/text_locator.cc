// Field locations of text-format files, by path.
#include "common/proto/text_locator.h"

#include <algorithm>

namespace ribo {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::TextFormat;

template <typename Visit>
void TextLocator::Walk(FieldPath path, Visit visit) const {
  const Descriptor* type = root_;
  const TextFormat::ParseInfoTree* tree = &tree_;
  for (const FieldStep& step : path) {
    const FieldDescriptor* field = type ? type->FindFieldByName(step.field) : nullptr;
    if (!field) return;
    const int index = field->is_repeated() ? std::max(step.index, 0) : -1;
    std::optional<std::string> at;
    if (tree) {
      const auto location = tree->GetLocation(field, index);
      if (location.line >= 0) at = Format(location.line, location.column);
      tree = field->message_type() ? tree->GetTreeForNested(field, index) : nullptr;
    }
    visit(at);
    type = field->message_type();
  }
}

std::optional<std::string> TextLocator::Exactly(FieldPath path) const {
  std::optional<std::string> last;
  std::size_t steps = 0;
  Walk(path, [&](const std::optional<std::string>& at) {
    last = at;
    ++steps;
  });
  if (steps != path.size()) return std::nullopt;
  return last;
}

std::string TextLocator::Nearest(FieldPath path) const {
  std::string nearest(source_);
  Walk(path, [&](const std::optional<std::string>& at) {
    if (at) nearest = *at;
  });
  return nearest;
}

std::string TextLocator::Name(FieldPath path) {
  std::string name;
  for (const FieldStep& step : path) {
    name += (name.empty() ? "" : ".") + std::string(step.field);
    if (step.index >= 0) name += "[" + std::to_string(step.index) + "]";
  }
  return name;
}

std::string TextLocator::Format(int line, int column) const {
  return std::string(source_) + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1);
}

}  // namespace ribo
