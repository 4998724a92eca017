#pragma once
// The viewer page that `rig run --live` serves beside the WebSocket
// (docs/live.md, "The page"): the files of rig/live/web/, compiled into the
// rig by rig/live/cmake/embed_web_assets.cmake so an installed rig needs no
// file beside it. HTML and plain JavaScript, no build step, nothing from a CDN.

#include <span>
#include <string_view>

namespace rig::live {

struct WebAsset {
  std::string_view path{};          //!< URL path, e.g. "/view.js"
  std::string_view content_type{};  //!< e.g. "text/javascript; charset=utf-8"
  std::string_view body{};
};

//! Every file of the page.
std::span<const WebAsset> web_assets();
//! The file at URL path `path` ("/" is "/index.html"), or null.
const WebAsset* find_web_asset(std::string_view path);

}  // namespace rig::live
