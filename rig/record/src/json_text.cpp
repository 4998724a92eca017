#include "rig/record/json_text.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace rig::record {

void JsonText::separate() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_.empty()) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
  }
}

JsonText& JsonText::begin_object() {
  separate();
  out_ += '{';
  first_.push_back(true);
  return *this;
}

JsonText& JsonText::end_object() {
  if (first_.empty()) throw std::logic_error("JsonText: end_object without begin");
  out_ += '}';
  first_.pop_back();
  return *this;
}

JsonText& JsonText::begin_array() {
  separate();
  out_ += '[';
  first_.push_back(true);
  return *this;
}

JsonText& JsonText::end_array() {
  if (first_.empty()) throw std::logic_error("JsonText: end_array without begin");
  out_ += ']';
  first_.pop_back();
  return *this;
}

JsonText& JsonText::key(std::string_view k) {
  value(k);
  out_ += ':';
  after_key_ = true;
  return *this;
}

namespace {

template <typename T>
void append_number(std::string& out, T v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

JsonText& JsonText::value(double v) {
  separate();
  if (!std::isfinite(v)) {
    out_ += "null";
  } else {
    append_number(out_, v);
  }
  return *this;
}

JsonText& JsonText::value(float v) {
  separate();
  if (!std::isfinite(v)) {
    out_ += "null";
  } else {
    append_number(out_, v);
  }
  return *this;
}

JsonText& JsonText::value(std::int64_t v) {
  separate();
  append_number(out_, v);
  return *this;
}

JsonText& JsonText::value(std::uint64_t v) {
  separate();
  append_number(out_, v);
  return *this;
}

JsonText& JsonText::value(bool v) {
  separate();
  out_ += v ? "true" : "false";
  return *this;
}

JsonText& JsonText::null() {
  separate();
  out_ += "null";
  return *this;
}

JsonText& JsonText::value(std::string_view v) {
  separate();
  out_ += '"';
  for (const char c : v) {
    const auto u = static_cast<unsigned char>(c);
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
        if (u < 0x20) {
          static constexpr char kHex[] = "0123456789abcdef";
          out_ += "\\u00";
          out_ += kHex[u >> 4];
          out_ += kHex[u & 0xF];
        } else {
          out_ += c;  // UTF-8 bytes pass through
        }
    }
  }
  out_ += '"';
  return *this;
}

void JsonText::clear() {
  out_.clear();
  first_.clear();
  after_key_ = false;
}

}  // namespace rig::record
