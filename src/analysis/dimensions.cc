#include "analysis/dimensions.h"

#include <algorithm>
#include <cmath>

#include "engine/episode.h"
#include "engine/faults.h"

namespace gaitproof {

namespace {

double Snap(const ParameterRange& r, double u) {
  const double v = r.lo + std::clamp(u, 0.0, 1.0) * (r.hi - r.lo);
  if (r.choices.empty()) return v;
  double best = r.choices.front();
  for (double c : r.choices)
    if (std::abs(c - v) < std::abs(best - v)) best = c;
  return best;
}


}  // namespace

std::vector<SearchDimension> SearchDimensions(const Campaign& c, const std::vector<std::int64_t>& occurrences,
                                              bool search_timing, bool include_unbounded, const std::string& command) {
  const std::vector<FaultBox> box = SearchBox(c);
  std::vector<SearchDimension> dims;
  for (std::size_t i = 0; i < box.size(); ++i) {
    const FaultBox& b = box[i];
    auto searchable = [&](const ParameterRange& r) {
      return r.lo < r.hi && (include_unbounded || (std::isfinite(r.lo) && std::isfinite(r.hi)));
    };
    if (b.push) {
      const std::int64_t k_max = i < occurrences.size() ? occurrences[i] : 0;
      for (std::int64_t k = 0; k < k_max; ++k) {
        for (std::size_t j = 0; j < b.ranges.size(); ++j)
          if (searchable(b.ranges[j])) {
            SearchDimension d{i, k, j, b.ranges[j]};
            d.r.key = "faults[" + std::to_string(i) + "].pushes[" + std::to_string(k) + "]" +
                      b.ranges[j].key.substr(b.ranges[j].key.find("].pushes[k]") + 11);
            dims.push_back(std::move(d));
          }
        if (search_timing) {
          ParameterRange ph;
          ph.key = "faults[" + std::to_string(i) + "].pushes[" + std::to_string(k) + "].start.phase";
          ph.lo = 0.0;
          ph.hi = 0.999;
          ph.unit = "1";
          dims.push_back({i, k, b.ranges.size(), ph});
        }
      }
    } else {
      for (std::size_t j = 0; j < b.ranges.size(); ++j)
        if (searchable(b.ranges[j])) dims.push_back({i, -1, j, b.ranges[j]});
    }
  }
  if (dims.empty())
    throw InputError(command + ": campaign '" + c.name +
                     "' has no searchable parameter: every fault value is fixed (give a fault a distribution, or --search-timing)");
  return dims;
}

Scenario ScenarioAt(const Campaign& c, const std::vector<SearchDimension>& dims,
                    const std::vector<std::int64_t>& occurrences, const std::vector<double>& u, const NoiseKey& noise) {
  std::vector<double> values(dims.size());
  for (std::size_t d = 0; d < dims.size(); ++d) values[d] = Snap(dims[d].r, u[d]);
  return ScenarioWithValues(c, dims, occurrences, values, noise);
}

Scenario ScenarioWithValues(const Campaign& c, const std::vector<SearchDimension>& dims,
                            const std::vector<std::int64_t>& occurrences, const std::vector<double>& values,
                            const NoiseKey& noise) {
  const std::vector<FaultBox> box = SearchBox(c);
  // Every value at its range's low end (a fixed value is its only value), then the searched ones.
  std::vector<std::vector<std::vector<double>>> push_vals(box.size());
  std::vector<std::vector<double>> phase(box.size());
  Scenario s;
  s.noise = noise;
  s.faults.resize(box.size());
  for (std::size_t i = 0; i < box.size(); ++i) {
    s.faults[i].present = c.faults[i].probability > 0.0;
    if (box[i].push) {
      const std::int64_t K = i < occurrences.size() ? occurrences[i] : 0;
      push_vals[i].assign(static_cast<std::size_t>(K), {});
      phase[i].assign(static_cast<std::size_t>(K), -1.0);
      for (auto& v : push_vals[i])
        for (const auto& r : box[i].ranges) v.push_back(r.choices.empty() ? r.lo : r.choices.front());
    } else if (s.faults[i].present) {
      for (const auto& r : box[i].ranges) s.faults[i].value.push_back(r.choices.empty() ? (std::isfinite(r.lo) ? r.lo : 0.0) : r.choices.front());
    }
  }
  for (std::size_t d = 0; d < dims.size(); ++d) {
    const SearchDimension& dim = dims[d];
    const double v = values[d];
    if (dim.occurrence < 0) {
      s.faults[dim.fault].value[dim.range] = v;
    } else if (dim.range == box[dim.fault].ranges.size()) {
      phase[dim.fault][static_cast<std::size_t>(dim.occurrence)] = v;
    } else {
      push_vals[dim.fault][static_cast<std::size_t>(dim.occurrence)][dim.range] = v;
    }
  }
  for (std::size_t i = 0; i < box.size(); ++i) {
    if (!box[i].push || !s.faults[i].present) continue;
    const fault::Push& f = c.faults[i].push();
    for (std::size_t k = 0; k < push_vals[i].size(); ++k) {
      const std::vector<double>& v = push_vals[i][k];
      PushOccurrence o;
      o.values.profile = f.profile;
      o.values.duration_s = v.back();
      if (box[i].push_form == "polar") {
        const double m = v[0];
        const double peak = f.ByImpulse() ? PeakForForImpulse(m, o.values.duration_s, f.profile) : m;
        o.values.force_W = PolarForce(peak, v[1] * M_PI / 180.0, v[2] * M_PI / 180.0);
      } else {
        o.values.force_W = Vec3(v[0], v[1], v[2]);
      }
      if (phase[i][k] >= 0.0) {
        o.start.kind = PushStart::Kind::kPhase;
        o.start.phase = phase[i][k];
      }
      s.faults[i].pushes.push_back(o);
    }
  }
  return s;
}


std::vector<std::int64_t> PushOccurrencesUnpushed(const Campaign& c) {
  // How many occurrences each push fault's trigger fires in an unpushed walk.
  std::vector<std::int64_t> occurrences(c.faults.size(), 0);
  Scenario probe;
  probe.noise = {c.seed, 0};
  probe.faults.resize(c.faults.size());
  const std::vector<FaultBox> box = SearchBox(c);
  for (std::size_t i = 0; i < c.faults.size(); ++i) {
    probe.faults[i].present = c.faults[i].probability > 0.0;
    if (!probe.faults[i].present) continue;
    if (box[i].push) {
      PushOccurrence zero;
      zero.values.duration_s = std::max(c.faults[i].push().pulse_s.Min(), 1e-3);
      zero.values.profile = c.faults[i].push().profile;
      probe.faults[i].pushes.assign(4096, zero);
    } else {
      for (const auto& r : box[i].ranges) probe.faults[i].value.push_back(r.choices.empty() ? (std::isfinite(r.lo) ? r.lo : 0.0) : r.choices.front());
    }
  }
  EpisodeRequest q;
  q.scenario = probe;
  const EpisodeResult r = EpisodeRunner(c).Run(q);
  for (const PushRecord& p : r.params.pushes) ++occurrences[p.fault];
  return occurrences;
}

double TotalImpulse(const Scenario& s) {
  double J = 0.0;
  for (const auto& f : s.faults)
    for (const auto& p : f.pushes) J += PushImpulse(p.values);
  return J;
}

}  // namespace gaitproof
