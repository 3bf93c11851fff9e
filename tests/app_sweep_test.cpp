// `bolus sweep` end to end: a tiny tank with three variants (two valid, one with an unknown
// key) runs the valid two as `bolus run` processes, reports the bad one failed without running
// it, and gathers the probe tables; bad input to the sweep itself is an InputError.
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <chrono>
#include <thread>

#include "bolus/app/sweep.hpp"
#include "bolus/core/error.hpp"

using namespace bolus;
namespace fs = std::filesystem;

namespace {

// A 0.1 x 0.2 x 0.2 m column at dx = 0.02 m (500 particles) in a small open tank.
constexpr const char* tank_scene = R"([scene]
name = "sweep-tank"

[simulation]
end_time = 0.01
output_interval = 0.002
spacing = 0.02
max_speed = 2.0
domain_min = [-0.1, -0.1, -0.1]
domain_max = [0.5, 0.3, 0.5]

[[fluid]]
name = "water"
region = { shape = "box", min = [0, 0, 0], max = [0.1, 0.2, 0.2] }

[[wall]]
name = "tank"
box = { min = [0, 0, 0], max = [0.4, 0.2, 0.3], open = ["+z"] }
flip_normals = true
)";

constexpr const char* tank_variants = R"(
[[variant]]
name = "thin"
set = ["fluid[0].viscosity=1e-3"]

[[variant]]
name = "thick"
set = ["fluid[0].viscosity=0.05", "wall[0].work_point=[0, 0, 0]"]

[[variant]]
name = "bad"
set = ["fluid[0].viscosityy=1"]
)";

fs::path write_scene(const fs::path& dir, const std::string& text) {
    const fs::path file = dir / "scene.toml";
    std::ofstream(file) << text;
    return file;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::vector<std::string> fields_of(const std::string& line) {
    std::vector<std::string> fields;
    std::istringstream in(line);
    for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    return fields;
}

fs::path bolus_binary() {
    return fs::read_symlink("/proc/self/exe").parent_path() / "bolus";
}

// A quiet sweep of the tank and its variants in `dir`, run by the bolus beside the tests.
SweepOptions tank_sweep(const fs::path& dir) {
    SweepOptions options;
    options.scene = write_scene(dir, std::string(tank_scene) + tank_variants).string();
    options.out_dir = dir / "out";
    options.executable = bolus_binary();
    options.quiet = true;
    return options;
}

}  // namespace

TEST(Sweep, RunsValidVariantsReportsBadOneAndGathersProbes) {
    if (!fs::exists(bolus_binary())) GTEST_SKIP() << "no bolus binary beside the tests";
    const fs::path dir = test_files::fresh_dir("sweep_run");
    SweepOptions options;
    options.scene = write_scene(dir, std::string(tank_scene) + tank_variants).string();
    options.out_dir = dir / "out";
    options.executable = bolus_binary();
    options.end_time = 0.006;
    options.quiet = true;
    EXPECT_EQ(run_sweep(options), sweep_exit_some_failed);

    for (const char* ran : {"thin", "thick"}) {
        EXPECT_TRUE(fs::exists(options.out_dir / ran / "probes.csv")) << ran;
        EXPECT_TRUE(fs::exists(options.out_dir / ran / "log.txt")) << ran;
    }
    EXPECT_FALSE(fs::exists(options.out_dir / "bad" / "probes.csv"));

    // sweep.csv: the variant column first, both valid variants' rows, the union of columns
    // (only "thick" has a work point, so "thin" rows leave tank_work empty).
    const auto rows = lines_of(test_files::read_file(options.out_dir / "sweep.csv"));
    ASSERT_GT(rows.size(), 2u);
    const auto header = fields_of(rows[0]);
    ASSERT_GE(header.size(), 3u);
    EXPECT_EQ(header[0], "variant");
    EXPECT_EQ(header[1], "time");
    const auto work = std::find(header.begin(), header.end(), "tank_work");
    ASSERT_NE(work, header.end());
    const auto work_at = static_cast<std::size_t>(work - header.begin());
    int thin_rows = 0, thick_rows = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const auto f = fields_of(rows[i]);
        ASSERT_EQ(f.size(), header.size()) << rows[i];
        if (f[0] == "thin") {
            ++thin_rows;
            EXPECT_EQ(f[work_at], "");
        } else if (f[0] == "thick") {
            ++thick_rows;
            EXPECT_NE(f[work_at], "");
        } else {
            ADD_FAILURE() << "unexpected row " << rows[i];
        }
    }
    EXPECT_GE(thin_rows, 2);
    EXPECT_GE(thick_rows, 2);

    // sweep_summary.csv: one row a variant, in the scene's order, with its status.
    const auto summary = lines_of(test_files::read_file(options.out_dir / "sweep_summary.csv"));
    ASSERT_EQ(summary.size(), 4u);
    const auto columns = fields_of(summary[0]);
    EXPECT_EQ(columns[1], "status");
    EXPECT_NE(std::find(columns.begin(), columns.end(), "kinetic_energy_max"), columns.end());
    EXPECT_NE(std::find(columns.begin(), columns.end(), "max_speed_final"), columns.end());
    EXPECT_EQ(std::find(columns.begin(), columns.end(), "time_max"), columns.end());
    EXPECT_EQ(summary[1].rfind("thin,ok,0,", 0), 0u) << summary[1];
    EXPECT_EQ(summary[2].rfind("thick,ok,0,", 0), 0u) << summary[2];
    EXPECT_EQ(summary[3].rfind("bad,failed,", 0), 0u) << summary[3];

    // sweep.json: the bad variant's error names the file, its line and the key.
    const std::string json = test_files::read_file(options.out_dir / "sweep.json");
    EXPECT_NE(json.find("viscosityy"), std::string::npos);
    const auto scene_lines = lines_of(std::string(tank_scene) + tank_variants);
    const auto bad_set = std::find_if(scene_lines.begin(), scene_lines.end(), [](const auto& l) {
        return l.find("viscosityy") != std::string::npos;
    });
    const auto bad_set_line = bad_set - scene_lines.begin() + 1;
    EXPECT_NE(json.find(fmt::format("scene.toml:{}: variant \\\"bad\\\"", bad_set_line)),
              std::string::npos)
        << json;
}

