#include "bolus/output/summary.hpp"

#include "bolus/core/file_io.hpp"

namespace bolus {

void write_summary_json(const std::filesystem::path& path, const nlohmann::json& summary) {
    write_file_atomically(path, summary.dump(2) + '\n');
}

}  // namespace bolus
