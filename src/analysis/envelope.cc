#include "analysis/envelope.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/files.h"

#include <unistd.h>

#include "engine/episode.h"
#include "engine/session.h"
#include "monitors/capture_region.h"
#include "plants/registry.h"
#include "store/store.h"
#include "store/trace.h"

namespace gaitproof {

// ---------------------------------------------------------------------------------------------
// One cell's search.

CellSearch::CellSearch(double guess_Ns, double max_Ns, double resolution_Ns, bool warm)
    : max_(max_Ns), res_(resolution_Ns), step_(warm ? 2.0 * resolution_Ns : 0.25 * max_Ns) {
  next_ = std::clamp(guess_Ns, resolution_Ns, max_Ns);
}

bool CellSearch::Resolved(double width) const {
  // One resolution, to within rounding: a bracket of two resolutions halves to exactly one, which
  // the subtraction of two impulses may leave a few ulps above it.
  return width <= res_ * (1.0 + 1e-9);
}

void CellSearch::AfterBracket() {
  if (Resolved(f_ - s_)) {
    // Converged: probe once, at 1.5 times the smallest fall, for a survived harder push.
    const double p = std::min(max_, 1.5 * f_);
    if (!std::isfinite(f_) || p <= f_ + res_) {
      done_ = true;
      return;
    }
    stage_ = Stage::kProbe;
    next_ = p;
    return;
  }
  stage_ = Stage::kBisect;
  next_ = 0.5 * (s_ + f_);
}

void CellSearch::Record(double J, bool survived, std::int64_t row) {
  evals_.push_back({J, survived, row});
  switch (stage_) {
    case Stage::kBracket:
      if (survived) {
        if (J < f_) s_ = std::max(s_, J);
        if (std::isfinite(f_)) {
          AfterBracket();
        } else if (J >= max_) {
          done_ = true;  // survived the largest impulse searched
        } else {
          next_ = std::min(max_, J + step_);
          step_ *= 2.0;
        }
      } else {
        f_ = std::min(f_, J);
        const bool have_survivor = std::any_of(evals_.begin(), evals_.end(), [&](const auto& e) { return e.survived && e.impulse_Ns < f_; });
        const double down = J - step_;
        if (Resolved(f_ - s_) || have_survivor || down <= s_ + res_) {
          AfterBracket();
        } else {
          next_ = down;
          step_ *= 2.0;
        }
      }
      return;
    case Stage::kBisect:
      if (survived) s_ = std::max(s_, J); else f_ = std::min(f_, J);
      AfterBracket();
      return;
    case Stage::kProbe:
      if (!survived) {
        done_ = true;
        return;
      }
      monotone_ = false;
      stage_ = Stage::kAbove;
      if (J >= max_) { done_ = true; return; }
      next_ = std::min(max_, 1.5 * J);
      return;
    case Stage::kAbove:
      if (!survived || --above_left_ == 0 || J >= max_) {
        done_ = true;
        return;
      }
      next_ = std::min(max_, 1.5 * J);
      return;
  }
}

void CellSearch::Fill(EnvelopeCell* cell) const {
  cell->impulse_max_Ns = s_;
  cell->impulse_fail_Ns = f_;
  cell->monotone = monotone_;
  cell->evaluations = evals_;
}

// ---------------------------------------------------------------------------------------------

namespace {

[[noreturn]] void Bad(const std::string& option, const std::string& what) {
  throw InputError("envelope: " + option + ": " + what);
}

std::size_t FirstPush(const Campaign& c) {
  for (std::size_t i = 0; i < c.faults.size(); ++i)
    if (c.faults[i].IsPush()) return i;
  throw InputError("envelope: campaign '" + c.name + "' has no push fault (faults: a push.* channel): nothing to search");
}

std::string Num(double v) {
  if (std::isinf(v)) return "inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// The capture-region prediction of one cell on the LIPM (see envelope.h): the push's effect
/// on the capture point with the pivot held during the pulse, added to the unpushed walk's
/// capture point at the push's end, tested against the monitor's box capture region.
double PredictCell(const Campaign& d, const Trace& tr, double t_exchange, double phase, double theta_rad,
                   double pulse_s, double max_Ns, int n_steps) {
  const RobotSpec& spec = d.robot.spec;
  const double w = std::sqrt(spec.gravity_mps2 / spec.com_height_m);
  const double m = spec.mass_kg;
  const double T = spec.gait.step_time_s;
  const double dt = d.controller.period_s;
  const double t_end = t_exchange + phase * T + pulse_s;
  const auto k = static_cast<std::size_t>(std::floor(t_end / dt + 1e-9));
  if (k >= tr.rows.size()) return std::numeric_limits<double>::quiet_NaN();
  const auto& row = tr.rows[k];
  auto col = [&](const char* name) { return row[tr.Column(name)]; };
  const Vec2 xi_k(col("cp_x"), col("cp_y"));
  const Vec2 p(col("x_offset"), col("y_offset"));  // the pivot commanded for this tick, {A}
  const Vec2 xi_end0 = p + (xi_k - p) * std::exp(w * (t_end - col("t")));
  const double gain = (std::exp(w * pulse_s) - 1.0) / (pulse_s * m * w * w);  // Δξ per N·s
  const Vec2 u_A = Rotate(-col("foot_yaw_W"), Vec2(std::cos(theta_rad), std::sin(theta_rad)));
  const Side support = col("lambda") > 0 ? Side::kRight : Side::kLeft;
  // The exchange that began the step the push ends in.
  double t_ex = t_exchange;
  const std::size_t c_step = tr.Column("step_count");
  for (std::size_t r = 1; r <= k; ++r)
    if (tr.rows[r][c_step] != tr.rows[r - 1][c_step] && tr.rows[r][0] > t_exchange + 0.5 * dt) t_ex = tr.rows[r][0];
  const BoxCaptureLimits limits = BoxCaptureLimits::FromSpec(spec);
  auto margin = [&](double J) {
    return BoxCaptureMargin(limits, support, n_steps, t_end - t_ex, xi_end0 + gain * J * u_A, w);
  };
  if (margin(0.0) < 0.0) return 0.0;
  if (margin(max_Ns) >= 0.0) return max_Ns;
  double lo = 0.0, hi = max_Ns;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (margin(mid) >= 0.0 ? lo : hi) = mid;
  }
  return lo;
}

/// The finest resolution, relative to the largest impulse searched: about 30 halvings.
constexpr double kMinRelativeResolution = 1e-9;

}  // namespace

Campaign EnvelopeCampaign(const Campaign& c, const EnvelopeOptions& o, std::size_t* push_fault) {
  if (o.directions < 1) Bad("--directions", "expected at least 1, got " + std::to_string(o.directions));
  if (o.phases < 1) Bad("--phases", "expected at least 1, got " + std::to_string(o.phases));
  if (!(o.resolution_Ns > 0.0) || !std::isfinite(o.resolution_Ns)) Bad("--resolution", "expected an impulse > 0 N·s");
  if (!(o.max_impulse_Ns >= 0.0) || !std::isfinite(o.max_impulse_Ns))
    Bad("--max-impulse", "expected an impulse > 0 N·s (or 0 for the default)");
  const std::size_t f0 = FirstPush(c);
  const FaultSpec& push = c.faults[f0];
  double pulse = 0.0;
  if (o.duration_s) {
    if (!(*o.duration_s > 0.0) || !std::isfinite(*o.duration_s)) Bad("--duration", "expected a pulse length > 0 s");
    pulse = *o.duration_s;
  } else if (push.push().pulse_s.Min() == push.push().pulse_s.Max()) {
    pulse = push.push().pulse_s.Min();
  } else {
    Bad("--duration", "the campaign's push duration (faults[" + std::to_string(f0) +
                          "].pulse_s) is not fixed: give the pulse length with --duration");
  }
  if (!(pulse <= c.duration_s))
    Bad("--duration", "expected a pulse length within the episode (the campaign's duration_s, " + Num(c.duration_s) +
                          " s), got " + Num(pulse) + " s");
  const double max_J = o.max_impulse_Ns > 0.0 ? o.max_impulse_Ns : c.robot.spec.mass_kg * 1.0;
  if (o.max_impulse_Ns > 0.0 && o.max_impulse_Ns <= o.resolution_Ns)
    Bad("--max-impulse", "expected more than the resolution (" + Num(o.resolution_Ns) + " N·s)");
  // The bisection halves a bracket of at most max_J until it is one resolution wide: a
  // resolution below what a double holds at max_J would never be reached.
  if (o.resolution_Ns < kMinRelativeResolution * max_J)
    Bad("--resolution", "expected at least " + Num(kMinRelativeResolution * max_J) + " N·s (1e-9 of the largest impulse, " +
                            Num(max_J) + " N·s), got " + Num(o.resolution_Ns) + " N·s");
  Campaign d = c;
  FaultSpec& spec = d.faults[f0];
  fault::Push& f = spec.push();
  f.force_N = Vec3Distribution{};
  f.magnitude_N.reset();
  f.elevation_deg.reset();
  f.impulse_envelope.reset();
  f.impulse_Ns = Distribution::Uniform(0.0, max_J);
  f.direction_deg = Distribution::Uniform(0.0, 360.0);
  f.pulse_s = Distribution::Fixed(pulse);
  spec.probability = 1.0;
  if (push_fault) *push_fault = f0;
  // Through the loader once more: the derived campaign is checked as any campaign is.
  return LoadResolvedCampaign(ResolvedJson(d), "envelope campaign derived from '" + c.name + "'");
}

nlohmann::json EnvelopeResult::OptionsJson() const {
  return {{"directions", options.directions},
          {"phases", options.phases},
          {"resolution_Ns", options.resolution_Ns},
          {"max_impulse_Ns", max_impulse_Ns},
          {"duration_s", duration_s}};
}

nlohmann::json EnvelopeResult::ToJson() const {
  nlohmann::json cells_j = nlohmann::json::array();
  auto fin = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  for (const EnvelopeCell& c : cells) {
    nlohmann::json ev = nlohmann::json::array();
    for (const auto& e : c.evaluations) ev.push_back({e.impulse_Ns, e.survived, e.row});
    cells_j.push_back({{"direction_deg", c.direction_deg},
                       {"phase", c.phase},
                       {"impulse_max_Ns", c.impulse_max_Ns},
                       {"impulse_fail_Ns", fin(c.impulse_fail_Ns)},
                       {"monotone", c.monotone},
                       {"episodes", c.evaluations.size()},
                       {"predicted_Ns", fin(c.predicted_Ns)},
                       {"evaluations", ev}});
  }
  return {{"directions", options.directions},
          {"phases", options.phases},
          {"resolution_Ns", options.resolution_Ns},
          {"max_impulse_Ns", max_impulse_Ns},
          {"duration_s", duration_s},
          {"episodes", episodes},
          {"wall_time_s", wall_time_s},
          {"evaluation_columns", {"impulse_Ns", "survived", "row"}},
          {"cells", cells_j}};
}

namespace {

/// The search's episodes: one push of fault f0 of the envelope campaign per episode.
struct EnvelopeSearch {
  const Campaign& d;
  std::size_t f0;
  double duration_s;
  std::string profile;
  ScenarioSession& session;

