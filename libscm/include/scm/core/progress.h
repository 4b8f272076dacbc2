// Progress reporting for long stages. Library code never prints: it calls the
// callback the caller passed in its options (a null callback is silent).
#pragma once

#include <functional>
#include <string>

namespace scm {

/// Called with a stage name and a fraction in [0, 1]; may be called often,
/// so a tool should rate-limit what it prints.
using ProgressCallback = std::function<void(const std::string& stage, double fraction)>;

inline void report(const ProgressCallback& cb, const std::string& stage, double fraction) {
  if (cb) cb(stage, fraction);
}

}  // namespace scm