namespace {

nlohmann::json read_json(const fs::path& file) {
    return nlohmann::json::parse(test_files::read_file(file));
}

void write_json(const fs::path& file, const nlohmann::json& j) {
    std::ofstream(file) << j.dump(2);
}

std::string status_of(const nlohmann::json& sweep, const std::string& name) {
    for (const auto& v : sweep.at("variants"))
        if (v.at("name") == name) return v.at("status");
    return "absent";
}

// The time of the last row of a run's probes.csv.
double last_probe_time(const fs::path& run) {
    const auto rows = lines_of(test_files::read_file(run / "probes.csv"));
    return rows.size() < 2 ? -1.0 : std::stod(fields_of(rows.back())[0]);
}

}  // namespace

// sweep.json is there from the start; a resumed sweep keeps the variants that ended and
// continues an interrupted one from its checkpoint, to the sweep's end time.
TEST(Sweep, ResumeKeepsEndedVariantsAndContinuesAnInterruptedOne) {
    if (!fs::exists(bolus_binary())) GTEST_SKIP() << "no bolus binary beside the tests";
    const fs::path dir = test_files::fresh_dir("sweep_resume");
    SweepOptions options = tank_sweep(dir);
    options.end_time = 0.004;
    ASSERT_EQ(run_sweep(options), sweep_exit_some_failed);  // "bad" does not load
    const fs::path json_file = options.out_dir / "sweep.json";
    // As if the sweep had been stopped in "thick" and asked for a longer run.
    nlohmann::json sweep = read_json(json_file);
    sweep["options"]["end_time"] = 0.008;
    for (auto& v : sweep["variants"])
        if (v["name"] == "thick") v["status"] = "interrupted";
    write_json(json_file, sweep);
    const std::string thin_probes = test_files::read_file(options.out_dir / "thin" / "probes.csv");

    SweepOptions resume;
    resume.resume = options.out_dir;
    resume.executable = bolus_binary();
    resume.quiet = true;
    EXPECT_EQ(run_sweep(resume), sweep_exit_some_failed);
    EXPECT_EQ(test_files::read_file(options.out_dir / "thin" / "probes.csv"), thin_probes);
    EXPECT_NEAR(last_probe_time(options.out_dir / "thick"), 0.008, 1e-3);
    const auto thick = read_json(options.out_dir / "thick" / "summary.json");
    EXPECT_NE(thick.at("resumed_from").get<std::string>(), "");  // continued, not restarted
    sweep = read_json(json_file);
    EXPECT_EQ(status_of(sweep, "thin"), "ok");
    EXPECT_EQ(status_of(sweep, "thick"), "ok");
    EXPECT_EQ(status_of(sweep, "bad"), "failed");
    const auto summary = lines_of(test_files::read_file(options.out_dir / "sweep_summary.csv"));
    ASSERT_EQ(summary.size(), 4u);
    EXPECT_EQ(summary[2].rfind("thick,ok,0,", 0), 0u) << summary[2];
}

