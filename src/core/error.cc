#include "core/error.h"

#include <cstdio>

#include "core/quote.h"

namespace gaitproof {

std::string QuoteInput(const std::string& text) {
  std::string out = "'";
  std::size_t shown = 0;
  for (const char ch : text) {
    if (shown == kMaxQuotedChars) break;
    ++shown;
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '\r') {
      out += "\\r";
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += ch;
    }
  }
  out += "'";
  if (shown < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace gaitproof

namespace gaitproof::internal {

void ThrowCheckFailure(const char* condition, const char* file, int line,
                       const std::string& message) {
  std::ostringstream os;
  os << "internal check failed: " << condition << " at " << file << ":" << line;
  if (!message.empty()) os << ": " << message;
  throw RuntimeFailure(os.str());
}

}  // namespace gaitproof::internal
