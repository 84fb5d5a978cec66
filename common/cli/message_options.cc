// Reflection over a message's fields to make and apply command-line options.
#include "common/cli/message_options.h"

#include <google/protobuf/descriptor.h>

#include <algorithm>
#include <memory>

#include "common/proto/message_io.h"

namespace ribo {
namespace {

using google::protobuf::FieldDescriptor;

std::string DefaultText(const FieldDescriptor& f) {
  switch (f.cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return CLI::detail::to_string(f.default_value_double());
    case FieldDescriptor::CPPTYPE_FLOAT:
      return CLI::detail::to_string(f.default_value_float());
    case FieldDescriptor::CPPTYPE_INT32:
      return std::to_string(f.default_value_int32());
    case FieldDescriptor::CPPTYPE_INT64:
      return std::to_string(f.default_value_int64());
    case FieldDescriptor::CPPTYPE_UINT32:
      return std::to_string(f.default_value_uint32());
    case FieldDescriptor::CPPTYPE_UINT64:
      return std::to_string(f.default_value_uint64());
    case FieldDescriptor::CPPTYPE_BOOL:
      return f.default_value_bool() ? "true" : "false";
    case FieldDescriptor::CPPTYPE_ENUM:
      return f.default_value_enum()->name();
    case FieldDescriptor::CPPTYPE_STRING:
      return f.default_value_string();
    case FieldDescriptor::CPPTYPE_MESSAGE:
      break;
  }
  return "";
}

}  // namespace

MessageOptions::MessageOptions(CLI::App& app, const google::protobuf::Message& prototype,
                               const std::string& group) {
  const auto* descriptor = prototype.GetDescriptor();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* f = descriptor->field(i);
    if (f->is_repeated() || f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) continue;
    std::string flag = "--" + f->name();
    std::replace(flag.begin(), flag.end(), '_', '-');
    fields_.push_back(Field{f->name(), flag, "", nullptr});
  }
  for (Field& field : fields_) {
    const FieldDescriptor* f = descriptor->FindFieldByName(field.field_name);
    field.option = app.add_option(field.flag, field.value, "default " + DefaultText(*f))
                       ->group(group)
                       ->type_name(f->cpp_type_name());
  }
}

Status MessageOptions::Apply(google::protobuf::Message* message) const {
  for (const Field& field : fields_) {
    if (field.option->count() == 0) continue;
    // The text format parser checks the value against the field's type (and accepts inf).
    const std::unique_ptr<google::protobuf::Message> scratch(message->New());
    const std::string text = field.field_name + ": " + field.value;
    if (!ParseMessage(text, field.flag, scratch.get())) {
      return Error{field.flag + " " + field.value + ": not a valid " +
                   scratch->GetDescriptor()->FindFieldByName(field.field_name)->cpp_type_name()};
    }
    message->MergeFrom(*scratch);
  }
  return Status::Ok();
}

}  // namespace ribo
