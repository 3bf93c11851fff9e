// load_keyframes: the named column of a CSV table with comments; each kind of bad table is an
// InputError naming file:line and what is wrong.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "bolus/core/error.hpp"
#include "bolus/motion/profile.hpp"

using namespace bolus;
namespace fs = std::filesystem;

namespace {

// A CSV file in a per-test temporary folder, removed with the fixture.
class KeyframeCsv : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("bolus_keyframe_" + std::to_string(::getpid()) + "_" + info->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const std::string& name, const std::string& contents) {
        const fs::path path = dir_ / name;
        std::ofstream(path) << contents;
        return path;
    }

    // Runs load_keyframes and returns the InputError message ("" when it did not throw).
    std::string error_of(const fs::path& csv, const std::string& column) {
        ProfileConfig c;
        try {
            load_keyframes(c, csv, column);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    }

    fs::path dir_;
};

#define EXPECT_CONTAINS(text, part) \
    EXPECT_NE(std::string(text).find(part), std::string::npos) << "message: " << (text)

}  // namespace

TEST_F(KeyframeCsv, LoadsTheNamedColumnPastComments) {
    const auto csv = write("jaw.csv",
                           "# jaw opening, recorded\n"
                           "time, angle ,lateral\n"
                           "# first closure\n"
                           "0.0, 0.00, 1e-3\n"
                           "\n"
                           "0.25,0.10,2e-3\n"
                           "   # indented comment\n"
                           "0.5,-0.05,+3e-3\r\n");
    ProfileConfig c;
    c.kind = ProfileConfig::Kind::keyframes;
    load_keyframes(c, csv, "lateral");
    EXPECT_EQ(c.key_times, (std::vector<double>{0.0, 0.25, 0.5}));
    EXPECT_EQ(c.key_values, (std::vector<double>{1e-3, 2e-3, 3e-3}));
    load_keyframes(c, csv, "angle");
    EXPECT_EQ(c.key_values, (std::vector<double>{0.0, 0.10, -0.05}));

    const Profile p(c);
    EXPECT_EQ(p.value(0.25), 0.10);
}

TEST_F(KeyframeCsv, MissingColumnListsTheAvailableOnes) {
    const auto csv = write("t.csv", "# header next\ntime,angle,lateral\n0,0,0\n1,1,1\n");
    const std::string msg = error_of(csv, "vertical");
    EXPECT_CONTAINS(msg, csv.string() + ":2:");
    EXPECT_CONTAINS(msg, "'vertical'");
    EXPECT_CONTAINS(msg, "'angle', 'lateral'");
}

TEST_F(KeyframeCsv, FirstColumnMustBeTime) {
    const auto csv = write("t.csv", "t,angle\n0,0\n1,1\n");
    const std::string msg = error_of(csv, "angle");
    EXPECT_CONTAINS(msg, csv.string() + ":1:");
    EXPECT_CONTAINS(msg, "'time'");
}

TEST_F(KeyframeCsv, NonNumericCellNamesItsLine) {
    const auto csv = write("t.csv", "time,angle\n0,0\n# c\n1,abc\n2,1\n");
    const std::string msg = error_of(csv, "angle");
    EXPECT_CONTAINS(msg, csv.string() + ":4:");
    EXPECT_CONTAINS(msg, "'abc'");

    const auto bad_time = write("u.csv", "time,angle\n0,0\n1.5s,1\n");
    EXPECT_CONTAINS(error_of(bad_time, "angle"), bad_time.string() + ":3:");
    const auto empty_cell = write("v.csv", "time,angle\n0,0\n1,\n");
    EXPECT_CONTAINS(error_of(empty_cell, "angle"), empty_cell.string() + ":3:");
    const auto not_finite = write("w.csv", "time,angle\n0,0\n1,nan\n");
    EXPECT_CONTAINS(error_of(not_finite, "angle"), not_finite.string() + ":3:");
}

TEST_F(KeyframeCsv, ShortRowNamesItsLine) {
    const auto csv = write("t.csv", "time,angle,lateral\n0,0,0\n1,1\n");
    const std::string msg = error_of(csv, "angle");
    EXPECT_CONTAINS(msg, csv.string() + ":3:");
    EXPECT_CONTAINS(msg, "2 cells");
}

TEST_F(KeyframeCsv, TimesMustBeStrictlyIncreasing) {
    const auto csv = write("t.csv", "time,angle\n0,0\n0.5,1\n0.5,2\n");
    const std::string msg = error_of(csv, "angle");
    EXPECT_CONTAINS(msg, csv.string() + ":4:");
    EXPECT_CONTAINS(msg, "strictly increasing");
    const auto backwards = write("u.csv", "time,angle\n0,0\n1,1\n0.5,2\n");
    EXPECT_CONTAINS(error_of(backwards, "angle"), backwards.string() + ":4:");
}

TEST_F(KeyframeCsv, FewerThanTwoRows) {
    const auto one = write("one.csv", "time,angle\n0,0\n# end\n");
    const std::string msg = error_of(one, "angle");
    EXPECT_CONTAINS(msg, one.string() + ":3:");
    EXPECT_CONTAINS(msg, "at least 2");
    const auto none = write("none.csv", "time,angle\n");
    EXPECT_CONTAINS(error_of(none, "angle"), none.string() + ":1:");
    const auto empty = write("empty.csv", "# nothing\n");
    EXPECT_CONTAINS(error_of(empty, "angle"), empty.string() + ":1:");
}

TEST_F(KeyframeCsv, MissingFileIsAnInputError) {
    EXPECT_CONTAINS(error_of(dir_ / "absent.csv", "angle"), "absent.csv");
}

TEST_F(KeyframeCsv, ErrorLeavesTheConfigUntouched) {
    const auto csv = write("t.csv", "time,angle\n0,0\n1,x\n");
    ProfileConfig c;
    c.key_times = {5, 6};
    c.key_values = {7, 8};
    EXPECT_THROW(load_keyframes(c, csv, "angle"), InputError);
    EXPECT_EQ(c.key_times, (std::vector<double>{5, 6}));
    EXPECT_EQ(c.key_values, (std::vector<double>{7, 8}));
}
