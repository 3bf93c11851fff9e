// Checkpoints: a bitwise round trip of every checkpointed field and of the state, derived
// fields left alone, and an InputError naming the file for every kind of bad checkpoint.
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "bolus/core/error.hpp"
#include "bolus/output/checkpoint.hpp"

using namespace bolus;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
    return test_files::fresh_dir("output_ckp_" + name);
}
using test_files::read_file;

void write_raw(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}

// The scene's field declarations; `with_particles` fills them with awkward values.
struct Scene {
    ParticleStore store;
    FieldId<Vec3> position;
    FieldId<double> density, derived;
    FieldId<std::int32_t> body;
    FieldId<Mat3> stress;
    FieldId<double> hidden;  // not for output, but checkpointed

    Scene() {
        position = store.add<Vec3>({"position", "m", "position"});
        density = store.add<double>({"density", "kg/m^3", "density"}, 1000);
        body = store.add<std::int32_t>({"body", "1", "body"}, -1);
        stress = store.add<Mat3>({"stress", "Pa", "stress"});
        hidden = store.add<double>({"plastic_strain", "1", "hidden", false, true});
        derived = store.add<double>({"pressure", "Pa", "derived", true, false}, 7);
    }

    static Scene with_particles(std::size_t n) {
        Scene s;
        s.store.append(n);
        for (std::size_t i = 0; i < n; ++i) {
            const double x = 0.1 * double(i) + 0.2;
            s.store[s.position][i] = {x, -x / 3, std::nextafter(x, 1e9)};
            s.store[s.density][i] = 1000 + x / 7;
            s.store[s.body][i] = std::int32_t(i * 2654435761u);
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) s.store[s.stress][i](r, c) = (r - c) * x / 3;
            s.store[s.hidden][i] = 4.9e-324 * double(i);  // denormals
            s.store[s.derived][i] = -1.0 * double(i);
        }
        // A NaN with a payload and a negative zero must come back bit for bit.
        if (n > 2) {
            s.store[s.density][1] = std::bit_cast<double>(0x7ff8dead0000beefull);
            s.store[s.position][2].y = -0.0;
        }
        return s;
    }
};

template <class T>
bool bitwise_equal(std::span<const T> a, std::span<const T> b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

void expect_input_error_naming(const fs::path& file, ParticleStore& store,
                               const std::string& what) {
    try {
        load_checkpoint(file, store);
        ADD_FAILURE() << "no InputError for " << what;
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(file.string()), std::string::npos) << message;
        EXPECT_NE(message.find(what), std::string::npos) << message;
    }
}

const nlohmann::json test_state = {
    {"time", 0.1 + 0.2}, {"step", 12345}, {"rng", 18446744073709551557ull}, {"name", "jaw"}};

}  // namespace

TEST(Checkpoint, BitwiseRoundTripIntoAnEmptyStore) {
    const fs::path dir = fresh_dir("roundtrip");
    const Scene saved = Scene::with_particles(9);
    save_checkpoint(dir / "ckp.bin", saved.store, test_state);
    EXPECT_FALSE(fs::exists(dir / "ckp.bin.tmp"));
    EXPECT_EQ(read_file(dir / "ckp.bin").substr(0, 8), "BOLUSCKP");

    Scene loaded;
    const nlohmann::json state = load_checkpoint(dir / "ckp.bin", loaded.store);
    ASSERT_EQ(loaded.store.size(), 9u);
    const auto& a = saved.store;
    const auto& b = loaded.store;
    EXPECT_TRUE(bitwise_equal(a[saved.position], b[loaded.position]));
    EXPECT_TRUE(bitwise_equal(a[saved.density], b[loaded.density]));
    EXPECT_TRUE(bitwise_equal(a[saved.body], b[loaded.body]));
    EXPECT_TRUE(bitwise_equal(a[saved.stress], b[loaded.stress]));
    EXPECT_TRUE(bitwise_equal(a[saved.hidden], b[loaded.hidden]));
    // Not checkpointed: the new particles have the field's initial value.
    for (double p : b[loaded.derived]) EXPECT_EQ(p, 7);

    EXPECT_EQ(state, test_state);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(state["time"].get<double>()),
              std::bit_cast<std::uint64_t>(0.1 + 0.2));
    EXPECT_EQ(state["rng"].get<std::uint64_t>(), 18446744073709551557ull);

    // Saving the loaded store gives the same file, byte for byte.
    save_checkpoint(dir / "again.bin", loaded.store, state);
    EXPECT_EQ(read_file(dir / "again.bin"), read_file(dir / "ckp.bin"));
}

TEST(Checkpoint, LoadIntoStoreOfEqualSizeLeavesDerivedFieldsAlone) {
    const fs::path dir = fresh_dir("equal");
    const Scene saved = Scene::with_particles(4);
    save_checkpoint(dir / "ckp.bin", saved.store, test_state);

    Scene loaded;
    loaded.store.append(4);
    for (auto& p : loaded.store[loaded.derived]) p = 3.5;
    load_checkpoint(dir / "ckp.bin", loaded.store);
    EXPECT_EQ(loaded.store.size(), 4u);
    EXPECT_TRUE(
        bitwise_equal(saved.store[saved.stress], std::as_const(loaded.store)[loaded.stress]));
    for (double p : loaded.store[loaded.derived]) EXPECT_EQ(p, 3.5);
}

TEST(Checkpoint, EmptyStoreRoundTrips) {
    const fs::path dir = fresh_dir("empty");
    const Scene saved;
    save_checkpoint(dir / "ckp.bin", saved.store, {{"time", 0}});
    Scene loaded;
    EXPECT_EQ(load_checkpoint(dir / "ckp.bin", loaded.store)["time"], 0);
    EXPECT_EQ(loaded.store.size(), 0u);
}

