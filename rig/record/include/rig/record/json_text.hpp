#pragma once
// A small writer of compact JSON text for recording payloads: no allocation
// per value beyond the output string, numbers in the shortest form that reads
// back to the same value (std::to_chars), so a float32 from the wire prints as
// "0.1", not "0.10000000149011612". Non-finite numbers are written as null
// (JSON has no NaN). Keys and values are written in call order, so equal
// calls give equal bytes.
//
//   JsonText j;
//   j.begin_object().field("x", 1.5).key("v").begin_array().value(1).value(2).end_array();
//   j.end_object();  // {"x":1.5,"v":[1,2]}

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rig::record {

class JsonText {
 public:
  JsonText& begin_object();
  JsonText& end_object();
  JsonText& begin_array();
  JsonText& end_array();
  //! The key of the next value inside an object.
  JsonText& key(std::string_view k);

  JsonText& value(double v);
  JsonText& value(float v);
  JsonText& value(std::int64_t v);
  JsonText& value(std::uint64_t v);
  JsonText& value(int v) { return value(static_cast<std::int64_t>(v)); }
  JsonText& value(unsigned v) { return value(static_cast<std::uint64_t>(v)); }
  JsonText& value(bool v);
  JsonText& value(std::string_view v);
  JsonText& value(const char* v) { return value(std::string_view(v)); }
  JsonText& null();

  //! key(k).value(v).
  template <typename T>
  JsonText& field(std::string_view k, const T& v) {
    return key(k).value(v);
  }
  //! key(k) then {"x":..,"y":..,"z":..}.
  template <typename T>
  JsonText& xyz(std::string_view k, T x, T y, T z) {
    return key(k).begin_object().field("x", x).field("y", y).field("z", z).end_object();
  }

  //! The text so far.
  const std::string& str() const { return out_; }
  //! Empties the writer for the next message (keeps the capacity).
  void clear();

 private:
  void separate();

  std::string out_;
  std::vector<bool> first_;  // per open container: no value written yet
  bool after_key_ = false;
};

}  // namespace rig::record
