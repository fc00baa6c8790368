#pragma once
// Status: how errors a user can cause (graph files, parameters, files, sensor data) travel, including across the
// plugin boundary. Broken internal invariants are assertions instead (PUSHFLOW_DEMAND).

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <utility>

namespace pushflow {

class Status {
 public:
  Status() = default;  // ok
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !failed_; }
  const std::string& message() const { return message_; }

  // Prefixes context, e.g. the node name: "node 'roi': " + message.
  Status& prepend(const std::string& context) {
    if (failed_) message_ = context + message_;
    return *this;
  }

 private:
  explicit Status(std::string message) : failed_(true), message_(std::move(message)) {}
  bool failed_ = false;
  std::string message_;
};

// Builds an error message with stream syntax: return StatusBuilder() << "bad value " << x;
class StatusBuilder {
 public:
  template <class T>
  StatusBuilder& operator<<(const T& v) {
    stream_ << v;
    return *this;
  }
  operator Status() const { return Status::Error(stream_.str()); }  // NOLINT: implicit by design

 private:
  std::ostringstream stream_;
};

}  // namespace pushflow

// Returns an error status from the enclosing function unless `cond` holds: PF_CHECK(n > 0) << "n must be positive";
#define PF_CHECK(cond) \
  if (cond) {          \
  } else               \
    return ::pushflow::StatusBuilder() << ""

// Returns from the enclosing function if the expression yields an error status.
#define PF_RETURN_IF_ERROR(expr)                 \
  do {                                           \
    ::pushflow::Status pf_status_ = (expr);      \
    if (!pf_status_.ok()) return pf_status_;     \
  } while (0)

// Internal invariant: a failure is a bug in pushflow, never a user's mistake, so it aborts with the location.
#define PUSHFLOW_DEMAND(cond)                                                                       \
  do {                                                                                              \
    if (!(cond)) {                                                                                  \
      std::fprintf(stderr, "pushflow internal error: %s failed at %s:%d\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                                 \
    }                                                                                               \
  } while (0)
