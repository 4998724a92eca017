#pragma once
// Backend constructors behind open_camera_source (one file each).
#include <map>
#include <memory>
#include <string>

#include "autonomy/camera_source/camera_source.hpp"

namespace autonomy::camera_source::detail {

//! `rest` is what follows "scheme://" with the query removed; `options` the ?key=value pairs.
std::unique_ptr<CameraSource> open_stream(const std::string& uri, const std::string& rest,
                                          const std::map<std::string, std::string>& options);
std::unique_ptr<CameraSource> open_file(const std::string& uri, const std::string& rest,
                                        const std::map<std::string, std::string>& options);
std::unique_ptr<CameraSource> open_v4l2(const std::string& uri, const std::string& rest,
                                        const std::map<std::string, std::string>& options);

//! True for "1", "true", "yes"; false for "0", "false", "no"; throws otherwise.
bool option_flag(const std::string& uri, const std::map<std::string, std::string>& options,
                 const std::string& key, bool fallback);

}  // namespace autonomy::camera_source::detail
