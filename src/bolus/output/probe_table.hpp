// ProbeTable: a CSV time series (probe values, forces, energies), one row per sample.
//
// The header line is written when the first row is appended. Rows are appended with one write
// and a flush each, so the table is current while the run goes on; rewriting the whole file
// per row (as core/file_io.hpp does for frames) would cost O(rows^2). A killed run can
// therefore leave at most a partial last line, which truncate_after() (run on resume) drops
// while it rewrites the table atomically. Numbers are written in the shortest form that
// parses back to the same double.
#pragma once

#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

namespace bolus {

class ProbeTable {
  public:
    // What the first append does with a file already at `path`.
    enum class Existing {
        replace,  // a fresh run: start the table anew (header only)
        append,   // a resumed run: the file's header must equal `columns`; rows are added to it
    };

    ProbeTable(std::filesystem::path path, std::vector<std::string> columns,
               Existing existing = Existing::replace);

    // Appends one row (row.size() == columns().size(), else std::invalid_argument) and flushes.
    // Throws std::runtime_error naming the file if it cannot be written, InputError if an
    // existing table's header does not match (Existing::append).
    void append(std::span<const double> row);

    const std::vector<std::string>& columns() const { return columns_; }
    const std::filesystem::path& path() const { return path_; }

    // Resume: keeps the header and the complete rows whose first column (the time) is <= time,
    // rewriting the file atomically. A missing file is left missing. Throws InputError naming
    // the file on a row whose time does not parse.
    static void truncate_after(const std::filesystem::path& path, double time);

    // The header line (no newline) for `columns`, CSV-quoted where needed.
    static std::string header_line(const std::vector<std::string>& columns);

  private:
    void open();

    std::filesystem::path path_;
    std::vector<std::string> columns_;
    Existing existing_;
    std::ofstream out_;  // open after the first append
};

}  // namespace bolus
