#pragma once
/// What a plant tells the rest of gaitproof about itself: its name, how to make it, its option
/// section of a campaign (e.g. `lipm:`), its section of the robot spec (e.g. `multibody:`) and
/// its provenance entries (library versions). Each plant folder fills one PlantRegistration in
/// its own registration function (plants/<name>/registration.cc); plants/CMakeLists.txt lists
/// the folders once and generates the call list (plants/registry.h). Core knows none of the
/// plants' types: option sections are held opaquely (PlantOptions), robot spec sections as the
/// YAML they were read from (RobotSpec::plant_sections).
///
/// Which sections are whose is also known without linking any plant: each folder's
/// gaitproof_register_plant call (cmake/plants.cmake) names them, and the generated table
/// BuiltinPlantSections() lists them (library gaitproof_plant_sections), for code that reads
/// configurations but runs no plant (the report). The registrations are checked against it.
#include <functional>
#include <memory>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "core/plant.h"
#include "core/robot_spec.h"

namespace gaitproof {

/// One plant's option section of a campaign, held opaquely (value semantics: copies are deep).
/// The section's type T provides Visit (or Load/ToJson) and `void Validate(const std::string&
/// origin) const`.
class PlantOptions {
 public:
  PlantOptions() = default;
  template <class T>
  static PlantOptions Of(T value) {
    PlantOptions o;
    o.value_ = std::make_unique<Typed<T>>(std::move(value));
    return o;
  }
  PlantOptions(const PlantOptions& o) : value_(o.value_ ? o.value_->Clone() : nullptr) {}
  PlantOptions& operator=(const PlantOptions& o) {
    value_ = o.value_ ? o.value_->Clone() : nullptr;
    return *this;
  }
  PlantOptions(PlantOptions&&) noexcept = default;
  PlantOptions& operator=(PlantOptions&&) noexcept = default;

  bool empty() const { return value_ == nullptr; }
  /// The value as T; GP_CHECK-fails for another type.
  template <class T>
  const T& Get() const {
    GP_CHECK(value_ && value_->Type() == typeid(T), "plant options: not of the requested type");
    return static_cast<const Typed<T>*>(value_.get())->value;
  }
  template <class T>
  T& Get() {
    GP_CHECK(value_ && value_->Type() == typeid(T), "plant options: not of the requested type");
    return static_cast<Typed<T>*>(value_.get())->value;
  }
  template <class T>
  bool Holds() const {
    return value_ && value_->Type() == typeid(T);
  }

  // The config archive protocol (core/config.h): strict YAML load and JSON out.
  void Load(const ConfigNode& n) { value_->Load(n); }
  nlohmann::json ToJson() const { return value_->ToJson(); }
  void Validate(const std::string& origin) const { value_->Validate(origin); }

 private:
  struct Value {
    virtual ~Value() = default;
    virtual std::unique_ptr<Value> Clone() const = 0;
    virtual const std::type_info& Type() const = 0;
    virtual void Load(const ConfigNode& n) = 0;
    virtual nlohmann::json ToJson() const = 0;
    virtual void Validate(const std::string& origin) const = 0;
  };
  template <class T>
  struct Typed final : Value {
    explicit Typed(T v) : value(std::move(v)) {}
    std::unique_ptr<Value> Clone() const override { return std::make_unique<Typed<T>>(value); }
    const std::type_info& Type() const override { return typeid(T); }
    void Load(const ConfigNode& n) override { LoadValue(n, value, Range::Any()); }
    nlohmann::json ToJson() const override { return gaitproof::ToJson(value); }
    void Validate(const std::string& origin) const override { value.Validate(origin); }
    T value;
  };
  std::unique_ptr<Value> value_;
};

/// The option sections of every registered plant that has one, keyed by section name, in
/// registration order. A campaign holds one; each section is written to its resolved JSON.
class PlantOptionSet {
 public:
  void Add(const std::string& key, PlantOptions options) { sections_.emplace_back(key, std::move(options)); }
  std::vector<std::pair<std::string, PlantOptions>>& sections() { return sections_; }
  const std::vector<std::pair<std::string, PlantOptions>>& sections() const { return sections_; }
  /// The section `key` (GP_CHECK-fails when absent).
  const PlantOptions& Section(const std::string& key) const;
  PlantOptions& Section(const std::string& key);
  template <class T>
  const T& Get(const std::string& key) const { return Section(key).Get<T>(); }
  template <class T>
  T& Get(const std::string& key) { return Section(key).Get<T>(); }
  /// Validates every section; errors name `origin` and the key.
  void Validate(const std::string& origin) const;

 private:
  std::vector<std::pair<std::string, PlantOptions>> sections_;
};

/// What a plant factory gets: the robot spec (with its plant sections), the campaign's plant
/// option sections and the repository root (for files the spec names relative to it).
struct PlantSetup {
  const RobotSpec& spec;
  const PlantOptionSet& options;
  std::string repo_root;
};

struct PlantRegistration {
  std::string name;  ///< the campaign's `plant:` value
  /// Null when this build lacks the plant: the name stays valid, making it is an InputError.
  std::function<std::unique_ptr<Plant>(const PlantSetup&)> make;

  /// The plant's option section of a campaign (`options_key:`, written to every resolved
  /// campaign, defaults included); empty key: none.
  std::string options_key;
  std::function<PlantOptions()> default_options;

  /// The plant's section of the robot spec (`robot_section:`); empty: none. `resolve_robot_section`
  /// loads it strictly (an absent section is all defaults), validates it (InputErrors name the
  /// file and the key, cross-field checks name `origin`) and returns it as resolved JSON
  /// (defaults included), which every resolved campaign carries.
  std::string robot_section;
  std::function<nlohmann::json(const ConfigNode& section, const std::string& origin)> resolve_robot_section;

  /// Adds the plant's entries (library versions) to the build provenance.
  std::function<void(nlohmann::json& provenance)> provenance;

  /// What the plant declares of itself, for code that would otherwise test its name.
  /// True when its dynamics are the exact linear inverted pendulum of the robot spec, so that
  /// closed-form LIPM predictions (capture regions, push-envelope predictions) describe it.
  bool exact_lipm_dynamics{false};
};

/// Helper for PlantRegistration: the option section of type T with its defaults.
template <class T>
std::function<PlantOptions()> DefaultOptions() {
  return [] { return PlantOptions::Of(T{}); };
}

class PlantRegistry {
 public:
  /// Adds (or replaces, by name) a plant.
  void Add(PlantRegistration r);
  const PlantRegistration* Find(const std::string& name) const;
  const std::vector<PlantRegistration>& entries() const { return entries_; }

 private:
  std::vector<PlantRegistration> entries_;
};

/// The process's plant registry. Empty until filled: RegisterBuiltinPlants() (plants/registry.h)
/// adds every plant of the build.
PlantRegistry& Plants();

/// One plant's name and the config sections that are its own (empty: none), as its folder's
/// CMake call declares them.
struct PlantSectionNames {
  std::string name;           ///< the campaign's `plant:` value
  std::string options_key;    ///< its option section of a campaign
  std::string robot_section;  ///< its section of the robot spec
};

/// Every plant of the build, in plants/CMakeLists.txt's order: the table generated by
/// cmake/plants.cmake (library gaitproof_plant_sections, which links no plant).
const std::vector<PlantSectionNames>& BuiltinPlantSections();

/// Checks that every plant of `table` is registered with the sections the table gives it
/// (GP_CHECK naming the plant: its registration and its CMake call disagree).
void CheckPlantSections(const PlantRegistry& registry, const std::vector<PlantSectionNames>& table);

}  // namespace gaitproof
