// How the tools that read .scm files (scm-info, scm-extract-lod) turn what
// read_scm found into an exit code and a message: one per class of
// ScmDecodeError, beside the codes of cli_common.h.
#pragma once

#include "cli_common.h"

#include "scm/format/scm_decode.h"

#include <string>

namespace scm::cli {

/// A .scm file that ends before END: its complete levels are valid.
constexpr int kScmTruncated = 7;
/// A .scm file of a version or with a feature this build does not read.
constexpr int kScmUnsupported = 8;

/// 0 complete; 7 truncated; 8 unsupported version or feature; 4 any other
/// fault (bad magic, header, chunk, limits, hierarchy, values, trailing bytes).
inline int exit_code_for(const ScmFile& f) {
  if (f.status == ScmDecoder::Status::Complete) return kOk;
  switch (f.error_code) {
    case ScmDecodeError::None:
    case ScmDecodeError::Truncated: return kScmTruncated;
    case ScmDecodeError::UnsupportedVersion:
    case ScmDecodeError::Unsupported: return kScmUnsupported;
    default: return kInputInvalid;
  }
}

/// The fault's class in words, and what to do about it, for a message:
/// "corrupt (...)" then the decoder's own account.
inline std::string decode_fault(const ScmFile& f) {
  const char* what = "invalid";
  switch (f.error_code) {
    case ScmDecodeError::BadMagic: what = "not a .scm file"; break;
    case ScmDecodeError::UnsupportedVersion: what = "unsupported version (a newer libscm may read it)"; break;
    case ScmDecodeError::Unsupported: what = "unsupported feature"; break;
    case ScmDecodeError::BadHeader: what = "bad header"; break;
    case ScmDecodeError::CorruptChunk:
      what = "corrupt (damaged in transfer or storage: fetch or write it again)";
      break;
    case ScmDecodeError::None:
    case ScmDecodeError::Truncated: return f.error;  // "truncated: ..."
    case ScmDecodeError::LimitExceeded: what = "beyond the reader's limits"; break;
    case ScmDecodeError::MalformedHierarchy: what = "malformed hierarchy"; break;
    case ScmDecodeError::InvalidValue: what = "invalid value"; break;
    case ScmDecodeError::TrailingBytes: what = "bytes after its END chunk"; break;
    case ScmDecodeError::Spent: break;
  }
  return std::string(what) + ": " + f.error;
}

}  // namespace scm::cli
