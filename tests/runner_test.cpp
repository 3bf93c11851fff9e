// `bolus run` end to end: every built-in scene runs a few steps into an output folder, and a
// run stopped after a checkpoint and resumed ends bitwise identical to an uninterrupted one.
#include <gtest/gtest.h>

#include <set>

#include "test_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "bolus/core/error.hpp"
#include "bolus/scene/builtin_scenes.hpp"
#include "bolus/sim/runner.hpp"

using namespace bolus;
namespace fs = std::filesystem;

namespace {

using test_files::read_file;
std::string read(const fs::path& p) {
    return read_file(p);
}

fs::path fresh_dir(const std::string& name) {
    const fs::path dir = test_files::fresh_dir("runner_" + name);
    fs::remove_all(dir);  // the runner creates it
    return dir;
}

// A scene run uninterrupted to `end_time` into a fresh folder `name`.
RunOptions run_whole(const SceneSource& source, const std::string& name, double end_time) {
    RunOptions whole;
    whole.out_dir = fresh_dir(name);
    whole.quiet = true;
    whole.end_time = end_time;
    run_scene(source, whole);
    return whole;
}

}  // namespace

TEST(Runner, EveryBuiltinSceneRunsAFewSteps) {
    // The paper's scenes at a coarse resolution (their full-size counts: scene_paper_test.cpp).
    const std::set<std::string> paper = {"saliva-tongue", "jelly-bean-bite", "jelly-baby-chew",
                                         "candy-bite", "candy-crush"};
    for (const std::string& name : builtin_scene_names()) {
        RunOptions options;
        options.out_dir = fresh_dir("smoke_" + name);
        options.quiet = true;
        options.stop_after_steps = 3;
        std::vector<std::string> overrides;
        if (paper.count(name)) overrides.push_back("simulation.resolution_factor=3");
        const SceneSource source = read_scene_source(name, overrides);
        const RunResult r = run_scene(source, options);
        EXPECT_EQ(r.steps, 3) << name;
        EXPECT_GT(r.particles, 0u) << name;
        EXPECT_TRUE(fs::exists(options.out_dir / "run.pvd")) << name;
        EXPECT_TRUE(fs::exists(options.out_dir / "frames" / "particles_000000.vtu")) << name;
        EXPECT_TRUE(fs::exists(options.out_dir / "probes.csv")) << name;
        const std::string summary = read(options.out_dir / "summary.json");
        EXPECT_NE(summary.find("\"status\": \"stopped\""), std::string::npos) << name;
        // The resolved scene lists defaults the file left out, e.g. the penalty exponents.
        EXPECT_NE(summary.find("\"p1\": 12"), std::string::npos) << name;
        fs::remove_all(options.out_dir);
    }
}

TEST(Runner, ResumedRunMatchesUninterruptedBitwise) {
    const SceneSource source = read_scene_source(
        "hydrostatic", {"simulation.spacing=0.02", "output.checkpoint_every_steps=25",
                        "simulation.output_interval=0.005"});
    const RunOptions whole = run_whole(source, "whole", 0.03);

    RunOptions part = whole;
    part.out_dir = fresh_dir("part");
    part.stop_after_steps = 60;  // "killed" after the checkpoint at step 50
    run_scene(source, part);
    RunOptions rest;
    rest.quiet = true;
    const RunResult resumed = resume_run(part.out_dir, rest);
    EXPECT_TRUE(resumed.finished);

    // The final checkpoints (written at the end of each run) are the same bytes.
    auto last = [](const fs::path& dir) {
        fs::path best;
        for (const auto& e : fs::directory_iterator(dir / "checkpoints"))
            if (best.empty() || e.path() > best) best = e.path();
        return best;
    };
    ASSERT_EQ(last(whole.out_dir).filename(), last(part.out_dir).filename());
    EXPECT_EQ(read(last(whole.out_dir)), read(last(part.out_dir)));
    EXPECT_EQ(read(whole.out_dir / "probes.csv"), read(part.out_dir / "probes.csv"));
    EXPECT_EQ(read(whole.out_dir / "run.pvd"), read(part.out_dir / "run.pvd"));
    fs::remove_all(whole.out_dir);
    fs::remove_all(part.out_dir);
}

TEST(Runner, AnEndTimeBetweenOutputTimesWritesTheLastStateToo) {
    // Frames every 5 ms, the run to 12 ms: frames at 0, 5, 10 and at the end (about 12 ms),
    // with a probe row for each.
    const SceneSource source = read_scene_source(
        "hydrostatic", {"simulation.spacing=0.02", "simulation.output_interval=0.005"});
    const RunOptions whole = run_whole(source, "between", 0.012);
    EXPECT_TRUE(fs::exists(whole.out_dir / "frames" / "particles_000003.vtu"));
    EXPECT_FALSE(fs::exists(whole.out_dir / "frames" / "particles_000004.vtu"));
    std::istringstream probes(read(whole.out_dir / "probes.csv"));
    std::string line, last;
    int rows = -1;  // the header
    while (std::getline(probes, line)) {
        ++rows;
        last = line;
    }
    EXPECT_EQ(rows, 4);
    const double t_last = std::stod(last.substr(0, last.find(',')));
    EXPECT_GE(t_last, 0.012);
    EXPECT_LT(t_last, 0.013);
    // An end time on an output time adds nothing: frames at 0, 5 and 10 ms.
    const RunOptions on = run_whole(source, "on", 0.01);
    EXPECT_TRUE(fs::exists(on.out_dir / "frames" / "particles_000002.vtu"));
    EXPECT_FALSE(fs::exists(on.out_dir / "frames" / "particles_000003.vtu"));
    fs::remove_all(whole.out_dir);
    fs::remove_all(on.out_dir);
}

