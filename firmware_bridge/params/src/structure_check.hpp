#pragma once
// What YAML allows but a parameter file must not contain, checked on the
// parser's event stream before the document is loaded: a second document
// (YAML::Load would silently ignore it), aliases (a file is plain data; an
// alias bomb would expand without bound in any walk), duplicate keys (yaml-cpp
// keeps both and reads the first), keys that are not plain text, and nesting
// or sizes far beyond any model. Throws ParameterError "FILE:LINE: ...".
#include <string>

namespace firmware_bridge::params::detail {

//! Deepest nesting of maps and lists accepted.
inline constexpr int kMaxNestingDepth = 32;
//! Most nodes (scalars, maps, lists) in one file.
inline constexpr std::size_t kMaxNodes = 200'000;

void check_structure(const std::string& text, const std::string& origin);

}  // namespace firmware_bridge::params::detail
