// Errors that bad data can cause. Programmer mistakes are asserts; anything a
// file or a user option can trigger is an scm::Error with a code from this
// small set, so that tools can map each to its own exit code.
#pragma once

#include <stdexcept>
#include <string>

namespace scm {

enum class ErrorCode {
  Io,               ///< file missing, unreadable, unwritable or of unknown format
  InvalidGeometry,  ///< NaN/Inf coordinates, degenerate triangles the method cannot use
  InvalidTopology,  ///< not a single manifold oriented triangle disk (or what the stage needs)
  InvalidArgument,  ///< an option outside its documented range
  NumericalFailure  ///< a solver did not converge or produced an invalid result
};

const char* to_string(ErrorCode code);

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace scm
