#include "core/config.h"

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gaitproof {

bool Range::Contains(double v) const {
  if (std::isnan(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::Describe() const {
  std::ostringstream os;
  os.precision(10);
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) return "a finite number";
  if (hi_inf) {
    os << "a number " << (lo_open ? "> " : ">= ") << lo;
  } else if (lo_inf) {
    os << "a number " << (hi_open ? "< " : "<= ") << hi;
  } else {
    os << "a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  }
  return os.str();
}

void ConfigNode::Fail(const std::string& what) const {
  std::ostringstream os;
  os << file_;
  if (node_.IsDefined() && node_.Mark().line >= 0) os << ":" << node_.Mark().line + 1;
  os << ": ";
  if (!path_.empty()) os << "key '" << path_ << "': ";
  os << what;
  throw InputError(os.str());
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  return ConfigNode(node_[key], file_, path_.empty() ? key : path_ + "." + key);
}

ConfigNode ConfigNode::Element(std::size_t i) const {
  return ConfigNode(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

namespace {
std::string ScalarText(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  return "nothing";
}
}  // namespace

double ConfigNode::AsDouble(const Range& range) const {
  if (!node_.IsScalar()) Fail("expected " + range.Describe() + ", got " + ScalarText(node_));
  double v = 0.0;
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
    Fail("expected " + range.Describe() + ", got " + ScalarText(node_));
  }
  if (!std::isfinite(v)) Fail("expected " + range.Describe() + ", got " + ScalarText(node_));
  if (!range.Contains(v)) Fail("expected " + range.Describe() + ", got " + ScalarText(node_));
  return v;
}

std::int64_t ConfigNode::AsInt(const Range& range) const {
  const std::string what = range.Describe() == "a finite number"
                               ? std::string("an integer")
                               : "an integer, " + range.Describe();
  if (!node_.IsScalar()) Fail("expected " + what + ", got " + ScalarText(node_));
  std::int64_t v = 0;
  try {
    v = node_.as<std::int64_t>();
  } catch (const YAML::Exception&) {
    // An integer written in exponent form ("1e12") is accepted when it is exactly integral and
    // representable; "1.5", "1e300" and ".nan" are not.
    double d = 0.0;
    try {
      d = node_.as<double>();
    } catch (const YAML::Exception&) {
      Fail("expected " + what + ", got " + ScalarText(node_));
    }
    if (!(std::isfinite(d) && d == std::trunc(d) && std::abs(d) < 9.2e18))
      Fail("expected " + what + ", got " + ScalarText(node_));
    v = static_cast<std::int64_t>(d);
  }
  if (!range.Contains(static_cast<double>(v))) Fail("expected " + what + ", got " + ScalarText(node_));
  return v;
}

bool ConfigNode::AsBool() const {
  if (!node_.IsScalar()) Fail("expected true or false, got " + ScalarText(node_));
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    Fail("expected true or false, got " + ScalarText(node_));
  }
}

namespace {
/// True when `s` is well-formed UTF-8 (no overlong forms, no surrogates, at most U+10FFFF).
bool IsUtf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = p[i];
    std::size_t len = 0;
    unsigned min = 0, cp = 0;
    if (c < 0x80) { ++i; continue; }
    if ((c & 0xE0) == 0xC0) { len = 2; cp = c & 0x1F; min = 0x80; }
    else if ((c & 0xF0) == 0xE0) { len = 3; cp = c & 0x0F; min = 0x800; }
    else if ((c & 0xF8) == 0xF0) { len = 4; cp = c & 0x07; min = 0x10000; }
    else return false;
    if (i + len > n) return false;
    for (std::size_t k = 1; k < len; ++k) {
      if ((p[i + k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (p[i + k] & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}
}  // namespace

std::string ConfigNode::AsString() const {
  if (!node_.IsScalar()) Fail("expected a string, got " + ScalarText(node_));
  // Every string goes into the resolved JSON (manifest, config hash), which holds UTF-8 only.
  if (!IsUtf8(node_.Scalar())) Fail("expected UTF-8 text, got a string with invalid UTF-8 bytes");
  return node_.Scalar();
}

std::string MapKey(const ConfigNode& map, const YAML::Node& key) {
  if (!key.IsScalar()) map.Fail(std::string("a key must be a plain name, got a ") + (key.IsMap() ? "map" : "list") + " as a key");
  return key.Scalar();
}

void ConfigNode::ExpectMapWithKeys(const std::set<std::string>& allowed) const {
  if (!node_.IsMap()) Fail("expected a map of keys, got " + ScalarText(node_));
  std::set<std::string> keys;
  for (const auto& kv : node_) {
    const std::string key = MapKey(*this, kv.first);
    if (!keys.insert(key).second) Child(key).Fail("duplicate key '" + key + "'");
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Child(key).Fail("unknown key '" + key + "' (expected one of: " + list + ")");
    }
  }
}

YamlLoader::YamlLoader(ConfigNode node) : node_(std::move(node)) {}

void YamlLoader::Choice(const char* key, std::string& value, const std::vector<std::string>& choices,
                        bool required) {
  seen_.insert(key);
  if (!node_.node()[key]) {
    if (required) node_.Fail(std::string("missing required key '") + key + "'");
    return;
  }
  const ConfigNode c = node_.Child(key);
  const std::string v = c.AsString();
  for (const auto& choice : choices) {
    if (v == choice) {
      value = v;
      return;
    }
  }
  std::string list;
  for (const auto& choice : choices) list += (list.empty() ? "" : ", ") + choice;
  c.Fail("expected one of: " + list + "; got '" + v + "'");
}

void YamlLoader::CheckNoUnknownKeys() const {
  std::set<std::string> keys;
  for (const auto& kv : node_.node()) {
    const std::string key = MapKey(node_, kv.first);
    if (!keys.insert(key).second) node_.Child(key).Fail("duplicate key '" + key + "'");
    if (!seen_.count(key)) {
      std::string list;
      for (const auto& s : seen_) list += (list.empty() ? "" : ", ") + s;
      node_.Child(key).Fail("unknown key '" + key + "' (expected one of: " + list + ")");
    }
  }
}

namespace {

/// Counts the nodes of `n` as a reader walking it meets them (an alias once per reference, as a
/// merge or a conversion expands it), and stops at kMaxYamlNodes or at a nesting deeper than
/// kMaxYamlDepth. The depth bound also ends an alias inside the node it names (`&a [*a]`), which
/// yaml-cpp loads as a cycle that every later reader would follow forever.
void CountYamlNodes(const YAML::Node& n, std::size_t& count, std::size_t depth, const std::string& origin) {
  if (++count > kMaxYamlNodes)
    throw InputError(origin + ": expands to more than " + std::to_string(kMaxYamlNodes) +
                     " YAML nodes (aliases repeat what they name)");
  if (depth > kMaxYamlDepth)
    throw InputError(origin + ": nests deeper than " + std::to_string(kMaxYamlDepth) +
                     " levels (or an alias names a node that contains it)");
  if (n.IsMap()) {
    for (const auto& kv : n) {
      CountYamlNodes(kv.first, count, depth + 1, origin);
      CountYamlNodes(kv.second, count, depth + 1, origin);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) CountYamlNodes(e, count, depth + 1, origin);
  }
}

}  // namespace

ConfigNode LoadYamlNode(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file + ": is a directory, expected a YAML file");
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec))
    throw InputError(file + ": is not a regular file, expected a YAML file");
  if (std::filesystem::is_regular_file(file, ec) && std::filesystem::file_size(file, ec) > kMaxYamlBytes)
    throw InputError(file + ": is larger than " + std::to_string(kMaxYamlBytes) + " bytes, expected a YAML file");
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open file (does it exist?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseYamlText(ss.str(), file);
}

ConfigNode ParseYamlText(const std::string& text, const std::string& origin) {
  try {
    if (text.size() > kMaxYamlBytes)
      throw InputError(origin + ": is larger than " + std::to_string(kMaxYamlBytes) + " bytes");
    YAML::Node n = YAML::Load(text);
    std::size_t count = 0;
    CountYamlNodes(n, count, 0, origin);
    return ConfigNode(n, origin, "");
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << origin << ":" << e.mark.line + 1 << ": not valid YAML: " << e.msg;
    throw InputError(os.str());
  }
}

nlohmann::json YamlToJson(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return nullptr;
  if (n.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : n) j[kv.first.IsScalar() ? kv.first.Scalar() : YAML::Dump(kv.first)] = YamlToJson(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& e : n) j.push_back(YamlToJson(e));
    return j;
  }
  const std::string& text = n.Scalar();
  if (n.Tag() == "!") return text;  // quoted
  if (text == "true" || text == "false") return text == "true";
  std::int64_t i = 0;
  if (YAML::convert<std::int64_t>::decode(n, i) && std::to_string(i) == text) return i;
  double d = 0.0;
  if (YAML::convert<double>::decode(n, d) && std::isfinite(d)) return d;
  return text;
}

std::string CanonicalJson(const nlohmann::json& j) {
  // nlohmann::json objects are std::map-ordered (sorted keys); doubles print round-trip.
  return j.dump();
}

namespace {
constexpr std::array<std::uint32_t, 64> kSha256K = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
    0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
    0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
    0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
    0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
    0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
    0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
    0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
    0xc67178f2};
inline std::uint32_t Rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }
}  // namespace

std::string Sha256Hex(const std::string& data) {
  std::uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                        0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::string msg = data;
  const std::uint64_t bit_len = static_cast<std::uint64_t>(data.size()) * 8;
  msg.push_back(static_cast<char>(0x80));
  while (msg.size() % 64 != 56) msg.push_back('\0');
  for (int i = 7; i >= 0; --i) msg.push_back(static_cast<char>((bit_len >> (8 * i)) & 0xff));
  for (std::size_t off = 0; off < msg.size(); off += 64) {
    std::uint32_t w[64];
    for (int i = 0; i < 16; ++i) {
      const auto* p = reinterpret_cast<const unsigned char*>(msg.data() + off + 4 * i);
      w[i] = (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
             (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
    }
    for (int i = 16; i < 64; ++i) {
      const std::uint32_t s0 = Rotr(w[i - 15], 7) ^ Rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const std::uint32_t s1 = Rotr(w[i - 2], 17) ^ Rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
    for (int i = 0; i < 64; ++i) {
      const std::uint32_t s1 = Rotr(e, 6) ^ Rotr(e, 11) ^ Rotr(e, 25);
      const std::uint32_t ch = (e & f) ^ (~e & g);
      const std::uint32_t t1 = hh + s1 + ch + kSha256K[i] + w[i];
      const std::uint32_t s0 = Rotr(a, 2) ^ Rotr(a, 13) ^ Rotr(a, 22);
      const std::uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
      const std::uint32_t t2 = s0 + maj;
      hh = g; g = f; f = e; e = d + t1; d = c; c = b; b = a; a = t1 + t2;
    }
    h[0] += a; h[1] += b; h[2] += c; h[3] += d; h[4] += e; h[5] += f; h[6] += g; h[7] += hh;
  }
  char buf[65];
  for (int i = 0; i < 8; ++i) std::snprintf(buf + 8 * i, 9, "%08x", h[i]);
  return std::string(buf, 64);
}

std::string ResolveRelative(const std::string& base_file, const std::string& relative) {
  namespace fs = std::filesystem;
  fs::path rel(relative);
  if (rel.is_absolute()) return relative;
  return (fs::path(base_file).parent_path() / rel).lexically_normal().string();
}

namespace {

struct PathStep {
  bool is_index;
  std::string key;
  std::size_t index;
};

std::vector<PathStep> ParseJsonPath(const std::string& path) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    std::size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    if (j == i) throw std::invalid_argument("expected a key at character " + std::to_string(i + 1));
    steps.push_back({false, path.substr(i, j - i), 0});
    while (j < path.size() && path[j] == '[') {
      const std::size_t close = path.find(']', j);
      if (close == std::string::npos) throw std::invalid_argument("an unclosed '[' at character " + std::to_string(j + 1));
      const std::string digits = path.substr(j + 1, close - j - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9)
        throw std::invalid_argument("expected a list index in [..] at character " + std::to_string(j + 1));
      steps.push_back({true, "", static_cast<std::size_t>(std::stoul(digits))});
      j = close + 1;
    }
    if (j < path.size()) {
      if (path[j] != '.') throw std::invalid_argument("expected '.' or '[' at character " + std::to_string(j + 1));
      ++j;
      if (j == path.size()) throw std::invalid_argument("the path ends with '.'");
    }
    i = j;
  }
  if (steps.empty()) throw std::invalid_argument("an empty path");
  return steps;
}

}  // namespace

nlohmann::json& JsonAtPath(nlohmann::json& doc, const std::string& path, bool create_last) {
  const std::vector<PathStep> steps = ParseJsonPath(path);
  nlohmann::json* at = &doc;
  std::string where;
  auto named = [&] { return where.empty() ? std::string("the document") : "'" + where + "'"; };
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const PathStep& st = steps[s];
    if (st.is_index) {
      if (!at->is_array()) throw std::invalid_argument(named() + " is not a list");
      if (st.index >= at->size())
        throw std::invalid_argument(named() + " has " + std::to_string(at->size()) + " elements, no [" +
                                    std::to_string(st.index) + "]");
      where += "[" + std::to_string(st.index) + "]";
      at = &(*at)[st.index];
    } else {
      if (!at->is_object()) throw std::invalid_argument(named() + " is not a map of keys");
      if (!at->contains(st.key) && !(create_last && s + 1 == steps.size())) {
        std::string keys;
        for (auto it = at->begin(); it != at->end(); ++it) keys += (keys.empty() ? "" : ", ") + it.key();
        throw std::invalid_argument(named() + " has no key '" + st.key + "' (its keys: " + keys + ")");
      }
      where += (where.empty() ? "" : ".") + st.key;
      at = &(*at)[st.key];
    }
  }
  return *at;
}

const nlohmann::json& JsonAtPath(const nlohmann::json& doc, const std::string& path) {
  return JsonAtPath(const_cast<nlohmann::json&>(doc), path, false);  // never creates: no write
}

}  // namespace gaitproof
