// The built-in scenes: the TOML files of scenes/, compiled into the program so that
// `bolus run dam-break` works from any folder.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bolus/scene/scene_config.hpp"

namespace bolus {

// The names of the built-in scenes (their file names without `.toml`), sorted.
std::vector<std::string> builtin_scene_names();

// The TOML text of a built-in scene; nullopt for an unknown name.
std::optional<std::string_view> builtin_scene_text(std::string_view name);

// Loads `file_or_builtin`: an existing file wins; else a built-in scene of that name (source
// "builtin:<name>", relative paths against the current folder); else an InputError that lists
// the built-in names. `overrides` are `--set key=value` strings.
SceneConfig load_scene(const std::string& file_or_builtin,
                       const std::vector<std::string>& overrides = {});

}  // namespace bolus
