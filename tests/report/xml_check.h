#pragma once
// A minimal XML well-formedness check for the tests: one root element, properly nested and
// closed tags, quoted attributes, known entities, a single optional <?xml?> declaration. Not a
// validating parser; enough to catch a broken report file.
#include <cctype>
#include <string>
#include <vector>

namespace gaitproof {
namespace testing {

/// Returns "" when `xml` is well-formed, else what is wrong and where. `root` receives the
/// root element's name.
inline std::string XmlProblem(const std::string& xml, std::string* root = nullptr) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  bool seen_root = false;
  auto err = [&](const std::string& what) { return what + " at offset " + std::to_string(i); };
  auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':' || c == '.';
  };
  auto check_text = [&](std::size_t a, std::size_t b) -> std::string {
    for (std::size_t p = a; p < b; ++p) {
      if (xml[p] == '<') return "stray '<'";
      if (xml[p] == '&') {
        const std::size_t semi = xml.find(';', p);
        if (semi == std::string::npos || semi > b) return "unterminated entity";
        const std::string ent = xml.substr(p + 1, semi - p - 1);
        if (ent != "amp" && ent != "lt" && ent != "gt" && ent != "quot" && ent != "apos" &&
            !(ent.size() > 1 && ent[0] == '#'))
          return "unknown entity &" + ent + ";";
      }
    }
    return "";
  };
  if (xml.compare(0, 5, "<?xml") == 0) {
    const std::size_t e = xml.find("?>");
    if (e == std::string::npos) return "unterminated XML declaration";
    i = e + 2;
  }
  while (i < xml.size()) {
    const std::size_t lt = xml.find('<', i);
    const std::size_t text_end = lt == std::string::npos ? xml.size() : lt;
    if (stack.empty()) {
      for (std::size_t p = i; p < text_end; ++p)
        if (!std::isspace(static_cast<unsigned char>(xml[p]))) return err("text outside the root");
    } else {
      const std::string t = check_text(i, text_end);
      if (!t.empty()) return err(t);
    }
    if (lt == std::string::npos) break;
    i = lt;
    if (xml.compare(i, 4, "<!--") == 0) {
      const std::size_t e = xml.find("-->", i);
      if (e == std::string::npos) return err("unterminated comment");
      i = e + 3;
      continue;
    }
    if (xml.compare(i, 2, "</") == 0) {
      std::size_t p = i + 2;
      while (p < xml.size() && is_name(xml[p])) ++p;
      const std::string name = xml.substr(i + 2, p - i - 2);
      while (p < xml.size() && std::isspace(static_cast<unsigned char>(xml[p]))) ++p;
      if (p >= xml.size() || xml[p] != '>') return err("malformed end tag");
      if (stack.empty() || stack.back() != name) return err("mismatched </" + name + ">");
      stack.pop_back();
      i = p + 1;
      continue;
    }
    std::size_t p = i + 1;
    while (p < xml.size() && is_name(xml[p])) ++p;
    const std::string name = xml.substr(i + 1, p - i - 1);
    if (name.empty()) return err("empty tag name");
    if (stack.empty()) {
      if (seen_root) return err("a second root element <" + name + ">");
      seen_root = true;
      if (root) *root = name;
    }
    // Attributes.
    bool self_closing = false;
    std::vector<std::string> attrs;
    while (true) {
      while (p < xml.size() && std::isspace(static_cast<unsigned char>(xml[p]))) ++p;
      if (p >= xml.size()) return err("unterminated tag <" + name + ">");
      if (xml[p] == '>') { ++p; break; }
      if (xml.compare(p, 2, "/>") == 0) { self_closing = true; p += 2; break; }
      const std::size_t a0 = p;
      while (p < xml.size() && is_name(xml[p])) ++p;
      const std::string attr = xml.substr(a0, p - a0);
      if (attr.empty()) return err("bad attribute in <" + name + ">");
      for (const auto& seen : attrs)
        if (seen == attr) return err("duplicate attribute " + attr);
      attrs.push_back(attr);
      if (p >= xml.size() || xml[p] != '=') return err("attribute " + attr + " without a value");
      ++p;
      if (p >= xml.size() || (xml[p] != '"' && xml[p] != '\'')) return err("unquoted attribute " + attr);
      const char q = xml[p];
      const std::size_t close = xml.find(q, p + 1);
      if (close == std::string::npos) return err("unterminated attribute " + attr);
      const std::string t = check_text(p + 1, close);
      if (!t.empty()) return err(t + " in attribute " + attr);
      p = close + 1;
    }
    if (!self_closing) stack.push_back(name);
    i = p;
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (!seen_root) return "no root element";
  return "";
}

}  // namespace testing
}  // namespace gaitproof
