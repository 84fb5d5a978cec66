// Reading schema messages from text (protobuf text format or JSON, with errors that name the
// file, line and column) and from binary files.
#pragma once

#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <string>
#include <string_view>

#include "common/util/result.h"
#include "ribo/v1/ribo.pb.h"

namespace ribo {

// Parses `text` into `message`: JSON when the first non-blank character is '{', protobuf text
// format otherwise. `source` names the input in errors ("genome.txtpb:3:7: ...").
Status ParseMessage(std::string_view text, std::string_view source,
                    google::protobuf::Message* message);

// Parses protobuf text format, recording where each field was written into `locations`, so
// that later checks can name the line of a bad value.
Status ParseTextWithLocations(std::string_view text, std::string_view source,
                              google::protobuf::Message* message,
                              google::protobuf::TextFormat::ParseInfoTree* locations);

// Whether `name` is non-empty letters, digits, '-', '_' and '.', and not only dots: names that
// become file names and identifiers (treatments, claims), so "." and ".." never name a folder.
bool IsPlainName(std::string_view name);

// Reads and parses a file; a missing or unreadable file is an error naming it.
Status ReadMessageFile(const std::string& path, google::protobuf::Message* message);

// Reads a binary message; `what` names it in the error when the bytes are not one.
Status ReadBinaryMessageFile(const std::string& path, std::string_view what,
                             google::protobuf::Message* message);

// Appends the robots of a RecordedRobots file (binary when its name ends in .pb, else text or
// JSON), and its source to the sources read before: the benchmarks' robots evolution produced.
Status ReadRecordedRobots(const std::string& path, ::ribo::v1::RecordedRobots* robots);

// One-line JSON with the schema's field names, for results printed by the tools.
std::string ToJsonLine(const google::protobuf::Message& message);

}  // namespace ribo
