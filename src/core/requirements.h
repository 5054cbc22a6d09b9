#pragma once
/// Requirement sets (spec/requirements/*.yaml): what "correct" means, as data. Each
/// requirement ties a monitor kind to an id, its parameters and the failure probability a
/// certification run must bound at the set's one-sided confidence.
#include <map>
#include <memory>
#include <typeinfo>
#include <string>
#include <vector>

#include "core/config.h"

namespace gaitproof {

/// One monitor kind's parameter block, type-erased: the parameter struct a monitor declares in
/// its own files (monitors/<kind>.h) with a Visit of its keys, registered by the monitor's
/// registration line (monitors/registry.h). Every requirement carries every registered block,
/// so that its keys are read (range-checked) and written with the requirement's own.
class ParameterBlock {
 public:
  virtual ~ParameterBlock() = default;
  virtual std::unique_ptr<ParameterBlock> Clone() const = 0;
  virtual void Load(YamlLoader& a) = 0;
  virtual void Write(JsonWriter& a) = 0;
  virtual const std::type_info& Type() const = 0;
  virtual void* Data() = 0;
};

template <class P>
class ParameterBlockOf final : public ParameterBlock {
 public:
  std::unique_ptr<ParameterBlock> Clone() const override { return std::make_unique<ParameterBlockOf>(*this); }
  void Load(YamlLoader& a) override { value_.Visit(a); }
  void Write(JsonWriter& a) override { value_.Visit(a); }
  const std::type_info& Type() const override { return typeid(P); }
  void* Data() override { return &value_; }

 private:
  P value_{};
};

/// The registered blocks, in registration order, as factories of a default block.
using ParameterBlockFactory = std::unique_ptr<ParameterBlock> (*)();
/// Installed by the monitor registry (monitors/registry.cc) when it is linked; without it a
/// requirement has no monitor parameters.
void SetParameterBlockSource(const std::vector<ParameterBlockFactory>& (*source)());

/// A requirement's monitor parameters: one block per registered parameter struct.
class MonitorParameters {
 public:
  MonitorParameters();
  MonitorParameters(const MonitorParameters& o);
  MonitorParameters& operator=(const MonitorParameters& o);
  MonitorParameters(MonitorParameters&&) noexcept = default;
  MonitorParameters& operator=(MonitorParameters&&) noexcept = default;

  /// The block of parameter struct P (an internal error when P is not registered).
  template <class P>
  P& Get() {
    return *static_cast<P*>(Find(typeid(P)));
  }
  template <class P>
  const P& Get() const {
    return *static_cast<const P*>(const_cast<MonitorParameters*>(this)->Find(typeid(P)));
  }
  /// Every block's keys, in registration order.
  template <class A>
  void Visit(A& a) {
    for (auto& b : blocks_) {
      if constexpr (A::kLoading) {
        b->Load(a);
      } else {
        b->Write(a);
      }
    }
  }

 private:
  void* Find(const std::type_info& type);
  std::vector<std::unique_ptr<ParameterBlock>> blocks_;
};

struct Requirement {
  std::string id;                       ///< e.g. "ZMP-01"
  std::string monitor;                  ///< monitor kind (the monitor registry's, monitors/registry.h); "stl" for a formula
  std::string stl;                      ///< a formula (stl/stl.h, docs/requirements.md) instead of a monitor kind
  double char_scale{1.0};               ///< a formula's characteristic scale, in its unit (normalised margins only)
  double safety_margin_m{0.0};          ///< δ_safe subtracted from a distance margin
  double max_failure_probability{0.01}; ///< bound `certify` checks the Clopper-Pearson bound against
  std::string description;
  /// The monitor kinds' parameters (docs/monitors.md §2, §3), each kind's struct in its own
  /// files under monitors/; each monitor reads only those of its kind.
  MonitorParameters params;

  template <class A>
  void Visit(A& a) {
    a.Required("id", id);
    if constexpr (A::kLoading) {
      // Either a registered monitor kind (monitors/registry.h CheckMonitorKinds) or a formula.
      a.Field("monitor", monitor);
      a.Field("stl", stl);
      if (stl.empty() && monitor.empty())
        a.node().Fail("missing required key 'monitor' (a monitor kind) or 'stl' (a formula)");
      if (!stl.empty() && monitor.empty()) monitor = "stl";
      if (!stl.empty() && monitor != "stl")
        a.node().Child("stl").Fail("expected either 'monitor' or 'stl' in one requirement, got both");
      if (a.Seen("stl") && a.node().node()["stl"] && stl.empty()) a.node().Child("stl").Fail("expected a non-empty formula");
      if (monitor == "stl" && stl.empty()) a.node().Child("monitor").Fail("expected a monitor kind; a formula is given as 'stl: ...'");
    } else {
      a.Required("monitor", monitor);
      if (!stl.empty()) a.Field("stl", stl);
    }
    if constexpr (A::kLoading) {
      if (!stl.empty()) a.Field("char_scale", char_scale, Range::Positive());
    } else if (!stl.empty()) {
      a.Field("char_scale", char_scale);
    }
    a.Field("safety_margin_m", safety_margin_m, Range::NonNegative());
    a.Field("max_failure_probability", max_failure_probability, Range::Closed(0.0, 1.0));
    a.Field("description", description);
    params.Visit(a);
  }
};

/// Named constants a formula may use in place of a number (`constants: {zmp_tol_s: 0.1}`).
struct NamedConstants {
  std::map<std::string, double> values;
  void Load(const ConfigNode& n);
  nlohmann::json ToJson() const;
};

struct RequirementSet {
  double confidence{0.95};              ///< one-sided confidence of certification bounds
  NamedConstants constants;             ///< for formulas; written only when there are some
  std::vector<Requirement> requirements;

  template <class A>
  void Visit(A& a) {
    a.Field("confidence", confidence, Range::Open(0.0, 1.0));
    if constexpr (A::kLoading) {
      a.Field("constants", constants);
    } else if (!constants.values.empty()) {
      a.Field("constants", constants);
    }
    a.Required("requirements", requirements);
  }
  /// Checks ids are unique and the set is not empty; throws InputError naming `origin`.
  void Validate(const std::string& origin) const;
};

RequirementSet LoadRequirementSet(const std::string& file);

}  // namespace gaitproof
