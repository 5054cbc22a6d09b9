// Fuzz target: the results database reader (open read-only, manifest, every row with its
// scenario), as status, export, report and replay read it.
#include <filesystem>

#include "fuzz_util.h"
#include "store/store.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gaitproof::fuzzing::WriteInput(data, size, "input.db");
  std::error_code ec;
  for (const char* suffix : {"-wal", "-shm", "-journal"}) std::filesystem::remove(path + suffix, ec);
  return gaitproof::fuzzing::Expect([&] {
    auto store = gaitproof::ResultStore::Open(path, true);
    (void)store->ReadManifest();
    (void)store->Totals();
    store->ForEach([](const gaitproof::EpisodeResult&) {}, true);
  });
}