TEST(Checkpoint, ShrinksAStoreWithMoreParticles) {
    // A run that removed particles (escaped chips) resumes into a freshly built, larger store.
    const fs::path dir = fresh_dir("larger");
    Scene saved = Scene::with_particles(3);
    save_checkpoint(dir / "ckp.bin", saved.store, test_state);
    Scene bigger = Scene::with_particles(5);
    load_checkpoint(dir / "ckp.bin", bigger.store);
    EXPECT_EQ(bigger.store.size(), 3u);
}

TEST(Checkpoint, MissingFileIsAnInputError) {
    const fs::path dir = fresh_dir("missing");
    Scene s;
    expect_input_error_naming(dir / "nope.bin", s.store, "cannot be opened");
}

TEST(Checkpoint, BadMagicIsAnInputError) {
    const fs::path dir = fresh_dir("magic");
    save_checkpoint(dir / "ckp.bin", Scene::with_particles(3).store, test_state);
    std::string bytes = read_file(dir / "ckp.bin");
    bytes[0] = 'X';
    write_raw(dir / "bad.bin", bytes);
    Scene s;
    expect_input_error_naming(dir / "bad.bin", s.store, "bad magic");
    write_raw(dir / "tiny.bin", "BOL");
    expect_input_error_naming(dir / "tiny.bin", s.store, "truncated");
}

TEST(Checkpoint, WrongVersionIsAnInputError) {
    const fs::path dir = fresh_dir("version");
    save_checkpoint(dir / "ckp.bin", Scene::with_particles(3).store, test_state);
    std::string bytes = read_file(dir / "ckp.bin");
    bytes[8] = 99;
    write_raw(dir / "bad.bin", bytes);
    Scene s;
    expect_input_error_naming(dir / "bad.bin", s.store, "version 99");
}

TEST(Checkpoint, TruncatedFileIsAnInputErrorAndLeavesTheStoreAlone) {
    const fs::path dir = fresh_dir("truncated");
    save_checkpoint(dir / "ckp.bin", Scene::with_particles(6).store, test_state);
    const std::string bytes = read_file(dir / "ckp.bin");
    // Cut in the preamble, in the header and in the columns (one byte short).
    for (std::size_t keep :
         {std::size_t(12), std::size_t(30), bytes.size() / 2 + 10, bytes.size() - 1}) {
        write_raw(dir / "cut.bin", bytes.substr(0, keep));
        Scene s;
        expect_input_error_naming(dir / "cut.bin", s.store, "truncated");
        EXPECT_EQ(s.store.size(), 0u);
    }
    write_raw(dir / "long.bin", bytes + "x");
    Scene s;
    expect_input_error_naming(dir / "long.bin", s.store, "unexpected bytes");
}

TEST(Checkpoint, FieldTypeMismatchIsAnInputError) {
    const fs::path dir = fresh_dir("type");
    save_checkpoint(dir / "ckp.bin", Scene::with_particles(3).store, test_state);
    ParticleStore other;
    other.add<Vec3>({"position", "m", "position"});
    other.add<Vec3>({"density", "kg/m^3", "now a vector"});  // float64 in the file
    other.add<std::int32_t>({"body", "1", "body"});
    other.add<Mat3>({"stress", "Pa", "stress"});
    other.add<double>({"plastic_strain", "1", "hidden", false, true});
    expect_input_error_naming(dir / "ckp.bin", other,
                              "'density' is float64 in the checkpoint but vec3");
    EXPECT_EQ(other.size(), 0u);
}

TEST(Checkpoint, MissingAndExtraFieldsAreInputErrors) {
    const fs::path dir = fresh_dir("fields");
    save_checkpoint(dir / "ckp.bin", Scene::with_particles(3).store, test_state);

    Scene more;  // the scene declares a checkpointed field the file lacks
    more.store.add<double>({"temperature", "K", "new"});
    expect_input_error_naming(dir / "ckp.bin", more.store,
                              "'temperature' of this scene is missing");

    ParticleStore fewer;  // the file holds a field the scene does not declare
    fewer.add<Vec3>({"position", "m", "position"});
    fewer.add<double>({"density", "kg/m^3", "density"});
    fewer.add<std::int32_t>({"body", "1", "body"});
    fewer.add<Mat3>({"stress", "Pa", "stress"});
    expect_input_error_naming(dir / "ckp.bin", fewer, "'plastic_strain' is saved but not declared");

    ParticleStore derived_here;  // declared, but derived (not checkpointed) in this scene
    derived_here.add<Vec3>({"position", "m", "position"});
    derived_here.add<double>({"density", "kg/m^3", "density"});
    derived_here.add<std::int32_t>({"body", "1", "body"});
    derived_here.add<Mat3>({"stress", "Pa", "stress"});
    derived_here.add<double>({"plastic_strain", "1", "now derived", true, false});
    expect_input_error_naming(dir / "ckp.bin", derived_here,
                              "'plastic_strain' is saved but is not a checkpointed field");
}

TEST(Checkpoint, GarbledHeaderIsAnInputError) {
    const fs::path dir = fresh_dir("header");
    save_checkpoint(dir / "ckp.bin", Scene::with_particles(2).store, test_state);
    std::string bytes = read_file(dir / "ckp.bin");
    bytes[20] = '#';  // the JSON's opening brace
    write_raw(dir / "bad.bin", bytes);
    Scene s;
    expect_input_error_naming(dir / "bad.bin", s.store, "malformed header");
}
