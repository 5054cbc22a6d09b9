#pragma once
/// Configuration structs: plain structs with defaults and one `Visit(Archive&)` that lists
/// every field once, with its key and allowed range. The same `Visit` loads the struct from
/// YAML (strictly: unknown keys, wrong types, out-of-range values and NaN are InputErrors that
/// name the file, the key path and what was expected) and writes it back out as JSON (the
/// resolved config, defaults included, that goes into the results manifest and its hash).
///
///   struct Example {
///     double mass_kg = 4.8;
///     template <class A> void Visit(A& a) { a.Field("mass_kg", mass_kg, Range::Positive()); }
///   };
///   Example e = LoadYamlFile<Example>("spec/robots/gtx3.yaml");
///
/// A type may instead provide `void Load(const ConfigNode&)` and `nlohmann::json ToJson() const`
/// for a custom YAML shape (distributions, for instance).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"

namespace gaitproof {

/// An interval used to validate a numeric field.
struct Range {
  double lo{-std::numeric_limits<double>::infinity()};
  double hi{std::numeric_limits<double>::infinity()};
  bool lo_open{false};
  bool hi_open{false};

  static Range Any() { return {}; }
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range Closed(double a, double b) { return {a, b, false, false}; }
  static Range OpenClosed(double a, double b) { return {a, b, true, false}; }
  static Range Open(double a, double b) { return {a, b, true, true}; }
  static Range AtLeast(double a) { return {a, std::numeric_limits<double>::infinity(), false, false}; }

  bool Contains(double v) const;
  std::string Describe() const;
};

/// A YAML node together with where it came from (file and key path), for error messages.
class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  /// Throws InputError "<file>:<line>: key '<path>': <what>".
  [[noreturn]] void Fail(const std::string& what) const;

  ConfigNode Child(const std::string& key) const;
  ConfigNode Element(std::size_t i) const;

  double AsDouble(const Range& range = Range::Any()) const;
  std::int64_t AsInt(const Range& range = Range::Any()) const;
  bool AsBool() const;
  std::string AsString() const;
  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  bool IsNull() const { return !node_.IsDefined() || node_.IsNull(); }

  /// Fails unless the node is a map whose keys are all in `allowed`.
  void ExpectMapWithKeys(const std::set<std::string>& allowed) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// The text of a key of the map `map`; a key that is itself a map or a list (`{a: 1}: 2`) is
/// refused at the map (InputError naming the file and the map's key path).
std::string MapKey(const ConfigNode& map, const YAML::Node& key);

namespace config_internal {
template <class T, class = void>
struct HasCustomLoad : std::false_type {};
template <class T>
struct HasCustomLoad<T, std::void_t<decltype(std::declval<T&>().Load(std::declval<const ConfigNode&>()))>>
    : std::true_type {};
template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};
}  // namespace config_internal

class YamlLoader;
class JsonWriter;

/// Loads a value of any supported type from a node.
template <class T>
void LoadValue(const ConfigNode& n, T& value, const Range& range);

/// Archive that reads fields from a YAML map, strictly.
class YamlLoader {
 public:
  explicit YamlLoader(ConfigNode node);

  static constexpr bool kLoading = true;

  /// Optional field: keeps its default when absent.
  template <class T>
  void Field(const char* key, T& value, const Range& range = Range::Any()) {
    seen_.insert(key);
    if (!node_.node()[key]) return;
    LoadValue(node_.Child(key), value, range);
  }
  /// Required field: absent is an error.
  template <class T>
  void Required(const char* key, T& value, const Range& range = Range::Any()) {
    seen_.insert(key);
    if (!node_.node()[key]) node_.Fail(std::string("missing required key '") + key + "'");
    LoadValue(node_.Child(key), value, range);
  }
  /// String field restricted to a set of choices.
  void Choice(const char* key, std::string& value, const std::vector<std::string>& choices,
              bool required = false);

  /// Fails on any key of the map not visited. Called by LoadValue after Visit.
  void CheckNoUnknownKeys() const;
  /// Whether `key` was visited; MarkSeen accepts a key read by other means.
  bool Seen(const std::string& key) const { return seen_.count(key) > 0; }
  void MarkSeen(const std::string& key) { seen_.insert(key); }
  const ConfigNode& node() const { return node_; }

 private:
  ConfigNode node_;
  std::set<std::string> seen_;
};

/// Archive that writes every field (defaults included) into a JSON object.
class JsonWriter {
 public:
  static constexpr bool kLoading = false;
  template <class T>
  void Field(const char* key, T& value, const Range& = Range::Any()) {
    out_[key] = ToJsonValue(value);
  }
  template <class T>
  void Required(const char* key, T& value, const Range& = Range::Any()) {
    out_[key] = ToJsonValue(value);
  }
  void Choice(const char* key, std::string& value, const std::vector<std::string>&, bool = false) {
    out_[key] = value;
  }
  nlohmann::json Take() { return std::move(out_); }

