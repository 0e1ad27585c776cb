// Private to policy/src: the fields of a model's one-line config JSON (FollowerConfig::to_json,
// SpeakerConfig::to_json), read with policy::Error naming the source and "config <key>".
// Usage: const ConfigJson j(json, file);  c.hidden = j.integer("hidden");
#pragma once

#include <avln/detail/json.hpp>
#include <avln/policy/error.hpp>
#include <string>

namespace avln::policy::detail {

class ConfigJson {
 public:
  ConfigJson(const std::string& json, const std::string& source)
      : object_(avln::detail::object<Error>(avln::detail::parse_json<Error>(parser_, json, source), source,
                                            "config")),
        source_(source) {}
  int integer(const char* key) const {
    return static_cast<int>(avln::detail::integer<Error>(field(key), source_, std::string("config ") + key));
  }
  double number(const char* key) const {
    return avln::detail::number<Error>(field(key), source_, std::string("config ") + key);
  }
  bool has(const char* key) const { return avln::detail::has_field(object_, key); }

 private:
  simdjson::dom::element field(const char* key) const {
    return avln::detail::field<Error>(object_, key, source_, "config");
  }
  simdjson::dom::parser parser_;
  simdjson::dom::object object_;
  std::string source_;
};

}  // namespace avln::policy::detail
