#pragma once
// Typed field access for the telemetry messages' JSON (private to this
// module): each accessor throws FieldError naming the field and what was
// expected, which the decoders turn into their error text.

#include <array>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

namespace firmware_bridge::telemetry::detail {

using nlohmann::json;

//! A decoding failure that names the field.
struct FieldError {
  std::string what;
};

inline const json& field(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end()) throw FieldError{std::string(key) + ": missing"};
  return *it;
}

inline double number(const json& object, const char* key) {
  const json& v = field(object, key);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw FieldError{std::string(key) + ": expected a finite number"};
  return v.get<double>();
}

template <std::size_t N>
std::array<double, N> numbers(const json& object, const char* key) {
  const json& v = field(object, key);
  if (!v.is_array() || v.size() != N)
    throw FieldError{std::string(key) + ": expected " + std::to_string(N) + " numbers"};
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
      throw FieldError{std::string(key) + ": expected finite numbers"};
    out[i] = v[i].get<double>();
  }
  return out;
}

inline std::string text(const json& object, const char* key) {
  const json& v = field(object, key);
  if (!v.is_string()) throw FieldError{std::string(key) + ": expected a string"};
  return v.get<std::string>();
}

//! A non-negative integer written as a JSON number, at most 2^53 so that
//! every reader (JavaScript's included) sees the same value.
inline std::uint64_t count(const json& object, const char* key) {
  constexpr std::uint64_t kLargestExact = std::uint64_t{1} << 53;
  const json& v = field(object, key);
  if (v.is_number_unsigned() && v.get<std::uint64_t>() <= kLargestExact)
    return v.get<std::uint64_t>();
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (d >= 0 && d <= static_cast<double>(kLargestExact) && std::floor(d) == d)
      return static_cast<std::uint64_t>(d);
  }
  throw FieldError{std::string(key) + ": expected a non-negative integer"};
}

//! A nested object.
inline const json& object(const json& parent, const char* key) {
  const json& v = field(parent, key);
  if (!v.is_object()) throw FieldError{std::string(key) + ": expected an object"};
  return v;
}

//! Parses a datagram as JSON and hands it to `parse` (which throws FieldError):
//! nullopt with `error` naming the bad field when it does not decode.
template <typename Message, typename Parse>
std::optional<Message> decode_json(std::span<const std::uint8_t> datagram, std::string* error,
                                   Parse parse) {
  const json j = json::parse(datagram.begin(), datagram.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    if (error) *error = "datagram: not valid JSON";
    return std::nullopt;
  }
  try {
    return parse(j);
  } catch (const FieldError& e) {
    if (error) *error = e.what;
    return std::nullopt;
  }
}

}  // namespace firmware_bridge::telemetry::detail