// A stop asked of a running sweep reaches its running variant, which writes a checkpoint;
// the sweep starts no more, says so in sweep.json, and --resume finishes both.
TEST(Sweep, AStopInterruptsTheRunningVariantAndResumeFinishesTheSweep) {
    if (!fs::exists(bolus_binary())) GTEST_SKIP() << "no bolus binary beside the tests";
    const fs::path dir = test_files::fresh_dir("sweep_stop");
    SweepOptions options = tank_sweep(dir);
    options.end_time = 100.0;  // far beyond where the stop comes
    options.only = {"thin", "thick"};
    options.jobs = 1;
    int rc = -1;
    std::thread sweep_thread([&] { rc = run_sweep(options); });
    const fs::path thin = options.out_dir / "thin";
    for (int k = 0; k < 3000 && !(fs::exists(thin / "probes.csv") && last_probe_time(thin) > 0);
         ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    request_sweep_stop();
    sweep_thread.join();
    EXPECT_EQ(rc, sweep_exit_interrupted);
    const fs::path json_file = options.out_dir / "sweep.json";
    nlohmann::json sweep = read_json(json_file);
    EXPECT_EQ(status_of(sweep, "thin"), "interrupted");
    EXPECT_EQ(status_of(sweep, "thick"), "pending");
    EXPECT_NE(test_files::read_file(thin / "log.txt").find("interrupted at"), std::string::npos);
    const double stopped_at = last_probe_time(thin);
    ASSERT_GT(stopped_at, 0);
    ASSERT_LT(stopped_at, 50.0);

    // Resume to a little past the stop (the sweep's own 100 s would take minutes).
    sweep["options"]["end_time"] = stopped_at + 0.004;
    write_json(json_file, sweep);
    SweepOptions resume;
    resume.resume = options.out_dir;
    resume.executable = bolus_binary();
    resume.quiet = true;
    EXPECT_EQ(run_sweep(resume), 0);
    sweep = read_json(json_file);
    EXPECT_EQ(status_of(sweep, "thin"), "ok");
    EXPECT_EQ(status_of(sweep, "thick"), "ok");
    EXPECT_NE(read_json(thin / "summary.json").at("resumed_from").get<std::string>(), "");
    EXPECT_EQ(
        read_json(options.out_dir / "thick" / "summary.json").at("resumed_from").get<std::string>(),
        "");
    EXPECT_NEAR(last_probe_time(thin), stopped_at + 0.004, 2.5e-3);
    // The first run's log is kept, the resumed run's added after it.
    EXPECT_NE(test_files::read_file(thin / "log.txt").find("interrupted at"), std::string::npos);
}

// A sweep started with --only grows on resume by the variants added: the ended one is kept,
// the added one runs, and sweep.json names both; an unknown or repeated name is an error.
TEST(Sweep, ResumeWithAddRunsTheAddedVariantsAndKeepsTheEndedOnes) {
    if (!fs::exists(bolus_binary())) GTEST_SKIP() << "no bolus binary beside the tests";
    const fs::path dir = test_files::fresh_dir("sweep_add");
    SweepOptions options = tank_sweep(dir);
    options.end_time = 0.004;
    options.only = {"thin"};
    ASSERT_EQ(run_sweep(options), 0);
    const std::string thin_probes = test_files::read_file(options.out_dir / "thin" / "probes.csv");

    SweepOptions resume;
    resume.resume = options.out_dir;
    resume.executable = bolus_binary();
    resume.quiet = true;
    resume.add = {"thick"};
    EXPECT_EQ(run_sweep(resume), 0);
    EXPECT_EQ(test_files::read_file(options.out_dir / "thin" / "probes.csv"), thin_probes);
    EXPECT_NEAR(last_probe_time(options.out_dir / "thick"), 0.004, 1e-3);
    const nlohmann::json sweep = read_json(options.out_dir / "sweep.json");
    EXPECT_EQ(status_of(sweep, "thin"), "ok");
    EXPECT_EQ(status_of(sweep, "thick"), "ok");
    EXPECT_EQ(sweep["options"]["only"], nlohmann::json({"thin", "thick"}));
    EXPECT_EQ(lines_of(test_files::read_file(options.out_dir / "sweep_summary.csv")).size(), 3u);

    for (const auto& [name, message] : {std::pair{"thick", "is in the sweep already"},
                                        std::pair{"nope", "no variant \"nope\""}}) {
        resume.add = {name};
        try {
            run_sweep(resume);
            ADD_FAILURE() << "expected an InputError for " << name;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
        }
    }
}

TEST(Sweep, ResumeOfAFolderWithoutSweepJsonIsAnInputError) {
    const fs::path dir = test_files::fresh_dir("sweep_resume_none");
    SweepOptions options;
    options.resume = dir;
    try {
        run_sweep(options);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no sweep.json"), std::string::npos) << e.what();
    }
    std::ofstream(dir / "sweep.json") << R"({"options": {"scene": "x"}})";
    try {
        run_sweep(options);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("sweep.json is damaged"), std::string::npos)
            << e.what();
    }
}

