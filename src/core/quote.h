#pragma once
/// Input quoted in an error message, bounded: an error never repeats its input whole.
#include <cstddef>
#include <string>

namespace gaitproof {

/// The most characters of input an error message quotes (QuoteInput).
constexpr std::size_t kMaxQuotedChars = 80;

/// `text` as an error message quotes input: in single quotes, control characters written as
/// escapes (\r, \n, \t, \xHH) so that nothing in it is invisible, and cut after
/// kMaxQuotedChars characters with the input's full length said ("... (N bytes)").
std::string QuoteInput(const std::string& text);

}  // namespace gaitproof
