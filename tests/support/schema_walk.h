// Walking a schema message by its descriptor, so that round-trip tests cover every field,
// including fields added after the test was written.
#pragma once

#include <google/protobuf/message.h>

#include <string>
#include <vector>

namespace ribo::testing {

// Sets every singular field of `message` that is not set to a value other than its default:
// doubles to 0.8 x (|default| <= 1) or 1.25 x the default (2 for infinity, 0.25 for 0),
// integers to default + 1, bools flipped, enums to the next value that is neither the default
// nor 0, strings to "x". Recurses into singular sub-messages; in a oneof only a member already
// set is filled. Repeated fields are left alone.
void SetUnsetFieldsOffDefault(google::protobuf::Message* message);

// The paths ("variable.min_segments") of the singular fields that are unset or hold their
// default, recursing into set sub-messages and skipping oneof members not chosen.
std::vector<std::string> FieldsAtDefault(const google::protobuf::Message& message);

// What differs between two messages of one type, field by field; empty when they are equal.
std::string Differences(const google::protobuf::Message& a, const google::protobuf::Message& b);

}  // namespace ribo::testing
