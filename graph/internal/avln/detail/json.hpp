// Internal (not installed): simdjson reading helpers that turn every failure into one avln::Error line
// naming the file and the item, and a minimal JSON writer with round-trip doubles.
// Usage: simdjson::dom::parser p; auto root = detail::parse_json(p, text, path);
//        double h = detail::number(detail::field(obj, "heading", path, item), path, item + ".heading");
#pragma once

#include <fmt/format.h>
#include <simdjson.h>

#include <avln/graph/error.hpp>
#include <cmath>
#include <concepts>
#include <string>
#include <string_view>

namespace avln::detail {

template <class E = graph::Error>
[[noreturn]] inline void fail(const std::string& file, const std::string& item, const std::string& message) {
  throw E(file, item, message);
}

// `text` is copied into the parser's own padded buffer, which a parser reused for many files keeps.
template <class E = graph::Error>
inline simdjson::dom::element parse_json(simdjson::dom::parser& parser, std::string_view text,
                                         const std::string& file) {
  simdjson::dom::element root;
  auto error = parser.parse(text.data(), text.size()).get(root);
  if (error) fail<E>(file, "", std::string("not valid JSON (") + simdjson::error_message(error) + ")");
  return root;
}

template <class E = graph::Error>
inline simdjson::dom::object object(simdjson::dom::element e, const std::string& file,
                                    const std::string& item) {
  simdjson::dom::object out;
  if (e.get(out)) fail<E>(file, item, "expected a JSON object");
  return out;
}

template <class E = graph::Error>
inline simdjson::dom::array array(simdjson::dom::element e, const std::string& file,
                                  const std::string& item) {
  simdjson::dom::array out;
  if (e.get(out)) fail<E>(file, item, "expected a JSON array");
  return out;
}

template <class E = graph::Error>
inline simdjson::dom::element field(simdjson::dom::object obj, std::string_view key, const std::string& file,
                                    const std::string& item) {
  simdjson::dom::element out;
  if (obj.at_key(key).get(out)) fail<E>(file, item, fmt::format("missing field '{}'", key));
  return out;
}

inline bool has_field(simdjson::dom::object obj, std::string_view key) {
  simdjson::dom::element out;
  return !obj.at_key(key).get(out);
}

template <class E = graph::Error>
inline double number(simdjson::dom::element e, const std::string& file, const std::string& item) {
  double out = 0;
  if (e.is_double() || e.is_int64() || e.is_uint64()) {
    if (e.is_double()) {
      out = double(e);
    } else if (e.is_int64()) {
      out = static_cast<double>(int64_t(e));
    } else {
      out = static_cast<double>(uint64_t(e));
    }
  } else {
    fail<E>(file, item, "expected a number");
  }
  if (!std::isfinite(out)) fail<E>(file, item, "not a finite number");
  return out;
}

template <class E = graph::Error>
inline std::int64_t integer(simdjson::dom::element e, const std::string& file, const std::string& item) {
  std::int64_t out = 0;
  if (e.get(out)) fail<E>(file, item, "expected an integer");
  return out;
}

template <class E = graph::Error>
inline std::string string(simdjson::dom::element e, const std::string& file, const std::string& item) {
  std::string_view out;
  if (e.get(out)) fail<E>(file, item, "expected a string");
  return std::string(out);
}

template <class E = graph::Error>
inline bool boolean(simdjson::dom::element e, const std::string& file, const std::string& item) {
  bool out = false;
  if (e.get(out)) fail<E>(file, item, "expected true or false");
  return out;
}

// Appends JSON text. Doubles are written in the shortest form that reads back exactly (as Python's repr).
class JsonWriter {
 public:
  std::string& out() { return out_; }
  std::string take() { return std::move(out_); }

  JsonWriter& raw(std::string_view s) {
    out_ += s;
    return *this;
  }
  JsonWriter& str(std::string_view s) {
    out_ += '"';
    for (char c : s) {
      switch (c) {
        case '"':
          out_ += "\\\"";
          break;
        case '\\':
          out_ += "\\\\";
          break;
        case '\n':
          out_ += "\\n";
          break;
        case '\r':
          out_ += "\\r";
          break;
        case '\t':
          out_ += "\\t";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            out_ += fmt::format("\\u{:04x}", static_cast<int>(c));
          } else {
            out_ += c;
          }
      }
    }
    out_ += '"';
    return *this;
  }
  JsonWriter& num(double v) {
    if (!std::isfinite(v)) {
      out_ += "null";
    } else if (v == std::floor(v) && std::fabs(v) < 1e15) {
      out_ += fmt::format("{:.1f}", v);
    } else {
      out_ += fmt::format("{}", v);
    }
    return *this;
  }
  template <std::integral I>
  JsonWriter& num(I v) {
    out_ += fmt::format("{}", v);
    return *this;
  }
  JsonWriter& key(std::string_view k) {
    str(k);
    out_ += ": ";
    return *this;
  }

 private:
  std::string out_;
};

}  // namespace avln::detail
