// The run summary: one pretty-printed JSON document (settings, timings, key results).
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace bolus {

// Writes `summary` pretty-printed (2-space indent) to `path`, atomically.
void write_summary_json(const std::filesystem::path& path, const nlohmann::json& summary);

}  // namespace bolus