  template <class T>
  static nlohmann::json ToJsonValue(const T& value);

 private:
  nlohmann::json out_ = nlohmann::json::object();
};

/// JSON of any config value (struct with Visit or ToJson, scalar, vector, optional).
template <class T>
nlohmann::json ToJson(const T& value) {
  return JsonWriter::ToJsonValue(value);
}

template <class T>
nlohmann::json JsonWriter::ToJsonValue(const T& value) {
  using U = std::decay_t<T>;
  if constexpr (config_internal::HasCustomLoad<U>::value) {
    return value.ToJson();
  } else if constexpr (config_internal::IsVector<U>::value) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& e : value) arr.push_back(ToJsonValue(e));
    return arr;
  } else if constexpr (config_internal::IsOptional<U>::value) {
    if (!value) return nullptr;
    return ToJsonValue(*value);
  } else if constexpr (std::is_same_v<U, double> || std::is_same_v<U, bool> ||
                       std::is_same_v<U, std::string> || std::is_integral_v<U>) {
    return value;
  } else {
    JsonWriter w;
    const_cast<U&>(value).Visit(w);
    return w.Take();
  }
}

template <class T>
void LoadValue(const ConfigNode& n, T& value, const Range& range) {
  using U = std::decay_t<T>;
  if constexpr (std::is_same_v<U, double>) {
    value = n.AsDouble(range);
  } else if constexpr (std::is_same_v<U, bool>) {
    value = n.AsBool();
  } else if constexpr (std::is_integral_v<U>) {
    value = static_cast<U>(n.AsInt(range));
  } else if constexpr (std::is_same_v<U, std::string>) {
    value = n.AsString();
  } else if constexpr (config_internal::HasCustomLoad<U>::value) {
    value.Load(n);
  } else if constexpr (config_internal::IsVector<U>::value) {
    if (!n.IsSequence()) n.Fail("expected a list");
    value.clear();
    for (std::size_t i = 0; i < n.node().size(); ++i) {
      typename U::value_type e{};
      LoadValue(n.Element(i), e, range);
      value.push_back(std::move(e));
    }
  } else if constexpr (config_internal::IsOptional<U>::value) {
    if (n.IsNull()) {
      value.reset();
    } else {
      typename U::value_type e{};
      LoadValue(n, e, range);
      value = std::move(e);
    }
  } else {
    if (!n.IsMap()) n.Fail("expected a map of keys");
    YamlLoader loader(n);
    value.Visit(loader);
    loader.CheckNoUnknownKeys();
  }
}

/// Limits of every YAML input (campaigns, robot specs, requirement sets): a file of at most
/// kMaxYamlBytes, and at most kMaxYamlNodes nodes as a reader meets them (an alias counted at
/// each reference, so that a small file of nested aliases cannot expand without bound), nested at
/// most kMaxYamlDepth levels (the deepest shipped input nests under 10; the bound keeps every
/// recursive reader's stack small and ends alias cycles).
constexpr std::size_t kMaxYamlBytes = 16u << 20;
constexpr std::size_t kMaxYamlNodes = 100000;
constexpr std::size_t kMaxYamlDepth = 200;

/// Loads a YAML file: InputError naming it for a directory, a special file (a device, a FIFO),
/// a file over kMaxYamlBytes, invalid YAML, more than kMaxYamlNodes nodes or a nesting deeper than
/// kMaxYamlDepth. A missing or
/// unparsable file is an InputError naming the file.
ConfigNode LoadYamlNode(const std::string& file);
/// Parses YAML text; `origin` names it in error messages.
ConfigNode ParseYamlText(const std::string& text, const std::string& origin);

template <class T>
T LoadYamlFile(const std::string& file) {
  T value{};
  LoadValue(LoadYamlNode(file), value, Range::Any());
  return value;
}

/// JSON of a YAML node, scalars typed as YAML reads them: null, true/false, integers, finite
/// numbers, otherwise strings (quoted scalars stay strings). For sections kept untyped.
nlohmann::json YamlToJson(const YAML::Node& n);

/// Canonical text of a JSON value (sorted keys, round-trip doubles) and its SHA-256 in hex.
std::string CanonicalJson(const nlohmann::json& j);
std::string Sha256Hex(const std::string& data);

/// The element at a dotted path (`a.b[2].c`: keys separated by '.', list elements by [index])
/// of a JSON document. Every step must exist, except that with `create_last` the last key of a
/// map may be absent (it is then created as null). Throws std::invalid_argument describing the
/// first step that does not exist (with the keys that do) or a malformed path.
nlohmann::json& JsonAtPath(nlohmann::json& doc, const std::string& path, bool create_last = false);
const nlohmann::json& JsonAtPath(const nlohmann::json& doc, const std::string& path);

/// Path `relative` resolved against the folder of `base_file` (absolute paths unchanged).
std::string ResolveRelative(const std::string& base_file, const std::string& relative);

}  // namespace gaitproof