TEST(Sweep, FailedProcessesAreReportedWithExitCodeAndLog) {
    // A stand-in for bolus: one variant's run breaks down (exit 2), the other's is killed.
    const fs::path dir = test_files::fresh_dir("sweep_fail");
    const fs::path fake = dir / "fake-bolus";
    std::ofstream(fake) << "#!/bin/sh\n"
                           "case \"$*\" in *killed*) kill -KILL $$ ;; esac\n"
                           "echo \"numerical failure: particle 7 left the domain\" >&2\n"
                           "exit 2\n";
    fs::permissions(fake, fs::perms::owner_all);
    SweepOptions options;
    options.scene = write_scene(dir, std::string(tank_scene) + R"(
[[variant]]
name = "broken"
set = []

[[variant]]
name = "killed"
set = ["fluid[0].viscosity=0.01"]
)")
                        .string();
    options.out_dir = dir / "out";
    options.executable = fake;
    options.quiet = true;
    EXPECT_EQ(run_sweep(options), sweep_exit_some_failed);
    const auto summary = lines_of(test_files::read_file(options.out_dir / "sweep_summary.csv"));
    ASSERT_EQ(summary.size(), 3u);
    EXPECT_EQ(summary[1].rfind("broken,failed,2,", 0), 0u) << summary[1];
    EXPECT_EQ(summary[2].rfind("killed,failed,137,", 0), 0u) << summary[2];
    const std::string json = test_files::read_file(options.out_dir / "sweep.json");
    EXPECT_NE(json.find("exited with code 2"), std::string::npos) << json;
    EXPECT_NE(json.find("particle 7 left the domain"), std::string::npos) << json;
    EXPECT_NE(json.find("killed by signal 9"), std::string::npos) << json;
    // No probes anywhere: sweep.csv is the header alone.
    EXPECT_EQ(lines_of(test_files::read_file(options.out_dir / "sweep.csv")).size(), 1u);
}

TEST(Sweep, OnlyWithAnUnknownVariantIsAnInputError) {
    const fs::path dir = test_files::fresh_dir("sweep_only");
    SweepOptions options;
    options.scene = write_scene(dir, std::string(tank_scene) + tank_variants).string();
    options.out_dir = dir / "out";
    options.only = {"thin", "nope"};
    try {
        run_sweep(options);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("nope"), std::string::npos) << message;
        EXPECT_NE(message.find("thin, thick, bad"), std::string::npos) << message;
    }
    EXPECT_FALSE(fs::exists(options.out_dir));
}

TEST(Sweep, SceneWithoutVariantsIsAnInputError) {
    const fs::path dir = test_files::fresh_dir("sweep_none");
    SweepOptions options;
    options.scene = write_scene(dir, tank_scene).string();
    options.out_dir = dir / "out";
    try {
        run_sweep(options);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("scene.toml"), std::string::npos) << message;
        EXPECT_NE(message.find("[[variant]]"), std::string::npos) << message;
    }
}

TEST(Sweep, ListPrintsTheVariantsAndRunsNothing) {
    const fs::path dir = test_files::fresh_dir("sweep_list");
    SweepOptions options;
    options.scene = write_scene(dir, std::string(tank_scene) + tank_variants).string();
    options.out_dir = dir / "out";
    options.list_only = true;
    testing::internal::CaptureStdout();
    const int rc = run_sweep(options);
    std::fflush(stdout);
    const std::string printed = testing::internal::GetCapturedStdout();
    EXPECT_EQ(rc, 0);
    EXPECT_NE(printed.find("thick"), std::string::npos) << printed;
    EXPECT_NE(printed.find("fluid[0].viscosity=0.05"), std::string::npos) << printed;
    EXPECT_FALSE(fs::exists(options.out_dir));
}
