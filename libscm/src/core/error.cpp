#include "scm/core/error.h"

namespace scm {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::Io: return "I/O error";
    case ErrorCode::InvalidGeometry: return "invalid geometry";
    case ErrorCode::InvalidTopology: return "invalid topology";
    case ErrorCode::InvalidArgument: return "invalid argument";
    case ErrorCode::NumericalFailure: return "numerical failure";
  }
  return "error";
}

}  // namespace scm
