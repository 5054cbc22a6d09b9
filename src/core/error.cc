#include "core/error.h"

namespace gaitproof::internal {

void ThrowCheckFailure(const char* condition, const char* file, int line,
                       const std::string& message) {
  std::ostringstream os;
  os << "internal check failed: " << condition << " at " << file << ":" << line;
  if (!message.empty()) os << ": " << message;
  throw RuntimeFailure(os.str());
}

}  // namespace gaitproof::internal
