// The real oral-anatomy meshes of ../shared/data/meshes/artisynth (ArtiSynth, metres, mostly
// open, triangles far larger than a particle): they load, report the open-edge counts listed in
// their README, guess metres, fill where closed, and sample at 0.2 mm with plausible counts.
// Skipped when the shared folder is absent.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "bolus/core/error.hpp"
#include "bolus/geometry/fill.hpp"
#include "bolus/geometry/mesh_io.hpp"
#include "bolus/geometry/mesh_report.hpp"
#include "bolus/geometry/surface_sampling.hpp"

using namespace bolus;
namespace fs = std::filesystem;

namespace {

fs::path artisynth_dir() {
    return fs::path(BOLUS_SHARED_DIR) / "data/meshes/artisynth";
}

}  // namespace

TEST(MeshRealAnatomy, LoadAndReportEveryMesh) {
    if (!fs::is_directory(artisynth_dir())) GTEST_SKIP() << artisynth_dir() << " is absent";
    // From the README beside the meshes: triangles and open edges.
    const std::map<std::string, std::pair<std::size_t, std::size_t>> expected = {
        {"lowerteeth", {26482, 110}},
        {"upperteeth", {28156, 164}},
        {"badintongue", {736, 0}},
        {"badinpalate", {2366, 148}},
        {"ubcjaw_symmetric_teethsmoothed", {12306, 0}},
        {"ubcmaxilla", {5983, 21}},
    };
    std::size_t seen = 0;
    for (const auto& entry : fs::directory_iterator(artisynth_dir())) {
        if (entry.path().extension() != ".obj") continue;
        const TriangleMesh mesh = load_mesh(entry.path(), 1.0);
        const MeshReport report = analyse_mesh(mesh);
        std::printf("%s\n", format_report(report).c_str());
        EXPECT_EQ(report.units_guess, "m") << mesh.name;
        EXPECT_GT(report.area, 0) << mesh.name;
        const auto known = expected.find(mesh.name);
        if (known == expected.end()) continue;
        ++seen;
        EXPECT_EQ(report.triangle_count, known->second.first) << mesh.name;
        EXPECT_EQ(report.open_edge_count, known->second.second) << mesh.name;
        EXPECT_EQ(report.closed, known->second.second == 0) << mesh.name;
    }
    EXPECT_EQ(seen, expected.size());
}

TEST(MeshRealAnatomy, ClosedTongueFillsToItsVolume) {
    const fs::path path = artisynth_dir() / "badintongue.obj";
    if (!fs::exists(path)) GTEST_SKIP() << path << " is absent";
    const TriangleMesh tongue = load_mesh(path, 1.0);
    const double dx = 0.5e-3;
    const auto start = std::chrono::steady_clock::now();
    const auto points = fill_lattice(tongue, dx);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double volume = std::abs(*analyse_mesh(tongue).enclosed_volume);
    std::printf("tongue: %zu particles at %.2g m in %.3f s (volume %.4g m^3)\n", points.size(), dx,
                seconds, volume);
    EXPECT_NEAR(points.size() / (volume / (dx * dx * dx)), 1.0, 0.03);
}

TEST(MeshRealAnatomy, OpenTeethCannotBeFilled) {
    const fs::path path = artisynth_dir() / "lowerteeth.obj";
    if (!fs::exists(path)) GTEST_SKIP() << path << " is absent";
    try {
        fill_lattice(load_mesh(path, 1.0), 1e-3);
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("110 open (boundary) edges"), std::string::npos)
            << e.what();
    }
}

TEST(SamplingRealAnatomy, LowerTeethAtPointTwoMillimetres) {
    const fs::path path = artisynth_dir() / "lowerteeth.obj";
    if (!fs::exists(path)) GTEST_SKIP() << path << " is absent";
    const TriangleMesh teeth = load_mesh(path, 1.0);
    const double spacing = 0.2e-3;
    const auto samples = sample_surface(teeth, spacing);
    const double area = total_area(teeth);
    const double ratio = samples.size() / (area / (spacing * spacing));
    std::printf("lowerteeth: area %.4g m^2, %zu samples, %.2f x area / spacing^2\n", area,
                samples.size(), ratio);
    EXPECT_GE(ratio, 1.0);
    EXPECT_LE(ratio, 3.0);
    // Every sample lies on its triangle: inside in barycentric terms and on the plane.
    for (const SurfaceSample& s : samples) {
        ASSERT_LT(s.triangle, teeth.triangles.size());
        ASSERT_GT(s.b1, 0);
        ASSERT_GT(s.b2, 0);
        ASSERT_LT(s.b1 + s.b2, 1);
        const auto [a, b, c] = triangle_corners(teeth, s.triangle);
        const Vec3 p = sample_position(teeth, s);
        const Vec3 n = triangle_normal(teeth, s.triangle);
        ASSERT_LT(std::abs(dot(p - a, n)), 1e-12);
        ASSERT_LE(norm(p - a), std::max(norm(b - a), norm(c - a)) + 1e-15);
    }
    double sum = 0;
    for (double a : sample_areas(teeth, samples)) sum += a;
    EXPECT_NEAR(sum, area, 1e-9 * area);
}
