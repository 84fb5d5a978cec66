// The one error idiom of ribo: Status for an operation that can fail, Result<T> for a value
// that may be missing, both carrying an Error. The tools map an Error's kind to their exit
// status in one place (common/cli/exit_status.h); the pure cores only say what was wrong.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace ribo {

// Whose fault a failure is, which decides the exit status of a tool.
enum class ErrorKind : std::uint8_t {
  // What ribo was given: a file, an option, a message, a value out of range. Exit status 2.
  kInvalidInput,
  // What ribo depends on: a write, a socket, a program it runs, a sweep it cannot finish.
  // Exit status 1.
  kFailed,
};

// Why something failed: a message for a person, saying what was wrong and where.
struct Error {
  std::string message;
  ErrorKind kind = ErrorKind::kInvalidInput;

  // The same error with `where` in front of the message ("simulation." + "erp must be ...").
  Error Within(std::string_view where) const& { return Error{std::string(where) + message, kind}; }
};

// An error of what ribo depends on rather than of its input (ErrorKind::kFailed).
inline Error Failure(std::string message) { return Error{std::move(message), ErrorKind::kFailed}; }

// The message of an outcome that is not a failure.
inline const std::string& NoMessage() {
  static const std::string empty;
  return empty;
}

class [[nodiscard]] Status {
 public:
  Status() = default;                                // Success.
  Status(Error error) : error_(std::move(error)) {}  // NOLINT(google-explicit-constructor)
  static Status Ok() { return {}; }

  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }

  // REQUIRES: !ok().
  const Error& failure() const { return *error_; }
  // The message; empty when ok().
  const std::string& error() const { return ok() ? NoMessage() : error_->message; }

 private:
  std::optional<Error> error_;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }

  // REQUIRES: ok().
  const T& value() const& { return std::get<T>(state_); }
  T& value() & { return std::get<T>(state_); }
  T&& value() && { return std::get<T>(std::move(state_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  // REQUIRES: !ok().
  const Error& failure() const { return std::get<Error>(state_); }
  // The message; empty when ok(), as Status::error().
  const std::string& error() const { return ok() ? NoMessage() : failure().message; }
  // The outcome without the value.
  Status status() const { return ok() ? Status::Ok() : Status(failure()); }

 private:
  std::variant<T, Error> state_;
};

}  // namespace ribo
