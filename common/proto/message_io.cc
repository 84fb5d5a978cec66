// Text-format and JSON parsing with located errors.
#include "common/proto/message_io.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cctype>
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

  // "FILE:LINE:COLUMN: message", naming the field whose value it is when the parser does not
  // (its "Expected integer, got: -" for `population_size: -30`).
  std::string Describe(std::string_view source, std::string_view text) const {
    std::string message = message_;
    const std::string field = FieldBefore(text);
    if (!field.empty() && message.find(field) == std::string::npos)
      message = "field " + field + ": " + message;
    return std::string(source) + ":" + std::to_string(line_) + ":" + std::to_string(column_) +
           ": " + message;
  }

 private:
  // The name of `name:` that ends the error's line before its column, or "".
  std::string FieldBefore(std::string_view text) const {
    std::size_t start = 0;
    for (int l = 1; l < line_ && start != std::string_view::npos; ++l) {
      start = text.find('\n', start);
      if (start != std::string_view::npos) ++start;
    }
    if (start == std::string_view::npos || column_ < 1) return "";
    std::string_view before = text.substr(start, static_cast<std::size_t>(column_ - 1));
    if (const auto newline = before.find('\n'); newline != std::string_view::npos)
      before = before.substr(0, newline);
    while (!before.empty() && (before.back() == ' ' || before.back() == '\t'))
      before.remove_suffix(1);
    if (before.empty() || before.back() != ':') return "";
    before.remove_suffix(1);
    while (!before.empty() && (before.back() == ' ' || before.back() == '\t'))
      before.remove_suffix(1);
    std::size_t begin = before.size();
    while (begin > 0 && (std::isalnum(static_cast<unsigned char>(before[begin - 1])) ||
                         before[begin - 1] == '_'))
      --begin;
    return std::string(before.substr(begin));
  }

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
  if (!parser.ParseFromString(std::string(text), message))
    return Error{errors.Describe(source, text)};
  return Status::Ok();
}

Status ParseTextWithLocations(std::string_view text, std::string_view source,
                              google::protobuf::Message* message,
                              google::protobuf::TextFormat::ParseInfoTree* locations) {
  google::protobuf::TextFormat::Parser parser;
  FirstError errors;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(locations);
  if (!parser.ParseFromString(std::string(text), message))
    return Error{errors.Describe(source, text)};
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
