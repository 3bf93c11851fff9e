#include "bolus/output/probe_table.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <sstream>
#include <stdexcept>

#include "bolus/core/error.hpp"
#include "bolus/core/file_io.hpp"

namespace bolus {
namespace {

std::string csv_quoted(const std::string& cell) {
    if (cell.find_first_of(",\"\n\r") == std::string::npos) return cell;
    std::string out = "\"";
    for (char c : cell) {
        if (c == '"') out += '"';
        out += c;
    }
    return out + '"';
}

std::string read_whole_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("cannot read the probe table {}", path.string()));
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

}  // namespace

ProbeTable::ProbeTable(std::filesystem::path path, std::vector<std::string> columns,
                       Existing existing)
    : path_(std::move(path)), columns_(std::move(columns)), existing_(existing) {
    if (columns_.empty()) throw std::invalid_argument("ProbeTable: no columns");
}

std::string ProbeTable::header_line(const std::vector<std::string>& columns) {
    std::string line;
    for (std::size_t c = 0; c < columns.size(); ++c) {
        if (c > 0) line += ',';
        line += csv_quoted(columns[c]);
    }
    return line;
}

void ProbeTable::open() {
    const std::string header = header_line(columns_);
    std::error_code ec;
    const bool has_content =
        std::filesystem::exists(path_, ec) && std::filesystem::file_size(path_, ec) > 0 && !ec;
    if (existing_ == Existing::append && has_content) {
        const std::string text = read_whole_file(path_);
        const std::string first_line = text.substr(0, text.find('\n'));
        if (first_line != header)
            throw InputError(
                fmt::format("probe table {}: its header '{}' differs from this run's columns '{}'",
                            path_.string(), first_line, header));
        if (text.back() != '\n')
            throw InputError(
                fmt::format("probe table {}: ends in a partial line (run "
                            "ProbeTable::truncate_after before resuming)",
                            path_.string()));
    } else {
        write_file_atomically(path_, header + '\n');
    }
    out_.open(path_, std::ios::binary | std::ios::app);
    if (!out_) throw std::runtime_error(fmt::format("cannot append to {}", path_.string()));
}

void ProbeTable::append(std::span<const double> row) {
    if (row.size() != columns_.size())
        throw std::invalid_argument(fmt::format("probe table {}: row of {} values for {} columns",
                                                path_.string(), row.size(), columns_.size()));
    if (!out_.is_open()) open();
    // {} is the shortest representation that parses back to the same double.
    const std::string line = fmt::format("{}\n", fmt::join(row, ","));
    out_.write(line.data(), static_cast<std::streamsize>(line.size()));
    out_.flush();
    if (!out_) throw std::runtime_error(fmt::format("error while writing {}", path_.string()));
}

void ProbeTable::truncate_after(const std::filesystem::path& path, double time) {
    if (!std::filesystem::exists(path)) return;
    const std::string text = read_whole_file(path);
    std::string kept;
    std::size_t line_number = 0;
    for (std::size_t begin = 0; begin < text.size();) {
        const std::size_t end = text.find('\n', begin);
        if (end == std::string::npos) break;  // a partial last line from a killed run
        const std::string_view line(text.data() + begin, end - begin);
        ++line_number;
        if (line_number == 1) {
            kept.append(line) += '\n';
        } else if (!line.empty()) {
            const std::string_view first = line.substr(0, line.find(','));
            double row_time = 0;
            const auto [ptr, ec] =
                std::from_chars(first.data(), first.data() + first.size(), row_time);
            if (ec != std::errc() || ptr != first.data() + first.size())
                throw InputError(fmt::format("probe table {}, line {}: time '{}' is not a number",
                                             path.string(), line_number, first));
            if (row_time <= time) kept.append(line) += '\n';
        }
        begin = end + 1;
    }
    write_file_atomically(path, kept);
}

}  // namespace bolus
