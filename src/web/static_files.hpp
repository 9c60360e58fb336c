#pragma once
// The built viewer page served as files: which file a request target names (never one outside the folder)
// and the Content-Type it is sent with. Pure functions, no networking, so the path rules are tested alone.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace kicklab::web {

// The file under `root` that the HTTP request target names ("/", "/assets/index.js?v=2"), with "/" and a
// folder meaning its index.html. nullopt when the target is not a plain absolute path, holds a ".."
// segment (also percent-encoded), a backslash or a NUL, or leads outside root through a symbolic link.
// Does not check that the file exists.
std::optional<std::filesystem::path> resolve_static_path(const std::filesystem::path& root,
                                                         std::string_view target);

// "text/html; charset=utf-8" for .html, "text/javascript" for .js, ...; application/octet-stream when
// the extension is not known.
std::string content_type_for(const std::filesystem::path& file);

// The path part of a request target, percent-decoded ("/a%20b?x" -> "/a b"); nullopt when an escape is
// malformed.
std::optional<std::string> decode_target_path(std::string_view target);

}  // namespace kicklab::web
