// Internal. How the parts of the .scm reader report a fault in the bytes:
// an exception with the fault's class (ScmDecodeError), which
// ScmDecoder::feed turns into its Failed status. Nothing the reader throws
// for bad bytes leaves the library.
#pragma once

#include "scm/format/scm_decode.h"

#include <stdexcept>
#include <string>

namespace scm {

class ScmDecodeFailure : public std::runtime_error {
 public:
  ScmDecodeFailure(ScmDecodeError code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ScmDecodeError code() const { return code_; }

 private:
  ScmDecodeError code_;
};

[[noreturn]] inline void decode_failure(ScmDecodeError code, const std::string& message) {
  throw ScmDecodeFailure(code, message);
}

}  // namespace scm
