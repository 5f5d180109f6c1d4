// Results of fallible render calls: a value or a one-line error message.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace gust::render {

/// Success, or an error message naming what failed and why (one line).
class [[nodiscard]] Status {
public:
    Status() = default;
    static Status failure(std::string message) { return Status(std::move(message)); }

    bool ok() const { return error_.empty(); }
    explicit operator bool() const { return ok(); }
    const std::string& error() const { return error_; }

private:
    explicit Status(std::string message) : error_(std::move(message)) {
        assert(!error_.empty() && "a failure needs a message");
    }
    std::string error_;
};

/// A value, or an error message (one line).
template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit from a value
    static Result failure(std::string message) {
        assert(!message.empty() && "a failure needs a message");
        Result r;
        r.error_ = std::move(message);
        return r;
    }

    bool ok() const { return value_.has_value(); }
    explicit operator bool() const { return ok(); }
    const std::string& error() const { return error_; }

    T& value() & {
        assert(ok() && "value() of a failed Result");
        return *value_;
    }
    const T& value() const& {
        assert(ok() && "value() of a failed Result");
        return *value_;
    }
    T&& value() && {
        assert(ok() && "value() of a failed Result");
        return std::move(*value_);
    }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

private:
    Result() = default;
    std::optional<T> value_;
    std::string error_;
};

}  // namespace gust::render
