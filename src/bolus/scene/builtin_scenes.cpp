#include "bolus/scene/builtin_scenes.hpp"

#include <filesystem>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "bolus/core/error.hpp"
#include "bolus/scene/embedded_scenes.hpp"
#include "bolus/scene/scene_schema.hpp"

namespace bolus {

std::vector<std::string> builtin_scene_names() {
    std::vector<std::string> names;
    for (const auto& scene : embedded::scene_files()) names.emplace_back(scene.name);
    return names;
}

std::optional<std::string_view> builtin_scene_text(std::string_view name) {
    for (const auto& scene : embedded::scene_files())
        if (scene.name == name) return scene.text;
    return std::nullopt;
}

SceneConfig load_scene(const std::string& file_or_builtin,
                       const std::vector<std::string>& overrides) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(file_or_builtin, ec))
        return load_scene_file(file_or_builtin, overrides);
    if (auto text = builtin_scene_text(file_or_builtin))
        return load_scene_text(*text, "builtin:" + file_or_builtin, std::filesystem::current_path(),
                               overrides);
    throw InputError(
        fmt::format("{}: no such scene file, and no built-in scene of that name "
                    "(built-in scenes: {})",
                    file_or_builtin, fmt::join(builtin_scene_names(), ", ")));
}

}  // namespace bolus
