// A depth-first walk of a message's set fields.
#include "common/proto/unknown_fields.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/unknown_field_set.h>

#include <vector>

namespace ribo {

std::optional<std::string> FirstUnknownField(const google::protobuf::Message& message) {
  const google::protobuf::Reflection& reflection = *message.GetReflection();
  const google::protobuf::UnknownFieldSet& unknown = reflection.GetUnknownFields(message);
  if (!unknown.empty()) {
    return "field " + std::to_string(unknown.field(0).number()) + " of " +
           message.GetDescriptor()->full_name();
  }
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  reflection.ListFields(message, &fields);
  for (const google::protobuf::FieldDescriptor* field : fields) {
    if (field->cpp_type() != google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) continue;
    if (field->is_repeated()) {
      for (int i = 0; i < reflection.FieldSize(message, field); ++i) {
        if (auto found = FirstUnknownField(reflection.GetRepeatedMessage(message, field, i))) {
          return found;
        }
      }
    } else if (auto found = FirstUnknownField(reflection.GetMessage(message, field))) {
      return found;
    }
  }
  return std::nullopt;
}

}  // namespace ribo