TEST(Runner, AStopRequestWritesACheckpointAndTheRunResumesBitwise) {
    // What SIGINT and SIGTERM do during a run (their handler calls request_stop): the run
    // stops after its step, checkpoints, says "interrupted", and resumes to the same end.
    const SceneSource source = read_scene_source(
        "hydrostatic", {"simulation.spacing=0.02", "simulation.output_interval=0.005"});
    const RunOptions whole = run_whole(source, "whole_uninterrupted", 0.02);

    RunOptions part = whole;
    part.out_dir = fresh_dir("interrupted");
    request_stop();  // made before the run: it stops after its first step
    const RunResult stopped = run_scene(source, part);
    EXPECT_TRUE(stopped.interrupted);
    EXPECT_FALSE(stopped.finished);
    EXPECT_EQ(stopped.steps, 1);
    EXPECT_TRUE(fs::exists(part.out_dir / "checkpoints" / "step_000000000001.bin"));
    EXPECT_NE(read(part.out_dir / "summary.json").find("\"status\": \"interrupted\""),
              std::string::npos);
    RunOptions rest;
    rest.quiet = true;
    const RunResult resumed = resume_run(part.out_dir, rest);
    EXPECT_TRUE(resumed.finished);
    EXPECT_FALSE(resumed.interrupted);  // the request was used up
    EXPECT_EQ(read(whole.out_dir / "probes.csv"), read(part.out_dir / "probes.csv"));
    fs::remove_all(whole.out_dir);
    fs::remove_all(part.out_dir);
}

TEST(Runner, UnknownSceneListsTheBuiltins) {
    try {
        read_scene_source("no-such-scene", {});
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("dam-break"), std::string::npos) << e.what();
    }
}

TEST(Runner, ResumeWithoutCheckpointIsAnInputError) {
    const fs::path dir = fresh_dir("empty");
    fs::create_directories(dir);
    EXPECT_THROW(resume_run(dir, RunOptions{}), InputError);
    fs::remove_all(dir);
}

// A run.json that parses but lacks a key (or has one of the wrong type) names the file.
TEST(Runner, ResumeFromADamagedRunJsonNamesTheFile) {
    const fs::path dir = fresh_dir("damaged");
    fs::create_directories(dir);
    for (const char* text : {R"({})", R"({"scene_text": 3})", "{not json"}) {
        std::ofstream(dir / "run.json") << text;
        try {
            resume_run(dir, RunOptions{});
            FAIL() << "expected an InputError for " << text;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("run.json is damaged"), std::string::npos)
                << e.what();
        }
    }
    fs::remove_all(dir);
}

// A solid scene (gummy with a brittle candy core under a platen) resumed from a checkpoint
// ends bitwise identical to the uninterrupted run: the stress, plastic strain and damage fields
// are checkpointed, the flaws are drawn again from the same seed.
TEST(Runner, SolidSceneResumesBitwiseAndReportsSolidProbes) {
    const SceneSource source = read_scene_source(
        "gummy-squeeze", {"simulation.spacing=0.001", "output.checkpoint_every_steps=20",
                          "simulation.output_interval=0.0001"});
    RunOptions whole;
    whole.out_dir = fresh_dir("solid_whole");
    whole.quiet = true;
    whole.end_time = 0.0003;
    run_scene(source, whole);
    RunOptions part = whole;
    part.out_dir = fresh_dir("solid_part");
    part.stop_after_steps = 30;
    run_scene(source, part);
    RunOptions rest;
    rest.quiet = true;
    EXPECT_TRUE(resume_run(part.out_dir, rest).finished);
    auto last = [](const fs::path& dir) {
        fs::path best;
        for (const auto& e : fs::directory_iterator(dir / "checkpoints"))
            if (best.empty() || e.path() > best) best = e.path();
        return best;
    };
    EXPECT_EQ(read(last(whole.out_dir)), read(last(part.out_dir)));
    const std::string probes = read(whole.out_dir / "probes.csv");
    EXPECT_EQ(probes, read(part.out_dir / "probes.csv"));
    for (const char* column : {"platen_Fz", "elastic_energy", "artificial_viscosity_heat",
                               "fragments", "largest_fragment_fraction", "gummy_von_mises_max",
                               "gummy_plastic_strain_mean", "mid_slab_damage_max"})
        EXPECT_NE(probes.find(column), std::string::npos) << column;
    const std::string frame = read(whole.out_dir / "frames" / "particles_000001.vtu");
    for (const char* field : {"deviatoric_stress", "von_mises", "principal_stress",
                              "plastic_strain", "damage", "active_flaws", "fragment", "material"})
        EXPECT_NE(frame.find(std::string("Name=\"") + field + "\""), std::string::npos) << field;
    fs::remove_all(whole.out_dir);
    fs::remove_all(part.out_dir);
}

// A run that loses most of its particles out of the domain finishes, but says so: a warning in
// summary.json (and on stderr). Here a gel ball flies out and a smaller one stays.
TEST(Runner, LosingMostParticlesIsAWarningInTheSummary) {
    const fs::path dir = fresh_dir("most_removed");
    const fs::path scene = test_files::fresh_dir("runner_most_removed_scene") / "escape.toml";
    std::ofstream(scene) << test_files::escape_scene
                         << "end_time = 0.015\noutput_interval = 0.015\n";
    RunOptions options;
    options.out_dir = dir;
    options.quiet = true;
    options.write_frames = false;
    const RunResult r = run_scene(read_scene_source(scene.string(), {}), options);
    EXPECT_TRUE(r.finished);
    const std::string summary = read(dir / "summary.json");
    EXPECT_NE(summary.find("\"status\": \"finished\""), std::string::npos);
    EXPECT_NE(summary.find("left the domain and were removed"), std::string::npos) << summary;
    fs::remove_all(dir);
}