  /// The scenario of a push of impulse J along theta_deg at `phase` of the step.
  Scenario Push(double theta_deg, double phase, double J) const {
    Scenario s = session.EmptyScenario();
    PushOccurrence o;
    const double peak = PeakForForImpulse(J, duration_s, profile);
    o.values.force_W = PolarForce(peak, theta_deg * M_PI / 180.0, 0.0);
    o.values.duration_s = duration_s;
    o.values.profile = profile;
    o.start.kind = PushStart::Kind::kPhase;
    o.start.phase = phase;
    s.faults[f0].pushes = {o};
    return s;
  }
};

/// The unpushed walk (a zero impulse at phase 0), stored as the database's first row: it must
/// stand, and it locates the exchange the trigger fires at (returned; its trace in *trace).
double ReferenceWalk(const Campaign& c, const EnvelopeSearch& search, Trace* trace) {
  EpisodeRequest ref;
  ref.scenario = search.Push(0.0, 0.0, 0.0);
  ref.origin = {{"kind", "envelope"}, {"reference", true}};
  EpisodeRunner runner(search.d);
  const EpisodeResult ref_result = runner.Run(ref, trace);
  search.session.Run({*ref.scenario}, {ref.origin});
  if (ref_result.fell || ref_result.status != EpisodeStatus::kOk)
    throw RuntimeFailure("envelope: the unpushed walk of campaign '" + c.name + "' does not stand (" +
                         (ref_result.fell ? "falls at " + Num(*ref_result.t_fall_s) + " s" : std::string(StatusName(ref_result.status))) +
                         "): there is no envelope to search");
  const std::vector<PushRecord>& pushes = ref_result.params.pushes;
  if (pushes.empty())
    throw InputError("envelope: faults[" + std::to_string(search.f0) +
                     "]'s trigger never fires within the episode of campaign '" + c.name + "'");
  const double T = search.d.robot.spec.gait.step_time_s;
  return pushes[0].t_s - pushes[0].phase * T;
}

/// The cells of the envelope, with the capture-region prediction where the plant's dynamics
/// are the exact LIPM (NaN elsewhere).
void LayOutCells(const EnvelopeSearch& search, const EnvelopeOptions& options, const Trace& ref_trace,
                 double t_exchange, EnvelopeResult* res) {
  const Campaign& d = search.d;
  int n_steps = 8;
  for (const Requirement& r : d.requirements.set.requirements)
    if (r.monitor == "capture_point_bounded") n_steps = r.params.Get<CaptureRegionParameters>().capture_steps;
  const PlantRegistration* plant = BuiltinPlants().Find(d.plant);
  const bool predict = plant && plant->exact_lipm_dynamics;
  const int nd = options.directions, np = options.phases;
  res->cells.resize(static_cast<std::size_t>(nd * np));
  for (int j = 0; j < np; ++j)
    for (int i = 0; i < nd; ++i) {
      EnvelopeCell& cell = res->cells[static_cast<std::size_t>(j * nd + i)];
      cell.direction_deg = 360.0 * i / nd;
      cell.phase = static_cast<double>(j) / np;
      if (predict)
        cell.predicted_Ns = PredictCell(d, ref_trace, t_exchange, cell.phase, cell.direction_deg * M_PI / 180.0,
                                        res->duration_s, res->max_impulse_Ns, n_steps);
    }
}

/// One chain per phase over the directions; every chain contributes one episode per batch.
struct Chain {
  int phase;
  int dir{0};
  std::optional<CellSearch> search;
  std::vector<double> found;  // boundaries of the cells done, in direction order
};

/// Runs one batch: the next episode of every chain still searching, each recorded in its cell's
/// search (a finished cell filled, its chain moved to the next direction). Returns the cells
/// finished, or -1 when no chain was left to run.
std::int64_t RunChainBatch(const EnvelopeSearch& search, const EnvelopeOptions& options, std::vector<Chain>* chains,
                           EnvelopeResult* res) {
  const int nd = options.directions;
  std::vector<Scenario> batch;
  std::vector<nlohmann::json> origins;
  std::vector<std::size_t> who;
  for (std::size_t k = 0; k < chains->size(); ++k) {
    Chain& ch = (*chains)[k];
    if (!ch.search) continue;
    const EnvelopeCell& cell = res->cells[static_cast<std::size_t>(ch.phase * nd + ch.dir)];
    const double J = ch.search->next();
    batch.push_back(search.Push(cell.direction_deg, cell.phase, J));
    origins.push_back({{"kind", "envelope"},
                       {"direction_deg", cell.direction_deg},
                       {"phase", cell.phase},
                       {"impulse_Ns", J},
                       {"cell", ch.phase * nd + ch.dir}});
    who.push_back(k);
  }
  if (batch.empty()) return -1;
  std::int64_t done = 0;
  const std::vector<EpisodeResult> results = search.session.Run(batch, origins);
  for (std::size_t b = 0; b < results.size(); ++b) {
    Chain& ch = (*chains)[who[b]];
    const bool survived = !results[b].fell && results[b].status == EpisodeStatus::kOk;
    ch.search->Record(origins[b]["impulse_Ns"].get<double>(), survived, results[b].index);
    if (!ch.search->done()) continue;
    EnvelopeCell& cell = res->cells[static_cast<std::size_t>(ch.phase * nd + ch.dir)];
    ch.search->Fill(&cell);
    ++done;
    ch.found.push_back(std::isfinite(cell.impulse_fail_Ns) ? 0.5 * (cell.impulse_max_Ns + cell.impulse_fail_Ns)
                                                           : res->max_impulse_Ns);
    if (++ch.dir >= nd) {
      ch.search.reset();
      continue;
    }
    // Warm start: the boundary extrapolated linearly from the two previous directions.
    const std::size_t n = ch.found.size();
    const double guess = n >= 2 ? 2.0 * ch.found[n - 1] - ch.found[n - 2] : ch.found[n - 1];
    ch.search.emplace(guess, res->max_impulse_Ns, options.resolution_Ns, true);
  }
  return done;
}

/// envelope.csv, envelope.json and the database's run_info "envelope" of a finished search.
void WriteEnvelopeFiles(const EnvelopeResult& res, ResultStore* store) {
  std::ostringstream csv;
  csv << "direction_deg,phase,impulse_max_Ns,impulse_fail_Ns,episodes,monotone\n";
  for (const EnvelopeCell& cell : res.cells)
    csv << Num(cell.direction_deg) << ',' << Num(cell.phase) << ',' << Num(cell.impulse_max_Ns) << ','
        << Num(cell.impulse_fail_Ns) << ',' << cell.evaluations.size() << ',' << (cell.monotone ? "true" : "false")
        << '\n';
  WriteFileAtomically(res.csv_path, csv.str());
  const nlohmann::json j = res.ToJson();
  WriteFileAtomically(res.json_path, j.dump(1) + "\n");
  store->SetInfo("envelope", j);
  store->MarkComplete();
}

}  // namespace

EnvelopeResult RunEnvelope(const Campaign& c, const EnvelopeOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::size_t f0 = 0;
  const Campaign d = EnvelopeCampaign(c, options, &f0);
  if (options.run.out_dir.empty()) Bad("--out", "expected an output folder");
  EnvelopeResult res;
  res.options = options;
  res.duration_s = d.faults[f0].push().pulse_s.Min();
  res.max_impulse_Ns = d.faults[f0].push().impulse_Ns->Max();
  res.db_path = (std::filesystem::path(options.run.out_dir) / "results.db").string();
  res.csv_path = (std::filesystem::path(options.run.out_dir) / "envelope.csv").string();
  res.json_path = (std::filesystem::path(options.run.out_dir) / "envelope.json").string();
  if (!options.run.resume && std::filesystem::exists(res.db_path))
    throw InputError(res.db_path + ": results database already exists; give a new --out folder, or continue it with --resume");
  std::filesystem::create_directories(options.run.out_dir);

  ScenarioSession session(d, SessionOptionsFor(options.run, res.db_path, "envelope",
                                               {{"envelope_options", res.OptionsJson()}}));
  const EnvelopeSearch search{d, f0, res.duration_s, d.faults[f0].push().profile, session};
  Trace ref_trace;
  const double t_exchange = ReferenceWalk(c, search, &ref_trace);
  LayOutCells(search, options, ref_trace, t_exchange, &res);

  const int nd = options.directions, np = options.phases;
  std::vector<Chain> chains;
  for (int j = 0; j < np; ++j) {
    Chain ch{j, 0, std::nullopt, {}};
    const EnvelopeCell& first = res.cells[static_cast<std::size_t>(j * nd)];
    const bool warm = std::isfinite(first.predicted_Ns);
    ch.search.emplace(warm ? first.predicted_Ns : 0.5 * res.max_impulse_Ns, res.max_impulse_Ns, options.resolution_Ns, warm);
    chains.push_back(std::move(ch));
  }
  const std::int64_t total_cells = nd * np;
  std::int64_t cells_done = 0;
  const bool tty = isatty(STDERR_FILENO) != 0;
  std::int64_t last_decile = 0;
  auto progress = [&] {
    if (!options.run.progress) return;
    const std::int64_t decile = total_cells > 0 ? cells_done * 10 / total_cells : 10;
    if (!tty && decile <= last_decile) return;
    last_decile = decile;
    std::fprintf(stderr, tty ? "\renvelope: %lld/%lld cells, %lld episodes   " : "envelope: %lld/%lld cells, %lld episodes\n",
                 static_cast<long long>(cells_done), static_cast<long long>(total_cells),
                 static_cast<long long>(session.store()->Count()));
    std::fflush(stderr);
  };
  for (;;) {
    const std::int64_t done = RunChainBatch(search, options, &chains, &res);
    if (done < 0) break;
    cells_done += done;
    progress();
    if (StopRequested(options.run, session.store()->Count())) {
      if (options.run.progress && tty) std::fputc('\n', stderr);
      res.interrupted = true;
      res.episodes = session.store()->Count();
      res.resumed_episodes = session.resumed_episodes();
      res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return res;
    }
  }
  if (options.run.progress && tty) std::fputc('\n', stderr);
  res.episodes = session.store()->Count();
  res.resumed_episodes = session.resumed_episodes();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteEnvelopeFiles(res, session.mutable_store());
  return res;
}

}  // namespace gaitproof
