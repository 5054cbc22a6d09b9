// Fuzz target: the option parsing of every command (src/cli/options.h, src/cli/commands.h).
// The input is an argument vector, one argument per line; it is parsed by the command line's
// own app, stopped once every option is parsed and checked, so no command runs. The contract:
// a bad vector is a CLI11 parse error (exit 2 from the command line) or an InputError; nothing
// else escapes, and nothing crashes.
#include <cstdint>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "fuzz_util.h"

namespace {

/// Thrown once every option is parsed and checked, before any command's callback runs (the
/// callbacks also own what the options write into, so they stay registered).
struct ParsedOnly {};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args = {"gaitproof"};
  std::string current;
  for (std::size_t i = 0; i < size && args.size() < 64; ++i) {
    const char ch = static_cast<char>(data[i]);
    if (ch == '\n') {
      args.push_back(current);
      current.clear();
    } else if (ch != '\0') {
      current.push_back(ch);
    }
  }
  if (args.size() < 64) args.push_back(current);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  CLI::App app{"gaitproof"};
  int exit_code = 0;
  const auto state = gaitproof::cli::RegisterAllCommands(app, exit_code);
  app.parse_complete_callback([] { throw ParsedOnly{}; });
  return gaitproof::fuzzing::Expect([&] {
    try {
      app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ParseError&) {
    } catch (const ParsedOnly&) {
    }
  });
}
