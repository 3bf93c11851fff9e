// Probe tables (CSV header and full-precision rows, resume truncation) and the JSON summary.
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bolus/core/error.hpp"
#include "bolus/output/probe_table.hpp"
#include "bolus/output/summary.hpp"

using namespace bolus;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
    return test_files::fresh_dir("output_probe_" + name);
}
using test_files::read_file;

}  // namespace

TEST(ProbeTable, HeaderAndFullPrecisionRows) {
    const fs::path dir = fresh_dir("rows");
    const fs::path csv = dir / "probes" / "force.csv";
    {
        ProbeTable table(csv, {"time", "force_z", "energy"});
        EXPECT_FALSE(fs::exists(csv)) << "nothing is written before the first row";
        const double third = 1.0 / 3.0;
        table.append(std::vector<double>{0, third, -1e-300});
        EXPECT_EQ(read_file(csv), "time,force_z,energy\n0,0.3333333333333333,-1e-300\n")
            << "each row is flushed at once";
        table.append(std::vector<double>{0.1 + 0.2, 5e-324, 123456789.125});
    }
    const std::string text = read_file(csv);
    std::istringstream lines(text);
    std::string header, row1, row2;
    std::getline(lines, header);
    std::getline(lines, row1);
    std::getline(lines, row2);
    EXPECT_EQ(header, "time,force_z,energy");
    EXPECT_EQ(row2, "0.30000000000000004,5e-324,123456789.125");
    // Every value parses back to the same double.
    EXPECT_EQ(std::stod(row1.substr(row1.find(',') + 1)), 1.0 / 3.0);
}

TEST(ProbeTable, ReplacesAnOldTableByDefault) {
    const fs::path dir = fresh_dir("replace");
    const fs::path csv = dir / "p.csv";
    std::ofstream(csv) << "old,header\n1,2\n";
    ProbeTable table(csv, {"time", "p"});
    table.append(std::vector<double>{0.5, 2});
    EXPECT_EQ(read_file(csv), "time,p\n0.5,2\n");
}

TEST(ProbeTable, QuotesAwkwardColumnNames) {
    EXPECT_EQ(ProbeTable::header_line({"time", "force, z", "say \"hi\""}),
              "time,\"force, z\",\"say \"\"hi\"\"\"");
}

TEST(ProbeTable, RejectsRowOfWrongSize) {
    const fs::path dir = fresh_dir("size");
    ProbeTable table(dir / "p.csv", {"time", "p"});
    EXPECT_THROW(table.append(std::vector<double>{1}), std::invalid_argument);
}

TEST(ProbeTable, TruncateAfterKeepsHeaderAndEarlierRows) {
    const fs::path dir = fresh_dir("truncate");
    const fs::path csv = dir / "p.csv";
    {
        ProbeTable table(csv, {"time", "p"});
        for (int i = 0; i <= 5; ++i) table.append(std::vector<double>{0.1 * i, double(i)});
    }
    // A killed run leaves a partial line.
    std::ofstream(csv, std::ios::app) << "0.6,1.2345";
    ProbeTable::truncate_after(csv, 0.1 * 3);
    EXPECT_EQ(read_file(csv), "time,p\n0,0\n0.1,1\n0.2,2\n0.30000000000000004,3\n");
    EXPECT_FALSE(fs::exists(dir / "p.csv.tmp"));

    // Resume: the table continues after the kept rows, with no second header.
    ProbeTable resumed(csv, {"time", "p"}, ProbeTable::Existing::append);
    resumed.append(std::vector<double>{0.4, 4});
    EXPECT_EQ(read_file(csv), "time,p\n0,0\n0.1,1\n0.2,2\n0.30000000000000004,3\n0.4,4\n");

    ProbeTable::truncate_after(csv, -1);
    EXPECT_EQ(read_file(csv), "time,p\n");
}

TEST(ProbeTable, TruncateAfterOfMissingFileDoesNothing) {
    const fs::path dir = fresh_dir("missing");
    ProbeTable::truncate_after(dir / "none.csv", 1.0);
    EXPECT_FALSE(fs::exists(dir / "none.csv"));
}

TEST(ProbeTable, AppendModeStartsAMissingTable) {
    const fs::path dir = fresh_dir("append_missing");
    ProbeTable table(dir / "p.csv", {"time", "p"}, ProbeTable::Existing::append);
    table.append(std::vector<double>{1, 2});
    EXPECT_EQ(read_file(dir / "p.csv"), "time,p\n1,2\n");
}

TEST(ProbeTable, AppendModeRejectsOtherColumns) {
    const fs::path dir = fresh_dir("append_other");
    const fs::path csv = dir / "p.csv";
    std::ofstream(csv) << "time,q\n1,2\n";
    ProbeTable table(csv, {"time", "p"}, ProbeTable::Existing::append);
    try {
        table.append(std::vector<double>{1, 2});
        FAIL() << "no throw";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(csv.string()), std::string::npos);
    }
    EXPECT_EQ(read_file(csv), "time,q\n1,2\n");
}

TEST(ProbeTable, TruncateAfterRejectsGarbledTime) {
    const fs::path dir = fresh_dir("garbled");
    const fs::path csv = dir / "p.csv";
    std::ofstream(csv) << "time,p\n0,1\nxyz,2\n";
    try {
        ProbeTable::truncate_after(csv, 1);
        FAIL() << "no throw";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(csv.string()), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos);
    }
}

TEST(OutputSummary, WritesPrettyJsonAtomically) {
    const fs::path dir = fresh_dir("summary");
    const nlohmann::json summary = {{"steps", 1200}, {"max_force", 0.1 + 0.2}, {"scene", "a"}};
    write_summary_json(dir / "summary.json", summary);
    const std::string text = read_file(dir / "summary.json");
    EXPECT_NE(text.find("\n  \"steps\": 1200"), std::string::npos);
    EXPECT_EQ(nlohmann::json::parse(text), summary);
    EXPECT_FALSE(fs::exists(dir / "summary.json.tmp"));
}
