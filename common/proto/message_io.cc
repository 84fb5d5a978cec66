// Text-format and JSON parsing with located errors.
#include "common/proto/message_io.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace ribo {
namespace {

// Keeps the first error the text-format parser reports, with its position (1-based).
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (message_.empty()) {
      line_ = line + 1;
      column_ = column + 1;
      message_ = message;
    }
  }
  void AddWarning(int /*line*/, google::protobuf::io::ColumnNumber /*column*/,
                  const std::string& /*message*/) override {}

  std::string Describe(std::string_view source) const {
    return std::string(source) + ":" + std::to_string(line_) + ":" + std::to_string(column_) +
           ": " + message_;
  }

 private:
  int line_ = 0;
  int column_ = 0;
  std::string message_;
};

}  // namespace

Status ParseMessage(std::string_view text, std::string_view source,
                    google::protobuf::Message* message) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && text[first] == '{') {
    const auto status = google::protobuf::util::JsonStringToMessage(
        google::protobuf::StringPiece(text.data(), text.size()), message);
    if (!status.ok()) {
      return Error{std::string(source) + ": not a valid " + message->GetTypeName() +
                   " in JSON: " + std::string(status.message())};
    }
    return Status::Ok();
  }
  google::protobuf::TextFormat::Parser parser;
  FirstError errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(std::string(text), message)) return Error{errors.Describe(source)};
  return Status::Ok();
}

Status ParseTextWithLocations(std::string_view text, std::string_view source,
                              google::protobuf::Message* message,
                              google::protobuf::TextFormat::ParseInfoTree* locations) {
  google::protobuf::TextFormat::Parser parser;
  FirstError errors;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(locations);
  if (!parser.ParseFromString(std::string(text), message)) return Error{errors.Describe(source)};
  return Status::Ok();
}

bool IsPlainName(std::string_view name) {
  const bool only_dots = name.find_first_not_of('.') == std::string_view::npos;
  return !only_dots && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == '.';
  });
}

Status ReadMessageFile(const std::string& path, google::protobuf::Message* message) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open file"};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{path + ": read failed"};
  return ParseMessage(text.str(), path, message);
}

Status ReadBinaryMessageFile(const std::string& path, std::string_view what,
                             google::protobuf::Message* message) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open file"};
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad() || !message->ParseFromString(bytes.str()))
    return Error{path + ": not " + std::string(what)};
  return Status::Ok();
}

Status ReadRecordedRobots(const std::string& path, ::ribo::v1::RecordedRobots* robots) {
  ::ribo::v1::RecordedRobots read;
  Status parsed = path.ends_with(".pb")
                      ? ReadBinaryMessageFile(path, "a binary ribo.v1.RecordedRobots", &read)
                      : ReadMessageFile(path, &read);
  if (!parsed) return parsed;
  for (auto& robot : *read.mutable_robots()) *robots->add_robots() = std::move(robot);
  if (!read.source().empty()) {
    robots->set_source(robots->source().empty() ? read.source()
                                                : robots->source() + "; " + read.source());
  }
  return Status::Ok();
}

std::string ToJsonLine(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string json;
  (void)google::protobuf::util::MessageToJsonString(message, &json, options);
  return json;
}

}  // namespace ribo
