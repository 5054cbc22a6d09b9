#pragma once
// Conversions between the public API's types (include/gaitproof/gaitproof.h) and the engine's,
// and the translation of the engine's errors into the API's. Private to src/api.
#include <string>
#include <vector>

#include "engine/scenario.h"
#include "gaitproof/gaitproof.h"
#include "store/result.h"
#include "store/trace.h"

namespace gaitproof::api::detail {

namespace eng = ::gaitproof;

/// Runs `f`, rethrowing the engine's errors as the API's (the message kept).
template <class F>
auto Translated(F f) -> decltype(f()) {
  try {
    return f();
  } catch (const eng::InputError& e) {
    throw InputError(e.what());
  } catch (const eng::RuntimeFailure& e) {
    throw RuntimeFailure(e.what());
  }
}

eng::Scenario ToEngine(const Scenario& s);
Scenario FromEngine(const eng::Scenario& s);
FaultBox FromEngine(const eng::FaultBox& b);
/// Every field of the record's export line; `where` names the record in errors (its stored
/// scenario is parsed).
EpisodeOutcome FromEngine(const eng::EpisodeResult& r, const std::string& where = "episode");
std::vector<EpisodeOutcome> FromEngine(const std::vector<eng::EpisodeResult>& results);
Trace FromEngine(const eng::Trace& t);
eng::Trace ToEngine(const Trace& t);

}  // namespace gaitproof::api::detail
