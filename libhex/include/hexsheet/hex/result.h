// Result<T>: a value or an error, for operations that can fail on valid input
// (a file that cannot be read, a sheet that cannot be extracted).
//
// Precondition violations of the public API throw std::invalid_argument instead; internal
// invariants are debug asserts. See docs/conventions.md.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace hexsheet {

enum class ErrorCode {
    io,           ///< the file could not be opened, read or written
    parse,        ///< the file was read but its content is malformed
    unsupported,  ///< valid input that hexsheet does not handle (an unknown format, a non-hex cell)
    invalid,      ///< the input is valid but the operation cannot be done on it
};

struct Error {
    ErrorCode code = ErrorCode::invalid;
    std::string message;
};

template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : state_(std::move(value)) {}
    Result(Error error) : state_(std::move(error)) {}

    bool ok() const { return state_.index() == 0; }
    explicit operator bool() const { return ok(); }

    /// The value; throws std::logic_error carrying the message if this holds an error.
    T& value() & { check(); return std::get<0>(state_); }
    const T& value() const& { check(); return std::get<0>(state_); }
    T&& value() && { check(); return std::get<0>(std::move(state_)); }
    /// Like std::expected: *r and r->member are the value (and throw like value() on an error).
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

    /// The error; only valid when !ok().
    const Error& error() const { return std::get<1>(state_); }

private:
    void check() const {
        if (!ok()) throw std::logic_error("Result holds an error: " + std::get<1>(state_).message);
    }
    std::variant<T, Error> state_;
};

/// Result of an operation without a value.
struct Ok {};
using Status = Result<Ok>;

inline Error make_error(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

}  // namespace hexsheet
