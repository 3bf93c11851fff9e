// The bolus scene file: every key declared once (scene_schema.cpp) with the schema mechanism of
// schema.hpp, read into a SceneConfig. The same declarations give docs/scene-reference.md.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "bolus/scene/scene_config.hpp"
#include "bolus/scene/schema.hpp"

namespace bolus {

// The declarations of the scene file, built once.
const schema::Table& scene_schema();

// Reads, overrides (`--set key=value` strings, applied before validation), validates and converts
// a scene file. Relative paths inside it resolve against the file's folder. Every problem found
// is reported together in one InputError, one `file:line:column: key: what` a line.
SceneConfig load_scene_file(const std::filesystem::path& file,
                            const std::vector<std::string>& overrides = {});

// The same for scene text: `source_name` names it in messages and SceneConfig::source_file;
// relative paths resolve against `base_dir` (left relative when it is empty).
SceneConfig load_scene_text(std::string_view toml, const std::string& source_name,
                            const std::filesystem::path& base_dir,
                            const std::vector<std::string>& overrides = {});

// The scene file reference (Markdown) generated from the declarations; docs/scene-reference.md
// holds a copy, checked by a test (`bolus scene-reference > docs/scene-reference.md` rewrites it).
std::string scene_reference_markdown();

}  // namespace bolus
