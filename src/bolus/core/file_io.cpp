#include "bolus/core/file_io.hpp"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

namespace bolus {

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    std::filesystem::path tmp = path;
    tmp += ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
        write(out);
        out.flush();
        if (!out) throw std::runtime_error(fmt::format("error while writing {}", tmp.string()));
    }
    std::filesystem::rename(tmp, path);
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
    write_file_atomically(path, [&](std::ostream& out) {
        out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    });
}

}  // namespace bolus
