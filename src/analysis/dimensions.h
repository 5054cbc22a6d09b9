#pragma once
/// The coordinates a search or an estimate chooses: the campaign's random fault values, one per
/// push occurrence and parameter (and per channel-fault value), each with the support and the
/// distribution the campaign gives it (docs/search.md, docs/estimate.md).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/campaign.h"
#include "engine/scenario.h"

namespace gaitproof {

/// One coordinate of the decision vector.
struct SearchDimension {
  std::size_t fault{0};
  std::int64_t occurrence{-1};   ///< push occurrence, -1 for a channel fault's value
  std::size_t range{0};          ///< index into FaultBox::ranges; ranges.size() = the phase
  ParameterRange r;
};

/// The dimensions of the campaign's box (non-fixed ranges), `occurrences[i]` occurrences of
/// push fault i. A range with an infinite bound (an untruncated normal) is a dimension only
/// with `include_unbounded` (an estimate draws from it; a search cannot span it). Throws
/// InputError, prefixed with `command`, if there is none (nothing to search).
std::vector<SearchDimension> SearchDimensions(const Campaign& c, const std::vector<std::int64_t>& occurrences,
                                              bool search_timing, bool include_unbounded = false,
                                              const std::string& command = "falsify");

/// The scenario of the unit-box point `u` (one coordinate per dimension, each in [0, 1],
/// linear over the range; a choice range takes the nearest choice).
Scenario ScenarioAt(const Campaign& c, const std::vector<SearchDimension>& dims,
                    const std::vector<std::int64_t>& occurrences, const std::vector<double>& u,
                    const NoiseKey& noise);

/// The scenario whose dimension d takes the value `values[d]` (in the range's unit); every
/// other value at its range's fixed value (or low end).
Scenario ScenarioWithValues(const Campaign& c, const std::vector<SearchDimension>& dims,
                            const std::vector<std::int64_t>& occurrences, const std::vector<double>& values,
                            const NoiseKey& noise);

/// How many times each push fault's trigger fires in an unpushed walk of the campaign (one
/// episode, noise key (seed, 0)): the occurrences a search or an estimate chooses values for.
std::vector<std::int64_t> PushOccurrencesUnpushed(const Campaign& c);

/// The total impulse of a scenario's pushes [N·s].
double TotalImpulse(const Scenario& s);

}  // namespace gaitproof
