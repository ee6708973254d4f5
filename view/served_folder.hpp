#pragma once
// Which file a request for a served run or campaign folder may read: only regular files inside the
// folder, named by a relative path without "." or ".." components, after resolving symlinks (a
// link that points out of the folder is refused). The server answers GET only (view_server.hpp).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace hybridnav::view {

/// Whether a request target (the raw path and query, before percent-decoding) is refused outright:
/// it holds "..", an encoded dot ("%2e", any case), an encoded slash or backslash ("%2f", "%5c"), a
/// backslash or a NUL.
bool refused_target(std::string_view raw_target);

/// The file root/relative may serve, or nullopt: relative must be non-empty, not absolute, made of
/// plain names (no "", ".", ".." components, no backslash or NUL), and the file it names, symlinks
/// resolved, must be a regular file inside root (root's own symlinks resolved too).
std::optional<std::filesystem::path> served_file(const std::filesystem::path& root, std::string_view relative);

}  // namespace hybridnav::view
