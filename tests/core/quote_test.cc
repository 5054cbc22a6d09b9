// Input quoted in error messages (core/quote.h): bounded, nothing invisible.
#include <catch2/catch.hpp>

#include <string>

#include "core/quote.h"

TEST_CASE("QuoteInput quotes at most 80 characters, says the full length and shows control characters") {
  using gaitproof::QuoteInput;
  CHECK(QuoteInput("abc") == "'abc'");
  CHECK(QuoteInput("") == "''");
  CHECK(QuoteInput("time_s\r") == "'time_s\\r'");
  CHECK(QuoteInput("a\tb\nc") == "'a\\tb\\nc'");
  CHECK(QuoteInput(std::string("x\0y", 3)) == "'x\\x00y'");
  const std::string big(1u << 20, '7');
  const std::string q = QuoteInput(big);
  CHECK(q == "'" + std::string(80, '7') + "'... (1048576 bytes)");
  CHECK(QuoteInput(std::string(80, 'a')) == "'" + std::string(80, 'a') + "'");
}
