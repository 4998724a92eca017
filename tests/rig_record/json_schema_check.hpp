#pragma once
// Checks a JSON value against the subset of JSON Schema the run recording's
// schemas use (type, enum, properties, required, additionalProperties,
// items, minItems, maxItems); returns the problems, empty when it conforms.
// Written for the tests: tests/rig_record/mcap_reader/check.mjs has its own
// (independent) copy for the Node side.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rig::record::testing {

inline bool json_type_is(const nlohmann::json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "boolean") return v.is_boolean();
  if (type == "integer") return v.is_number_integer();
  if (type == "number") return v.is_number();
  if (type == "null") return v.is_null();
  return false;
}

inline void check_schema(const nlohmann::json& schema, const nlohmann::json& v,
                         const std::string& path, std::vector<std::string>& problems) {
  if (schema.contains("type")) {
    const auto& t = schema["type"];
    bool ok = false;
    if (t.is_string()) {
      ok = json_type_is(v, t);
    } else {
      for (const auto& one : t) ok = ok || json_type_is(v, one);
    }
    if (!ok) {
      problems.push_back(path + ": expected " + t.dump() + ", got " + v.dump());
      return;
    }
  }
  if (schema.contains("enum")) {
    bool found = false;
    for (const auto& e : schema["enum"]) found = found || e == v;
    if (!found) problems.push_back(path + ": " + v.dump() + " not in " + schema["enum"].dump());
  }
  if (v.is_object()) {
    const auto props = schema.value("properties", nlohmann::json::object());
    for (const auto& r : schema.value("required", nlohmann::json::array())) {
      if (!v.contains(r.get<std::string>()))
        problems.push_back(path + ": missing " + r.get<std::string>());
    }
    for (const auto& [k, child] : v.items()) {
      if (props.contains(k)) {
        check_schema(props[k], child, path + "." + k, problems);
      } else if (schema.contains("additionalProperties")) {
        const auto& extra = schema["additionalProperties"];
        if (extra.is_boolean() && !extra.get<bool>()) {
          problems.push_back(path + ": unexpected key " + k);
        } else if (extra.is_object()) {
          check_schema(extra, child, path + "." + k, problems);
        }
      }
    }
  }
  if (v.is_array()) {
    if (schema.contains("minItems") && v.size() < schema["minItems"].get<std::size_t>())
      problems.push_back(path + ": too few items");
    if (schema.contains("maxItems") && v.size() > schema["maxItems"].get<std::size_t>())
      problems.push_back(path + ": too many items");
    if (schema.contains("items")) {
      for (std::size_t i = 0; i < v.size(); ++i)
        check_schema(schema["items"], v[i], path + "[" + std::to_string(i) + "]", problems);
    }
  }
}

inline std::vector<std::string> schema_problems(const std::string& schema_text,
                                                const std::string& payload) {
  std::vector<std::string> problems;
  const auto schema = nlohmann::json::parse(schema_text, nullptr, false);
  const auto v = nlohmann::json::parse(payload, nullptr, false);
  if (schema.is_discarded()) return {"schema is not JSON"};
  if (v.is_discarded()) return {"payload is not JSON: " + payload};
  check_schema(schema, v, "$", problems);
  return problems;
}

}  // namespace rig::record::testing
