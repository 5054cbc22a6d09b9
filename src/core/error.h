#pragma once
/// Errors at the boundary of gaitproof.
///
/// * InputError: bad user input (campaign, spec, requirement file, URDF, command line). The CLI
///   maps it to exit code 2. Its message names the file, the key and what was expected.
/// * RuntimeFailure: a failure while running (I/O, database, an internal invariant). Exit code 3.
///
/// Numerical failure inside a plant is *not* an exception: it is a typed SolverStatus recorded
/// in the episode result (one bad episode never takes a campaign down).
#include <sstream>
#include <stdexcept>
#include <string>

namespace gaitproof {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace internal {
[[noreturn]] void ThrowCheckFailure(const char* condition, const char* file, int line,
                                    const std::string& message);
}  // namespace internal

}  // namespace gaitproof

/// Always-on invariant check (also in Release). Throws RuntimeFailure naming the condition.
#define GP_CHECK(cond, msg)                                                              \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::ostringstream gp_check_os_;                                                   \
      gp_check_os_ << msg;                                                               \
      ::gaitproof::internal::ThrowCheckFailure(#cond, __FILE__, __LINE__, gp_check_os_.str()); \
    }                                                                                    \
  } while (0)
