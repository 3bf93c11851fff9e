// The scene files of scenes/, compiled into bolus_core: the definition is generated at build time
// by embed_scenes.cmake (see CMakeLists.txt). Use builtin_scenes.hpp rather than this.
#pragma once

#include <span>
#include <string_view>

namespace bolus::embedded {

struct SceneFile {
    std::string_view name;  // the file name without `.toml`
    std::string_view text;  // the file's contents
};

// Sorted by name.
std::span<const SceneFile> scene_files();

}  // namespace bolus::embedded
