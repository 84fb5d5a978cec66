// Descriptor walks for round-trip tests.
#include "tests/support/schema_walk.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/message_differencer.h>

#include <cmath>

namespace ribo::testing {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

double OffDefault(double d) {
  if (!std::isfinite(d)) return 2.0;
  if (d == 0.0) return 0.25;
  return std::fabs(d) <= 1.0 ? 0.8 * d : 1.25 * d;
}

bool AtDefault(const Message& m, const FieldDescriptor* f) {
  const Reflection* r = m.GetReflection();
  if (!r->HasField(m, f)) return true;
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return r->GetDouble(m, f) == f->default_value_double();
    case FieldDescriptor::CPPTYPE_FLOAT:
      return r->GetFloat(m, f) == f->default_value_float();
    case FieldDescriptor::CPPTYPE_INT32:
      return r->GetInt32(m, f) == f->default_value_int32();
    case FieldDescriptor::CPPTYPE_INT64:
      return r->GetInt64(m, f) == f->default_value_int64();
    case FieldDescriptor::CPPTYPE_UINT32:
      return r->GetUInt32(m, f) == f->default_value_uint32();
    case FieldDescriptor::CPPTYPE_UINT64:
      return r->GetUInt64(m, f) == f->default_value_uint64();
    case FieldDescriptor::CPPTYPE_BOOL:
      return r->GetBool(m, f) == f->default_value_bool();
    case FieldDescriptor::CPPTYPE_ENUM:
      return r->GetEnumValue(m, f) == f->default_value_enum()->number();
    case FieldDescriptor::CPPTYPE_STRING:
      return r->GetString(m, f) == f->default_value_string();
    case FieldDescriptor::CPPTYPE_MESSAGE:
      return false;  // Set; its own fields are checked.
  }
  return true;
}

void Collect(const Message& m, const std::string& prefix, std::vector<std::string>* out) {
  const google::protobuf::Descriptor* d = m.GetDescriptor();
  const Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;
    const auto* oneof = f->real_containing_oneof();
    if (oneof && r->HasOneof(m, oneof) && !r->HasField(m, f)) continue;  // Another member.
    const std::string path = prefix + f->name();
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && r->HasField(m, f)) {
      Collect(r->GetMessage(m, f), path + ".", out);
    } else if (AtDefault(m, f)) {
      out->push_back(path);
    }
  }
}

}  // namespace

void SetUnsetFieldsOffDefault(Message* m) {
  const google::protobuf::Descriptor* d = m->GetDescriptor();
  const Reflection* r = m->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;
    const auto* oneof = f->real_containing_oneof();
    if (oneof && !r->HasField(*m, f)) continue;
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      SetUnsetFieldsOffDefault(r->MutableMessage(m, f));
      continue;
    }
    if (r->HasField(*m, f)) continue;
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE:
        r->SetDouble(m, f, OffDefault(f->default_value_double()));
        break;
      case FieldDescriptor::CPPTYPE_FLOAT:
        r->SetFloat(m, f, static_cast<float>(OffDefault(f->default_value_float())));
        break;
      case FieldDescriptor::CPPTYPE_INT32:
        r->SetInt32(m, f, f->default_value_int32() + 1);
        break;
      case FieldDescriptor::CPPTYPE_INT64:
        r->SetInt64(m, f, f->default_value_int64() + 1);
        break;
      case FieldDescriptor::CPPTYPE_UINT32:
        r->SetUInt32(m, f, f->default_value_uint32() + 1);
        break;
      case FieldDescriptor::CPPTYPE_UINT64:
        r->SetUInt64(m, f, f->default_value_uint64() + 1);
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        r->SetBool(m, f, !f->default_value_bool());
        break;
      case FieldDescriptor::CPPTYPE_ENUM: {
        const auto* type = f->enum_type();
        for (int v = 0; v < type->value_count(); ++v) {
          const int number = type->value(v)->number();
          if (number != 0 && number != f->default_value_enum()->number()) {
            r->SetEnumValue(m, f, number);
            break;
          }
        }
        break;
      }
      case FieldDescriptor::CPPTYPE_STRING:
        r->SetString(m, f, "x");
        break;
      case FieldDescriptor::CPPTYPE_MESSAGE:
        break;
    }
  }
}

std::vector<std::string> FieldsAtDefault(const Message& message) {
  std::vector<std::string> out;
  Collect(message, "", &out);
  return out;
}

std::string Differences(const Message& a, const Message& b) {
  std::string differences;
  google::protobuf::util::MessageDifferencer differencer;
  differencer.ReportDifferencesToString(&differences);
  if (differencer.Compare(a, b)) return "";
  return differences.empty() ? "the messages differ" : differences;
}

}  // namespace ribo::testing
