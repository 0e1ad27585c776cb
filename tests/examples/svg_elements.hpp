// A minimal reader of the SVG (and HTML) that avln writes, for tests: every start tag with its
// attributes, and the text of <text> elements.
// Usage: for (const auto& e : avln::test::svg_elements(svg)) if (e.has_class("edge")) ...
#pragma once

#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace avln::test {

struct SvgElement {
  std::string tag;
  std::map<std::string, std::string> attributes;
  std::string text;  // content up to the next tag (text elements)

  bool has(const std::string& name) const { return attributes.count(name) > 0; }
  const std::string& attr(const std::string& name) const {
    static const std::string empty;
    const auto it = attributes.find(name);
    return it == attributes.end() ? empty : it->second;
  }
  double number(const std::string& name) const { return std::strtod(attr(name).c_str(), nullptr); }
  // Whether the space-separated class attribute holds `name`.
  bool has_class(const std::string& name) const {
    std::istringstream classes(attr("class"));
    for (std::string c; classes >> c;)
      if (c == name) return true;
    return false;
  }
  // The points attribute of a polyline or polygon.
  std::vector<std::pair<double, double>> points() const {
    std::vector<std::pair<double, double>> out;
    std::istringstream in(attr("points"));
    for (std::string pair; in >> pair;) {
      const auto comma = pair.find(',');
      out.emplace_back(std::strtod(pair.substr(0, comma).c_str(), nullptr),
                       std::strtod(pair.substr(comma + 1).c_str(), nullptr));
    }
    return out;
  }
};

inline std::string xml_unescape(std::string s) {
  const std::pair<const char*, const char*> entities[] = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}};
  for (const auto& [from, to] : entities)
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + 1))
      s.replace(at, std::string(from).size(), to);
  return s;
}

// Start tags in document order; comments, closing tags and declarations are skipped. Attribute
// values must be double-quoted (as avln writes them); a <script> or <style> body is skipped.
inline std::vector<SvgElement> svg_elements(const std::string& doc) {
  std::vector<SvgElement> out;
  std::size_t at = 0;
  while ((at = doc.find('<', at)) != std::string::npos) {
    if (at + 1 >= doc.size() || doc[at + 1] == '/' || doc[at + 1] == '!' || doc[at + 1] == '?') {
      ++at;
      continue;
    }
    const auto end = doc.find('>', at);
    if (end == std::string::npos) break;
    SvgElement e;
    std::size_t i = at + 1;
    while (i < end && doc[i] != ' ' && doc[i] != '/' && doc[i] != '\n') e.tag += doc[i++];
    while (i < end) {
      while (i < end && (doc[i] == ' ' || doc[i] == '\n' || doc[i] == '/')) ++i;
      std::string name;
      while (i < end && doc[i] != '=' && doc[i] != ' ' && doc[i] != '>') name += doc[i++];
      if (name.empty()) break;
      if (i < end && doc[i] == '=' && doc[i + 1] == '"') {
        const auto close = doc.find('"', i + 2);
        e.attributes[name] = xml_unescape(doc.substr(i + 2, close - i - 2));
        i = close + 1;
      } else {
        e.attributes[name] = "";
      }
    }
    at = end + 1;
    if (e.tag == "script" || e.tag == "style") {
      at = doc.find("</" + e.tag, at);
    } else {
      e.text = xml_unescape(doc.substr(at, doc.find('<', at) - at));
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace avln::test
