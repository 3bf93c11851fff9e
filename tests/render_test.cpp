// The picture writer (`bolus render`): the rasterizer's coverage and depth test, colour maps,
// the colour bar, PNG output, reading back bolus's own VTU/VTP frames, field selection and the
// command's option parsing. Every test draws small images: each runs in milliseconds.
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bolus/core/error.hpp"
#include "bolus/output/vtk_writer.hpp"
#include "bolus/particles/particle_store.hpp"
#include "bolus/render/colour_map.hpp"
#include "bolus/render/image.hpp"
#include "bolus/render/rasterizer.hpp"
#include "bolus/render/render_command.hpp"
#include "bolus/render/render_views.hpp"
#include "bolus/render/vtk_reader.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/simulation.hpp"

using namespace bolus;
namespace fs = std::filesystem;

namespace {

const Rgb white{255, 255, 255};

fs::path fresh_dir(const std::string& name) {
    return test_files::fresh_dir("render_" + name);
}

// The cube [-h, h]^3, wound outwards.
RenderMesh cube(double h) {
    RenderMesh m;
    m.name = "cube";
    for (int k = 0; k < 8; ++k)
        m.vertices.push_back({k & 1 ? h : -h, k & 2 ? h : -h, k & 4 ? h : -h});
    m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                   {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
    return m;
}

// A 100 x 100 picture of the box [-1, 1]^3 at 50 px/m: the world origin is pixel (50, 50).
Camera unit_camera(View view) {
    return fit_camera(view, Box{{-1, -1, -1}, {1, 1, 1}}, PixelRect{0, 0, 100, 100}, 0.0);
}

int dark_pixels(const Image& image, PixelRect r) {
    int n = 0;
    for (int y = r.y0; y < r.y1; ++y)
        for (int x = r.x0; x < r.x1; ++x) {
            const Rgb c = image.at(x, y);
            if (c.r < 100 && c.g < 100 && c.b < 100) ++n;
        }
    return n;
}

}  // namespace

TEST(RenderRasterizer, CubeFromTheFrontLightsItsPixelBlockAndLeavesTheCornersEmpty) {
    for (Culling culling : {Culling::none, Culling::front_faces}) {
        Image image(100, 100, white);
        const RenderMesh m = cube(0.5);
        const Camera camera = unit_camera(View::front);
        EXPECT_DOUBLE_EQ(camera.pixels_per_metre, 50.0);
        draw_mesh(image, camera, m.vertices, m.triangles, Rgb{200, 200, 200}, culling);
        // The cube covers pixels [25, 75) in both directions.
        for (int y = 25; y < 75; ++y)
            for (int x = 25; x < 75; ++x)
                ASSERT_NE(image.at(x, y), white) << "pixel " << x << "," << y;
        for (int k = 0; k < 100; ++k) {
            for (int edge : {0, 23, 76, 99}) {
                EXPECT_EQ(image.at(k, edge), white) << k << "," << edge;
                EXPECT_EQ(image.at(edge, k), white) << edge << "," << k;
            }
        }
    }
}

TEST(RenderRasterizer, ViewsMapTheMouthsAxesAsDocumented) {
    // A point at +x (the subject's right) is on screen left from the front, right from above;
    // +y (anterior) is screen right from the side and screen up from above.
    const Vec3 right{0.5, 0, 0}, anterior{0, 0.5, 0}, up{0, 0, 0.5};
    EXPECT_LT(unit_camera(View::front).project(right).x, 50);
    EXPECT_GT(unit_camera(View::top).project(right).x, 50);
    EXPECT_GT(unit_camera(View::side).project(anterior).x, 50);
    EXPECT_LT(unit_camera(View::top).project(anterior).y, 50);
    EXPECT_LT(unit_camera(View::front).project(up).y, 50);
    EXPECT_LT(unit_camera(View::side).project(up).y, 50);
    // Depth: smaller is nearer the viewer (in front of the face is +y).
    EXPECT_LT(unit_camera(View::front).project(anterior).depth, 0);
    EXPECT_LT(unit_camera(View::side).project(right).depth, 0);
    EXPECT_LT(unit_camera(View::top).project(up).depth, 0);
}

TEST(RenderRasterizer, ANearTriangleHidesAFarOneInEitherDrawingOrder) {
    // Two squares facing the front viewer, the red one nearer (+y is toward the viewer).
    auto square = [](double y) {
        return std::vector<Vec3>{{-0.5, y, -0.5}, {0.5, y, -0.5}, {0.5, y, 0.5}, {-0.5, y, 0.5}};
    };
    const std::vector<std::array<std::uint32_t, 3>> tris = {{0, 1, 2}, {0, 2, 3}};
    const Rgb red{250, 0, 0}, blue{0, 0, 250};
    for (bool near_first : {true, false}) {
        Image image(100, 100, white);
        const Camera camera = unit_camera(View::front);
        const auto near = square(0.5), far = square(-0.5);
        if (near_first) draw_mesh(image, camera, near, tris, red);
        draw_mesh(image, camera, far, tris, blue);
        if (!near_first) draw_mesh(image, camera, near, tris, red);
        const Rgb c = image.at(50, 50);
        EXPECT_GT(c.r, 100) << "near first: " << near_first;
        EXPECT_EQ(c.b, 0) << "near first: " << near_first;
    }
}

TEST(RenderRasterizer, ParticlesAreDepthTestedDiscsOfAtLeastOnePixel) {
    Image image(100, 100, white);
    const Camera camera = unit_camera(View::front);
    // Far particle high on the map (yellow), near one low (purple), same screen spot.
    const std::vector<Vec3> positions = {{0, -0.5, 0}, {0, 0.5, 0}};
    const std::vector<double> values = {1.0, 0.0};
    draw_particles(image, camera, positions, values, 0.1, ColourMap::viridis, {0, 1});
    const Rgb c = image.at(50, 50);
    EXPECT_GT(c.b, c.g) << "the near (purple) particle shows";
    EXPECT_NE(image.at(50 + 3, 50), white);  // radius 0.1 m = 5 px
    EXPECT_EQ(image.at(50 + 7, 50), white);
    EXPECT_EQ(image.at(50 + 4, 50 + 4), white);  // outside the disc, inside its square

    Image tiny(100, 100, white);
    draw_particles(tiny, camera, std::vector<Vec3>{{0.001, 0, 0.001}}, {}, 1e-6, ColourMap::viridis,
                   {0, 1});
    int painted = 0;
    for (const Rgb& p : tiny.pixels) painted += p != white;
    EXPECT_EQ(painted, 1);
    EXPECT_THROW(draw_particles(tiny, camera, positions, std::vector<double>{1.0}, 0.1,
                                ColourMap::viridis, {0, 1}),
                 std::invalid_argument);
}

TEST(RenderColourMap, EndPointsMiddleAndClamping) {
    EXPECT_EQ(colour_at(ColourMap::viridis, 0.0), (Rgb{68, 1, 84}));
    EXPECT_EQ(colour_at(ColourMap::viridis, 1.0), (Rgb{253, 231, 37}));
    EXPECT_EQ(colour_at(ColourMap::viridis, 0.5), (Rgb{33, 145, 140}));
    EXPECT_EQ(colour_at(ColourMap::coolwarm, 0.0), (Rgb{59, 76, 192}));
    EXPECT_EQ(colour_at(ColourMap::coolwarm, 1.0), (Rgb{180, 4, 38}));
    EXPECT_EQ(colour_at(ColourMap::coolwarm, 0.5), (Rgb{221, 221, 221}));
    EXPECT_EQ(colour_at(ColourMap::viridis, -3.0), colour_at(ColourMap::viridis, 0.0));
    EXPECT_EQ(colour_at(ColourMap::viridis, 7.0), colour_at(ColourMap::viridis, 1.0));
    EXPECT_EQ(colour_of(ColourMap::viridis, 15.0, 10.0, 20.0), colour_at(ColourMap::viridis, 0.5));
    EXPECT_EQ(colour_at(ColourMap::viridis, std::nan("")), (Rgb{128, 128, 128}));
}

TEST(RenderColourMap, ParsesNamesAndListsThemForAnUnknownOne) {
    EXPECT_EQ(parse_colour_map("viridis"), ColourMap::viridis);
    EXPECT_EQ(parse_colour_map("coolwarm"), ColourMap::coolwarm);
    try {
        parse_colour_map("jet");
        FAIL() << "no error for an unknown map";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("jet"), std::string::npos) << message;
        EXPECT_NE(message.find("viridis"), std::string::npos) << message;
        EXPECT_NE(message.find("coolwarm"), std::string::npos) << message;
    }
}

TEST(RenderColourBar, DrawsTheMapLowAtTheBottomWithTicksAndLabels) {
    Image image(240, 200, white);
    const PixelRect bar{100, 30, 120, 180};
    draw_colour_bar(image, bar, ColourMap::viridis, {0, 2}, "speed");
    EXPECT_EQ(image.at(110, 30), colour_at(ColourMap::viridis, 1.0));
    EXPECT_EQ(image.at(110, 179), colour_at(ColourMap::viridis, 0.0));
    EXPECT_EQ(image.at(110, 30 + 74), colour_at(ColourMap::viridis, 1.0 - 74.0 / 149.0));
    // Tick labels to the right at the top, middle and bottom; the name above the bar.
    EXPECT_GT(dark_pixels(image, {126, 20, 240, 40}), 5);    // "2"
    EXPECT_GT(dark_pixels(image, {126, 95, 240, 115}), 5);   // "1"
    EXPECT_GT(dark_pixels(image, {126, 170, 240, 190}), 5);  // "0"
    EXPECT_GT(dark_pixels(image, {100, 10, 140, 28}), 10);   // "speed"
    EXPECT_EQ(dark_pixels(image, {0, 0, 95, 200}), 0);       // nothing to the left
    EXPECT_EQ(format_tick(0.0), "0");
    EXPECT_EQ(format_tick(1.5e5), "1.5e+05");
    EXPECT_EQ(format_tick(0.0123456), "0.0123");
}

TEST(RenderText, DrawsDarkPixelsWhereItSaysItsWidthIs) {
    Image image(200, 40, white);
    const int w = draw_text(image, 10, 10, "bolus 12", Rgb{0, 0, 0}, 2);
    EXPECT_EQ(w, text_width("bolus 12", 2));
    EXPECT_GT(dark_pixels(image, {10, 10, 10 + w, 10 + text_height(2)}), 30);
    EXPECT_EQ(dark_pixels(image, {10 + w + 2, 0, 200, 40}), 0);
}

TEST(RenderImage, PngIsWrittenAtomicallyAndStartsWithTheSignature) {
    const fs::path dir = fresh_dir("png");
    Image image(16, 8, Rgb{10, 20, 30});
    save_png(dir / "sub" / "a.png", image);
    const std::string bytes = test_files::read_file(dir / "sub" / "a.png");
    ASSERT_GE(bytes.size(), 8u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(bytes.substr(12, 4), "IHDR");
    EXPECT_FALSE(fs::exists(dir / "sub" / "a.png.tmp"));
    EXPECT_THROW(Image(0, 5, white), std::invalid_argument);
}

TEST(RenderVtkReader, VtuRoundTripsEveryFieldTypeThroughBolussOwnWriter) {
    ParticleStore store;
    const auto position = store.add<Vec3>({"position", "m", "where"});
    const auto velocity = store.add<Vec3>({"velocity", "m/s", "speed"});
    const auto density = store.add<double>({"density", "kg/m^3", "density"}, 1000.0);
    const auto body = store.add<std::int32_t>({"body", "1", "body"});
    const auto stress = store.add<Mat3>({"deviatoric_stress", "Pa", "S"});
    store.add<double>({"hidden", "1", "not written", false});
    const std::size_t n = 5;
    store.append(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double d = static_cast<double>(i);
        store[position][i] = {0.1 * d, -0.2 * d, 1e-3 + d};
        store[velocity][i] = {d, 2 * d, -d};
        store[density][i] = 1000 + d / 3;
        store[body][i] = static_cast<std::int32_t>(i) - 2;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) store[stress][i](r, c) = 10 * r + c + d / 7;
    }
    const fs::path file = fresh_dir("vtu") / "p.vtu";
    write_vtu(file, store, position, n);

    const VtuFrame frame = read_vtu(file);
    ASSERT_EQ(frame.points.size(), n);
    EXPECT_EQ(frame.find("hidden"), nullptr);
    const VtkArray* v = frame.find("velocity");
    const VtkArray* rho = frame.find("density");
    const VtkArray* b = frame.find("body");
    const VtkArray* s = frame.find("deviatoric_stress");
    ASSERT_TRUE(v && rho && b && s);
    EXPECT_EQ(v->components, 3);
    EXPECT_EQ(b->type, "Int32");
    EXPECT_EQ(s->components, 9);
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(frame.points[i], store[position][i]);
        EXPECT_EQ(v->values[3 * i + 1], store[velocity][i].y);
        EXPECT_EQ(rho->values[i], store[density][i]);
        EXPECT_EQ(b->values[i], store[body][i]);
        EXPECT_EQ(s->values[9 * i + 5], store[stress][i](1, 2));  // row-major
    }
}

TEST(RenderVtkReader, VtpRoundTripsVerticesTrianglesAndVertexArrays) {
    const RenderMesh m = cube(0.01);
    std::vector<Vec3> velocity(m.vertices.size(), Vec3{0, 0, -0.1});
    const fs::path file = fresh_dir("vtp") / "w.vtp";
    write_vtp(file, m.vertices, m.triangles, {{"velocity", velocity}});
    const VtpSurface surface = read_vtp(file);
    EXPECT_EQ(surface.points, m.vertices);
    EXPECT_EQ(surface.triangles, m.triangles);
    ASSERT_NE(surface.find("velocity"), nullptr);
    EXPECT_EQ(surface.find("velocity")->values[2], -0.1);
}

TEST(RenderVtkReader, MissingTruncatedOrWrongFilesAreInputErrorsNamingTheFile) {
    const fs::path dir = fresh_dir("vtk_errors");
    EXPECT_THROW(read_vtu(dir / "none.vtu"), InputError);

    const RenderMesh m = cube(0.01);
    write_vtp(dir / "w.vtp", m.vertices, m.triangles);
    EXPECT_THROW(read_vtu(dir / "w.vtp"), InputError);  // a PolyData, not a grid

    const std::string whole = test_files::read_file(dir / "w.vtp");
    std::ofstream(dir / "cut.vtp", std::ios::binary) << whole.substr(0, whole.size() - 200);
    try {
        read_vtp(dir / "cut.vtp");
        FAIL() << "no error for a truncated file";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("cut.vtp"), std::string::npos) << message;
        EXPECT_NE(message.find("truncated"), std::string::npos) << message;
    }
}

TEST(RenderFields, ScalarsVectorsComponentsAndAnUnknownFieldsError) {
    std::vector<VtkArray> arrays(2);
    arrays[0] = {"velocity", "Float64", 3, {3, 4, 0, 0, 0, -2}};
    arrays[1] = {"density", "Float64", 1, {1000, 1001}};
    std::string resolved;
    EXPECT_EQ(field_values(arrays, "", "f", &resolved), (std::vector<double>{5, 2}));
    EXPECT_EQ(resolved, "speed");
    EXPECT_EQ(field_values(arrays, "velocity", "f"), (std::vector<double>{5, 2}));
    EXPECT_EQ(field_values(arrays, "velocity.z", "f"), (std::vector<double>{0, -2}));
    EXPECT_EQ(field_values(arrays, "density", "f"), (std::vector<double>{1000, 1001}));
    try {
        field_values(arrays, "pressure", "frame.vtu");
        FAIL() << "no error for an unknown field";
    } catch (const InputError& e) {
        const std::string message = e.what();
        for (const char* word : {"frame.vtu", "pressure", "speed", "velocity", "density"})
            EXPECT_NE(message.find(word), std::string::npos) << word << ": " << message;
    }
    EXPECT_THROW(field_values(arrays, "velocity.w", "f"), InputError);
}

TEST(RenderViews, LoadsTheNearestFrameOfARunAndWritesEveryView) {
    const fs::path run = fresh_dir("run");
    ParticleStore store;
    const auto position = store.add<Vec3>({"position", "m", "where"});
    const auto velocity = store.add<Vec3>({"velocity", "m/s", "v"});
    store.add<double>({"mass", "kg", "m"}, 1e-3);
    store.add<double>({"density", "kg/m^3", "rho"}, 1000.0);
    store.append(27);
    for (std::size_t i = 0; i < 27; ++i)
        store[position][i] = {0.01 * double(i % 3), 0.01 * double(i / 3 % 3), 0.01 * double(i / 9)};
    PvdCollection pvd(run / "run.pvd");
    const RenderMesh m = cube(0.03);
    write_vtp(run / "frames/wall.vtp", m.vertices, m.triangles);
    for (int frame = 0; frame < 2; ++frame) {
        for (std::size_t i = 0; i < 27; ++i) store[velocity][i] = {0, 0, -double(frame)};
        const std::string file = fmt::format("frames/particles_{:06d}.vtu", frame);
        write_vtu(run / file, store, position, 27);
        pvd.add(0.1 * frame, file, 0, "particles");
        pvd.add(0.1 * frame, "frames/wall.vtp", 1, "box");
    }
    pvd.write();
    std::ofstream(run / "run.json") << R"({"scene_name": "builtin:test-scene"})";

    const RenderInput first = load_run_frame(run, 0.02, "");
    EXPECT_EQ(first.frame, 0);
    EXPECT_EQ(first.field, "speed");
    EXPECT_EQ(first.values, std::vector<double>(27, 0.0));
    EXPECT_NEAR(first.particle_radius, 0.005, 1e-12);  // cbrt(1e-3 kg / 1000 kg/m^3) / 2
    ASSERT_EQ(first.meshes.size(), 1u);
    EXPECT_EQ(first.meshes[0].name, "box");
    EXPECT_NE(first.title.find("test-scene"), std::string::npos) << first.title;
    const RenderInput last = load_run_frame(run, std::nullopt, "velocity.z");
    EXPECT_EQ(last.frame, 1);
    EXPECT_EQ(last.values, std::vector<double>(27, -1.0));
    EXPECT_THROW(load_run_frame(run, std::nullopt, "von_mises"), InputError);
    EXPECT_THROW(load_run_frame(run / "frames", std::nullopt, ""), InputError);

    RenderOptions options;
    options.width = 160;
    options.height = 120;
    const auto written = render_views(last, options, run / "images", "f");
    ASSERT_EQ(written.size(), 3u);
    EXPECT_EQ(written[0].filename(), "f_front.png");
    EXPECT_EQ(written[2].filename(), "f_top.png");
    for (const auto& p : written) EXPECT_EQ(test_files::read_file(p).substr(1, 3), "PNG") << p;
}

TEST(RenderViews, ASceneBuiltAtTimeZeroGivesItsParticlesAndWalls) {
    const std::string text = R"(
[scene]
name = "tiny-tank"
[simulation]
spacing = 0.02
domain_min = [-0.1, -0.1, -0.1]
domain_max = [0.3, 0.3, 0.4]
[[fluid]]
name = "water"
region = { shape = "box", min = [0, 0, 0], max = [0.1, 0.1, 0.06] }
[[wall]]
name = "tank"
box = { min = [0, 0, 0], max = [0.1, 0.1, 0.2], open = ["+z"] }
flip_normals = true
)";
    const Simulation sim(load_scene_text(text, "tiny.toml", ""));
    const RenderInput input = scene_render_input(sim, "");
    EXPECT_EQ(input.positions.size(), sim.particles().size());
    EXPECT_EQ(input.values.size(), input.positions.size());
    EXPECT_EQ(input.field, "speed");
    EXPECT_DOUBLE_EQ(input.particle_radius, 0.01);
    ASSERT_EQ(input.meshes.size(), 1u);
    EXPECT_EQ(input.meshes[0].name, "tank");
    EXPECT_NE(input.title.find("tiny-tank"), std::string::npos);
    try {
        scene_render_input(sim, "nothing");
        FAIL() << "no error for an unknown field";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("density"), std::string::npos) << e.what();
    }
    // The particles show in front of the tank's far wall, coloured (speed 0: the purple low
    // end), left of the colour bar.
    RenderOptions options;
    options.width = 200;
    options.height = 150;
    options.range = ValueRange{0, 1};
    const Image image = render_view(input, options, View::front);
    int particle_pixels = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < 130; ++x) {
            const Rgb p = image.at(x, y);
            particle_pixels += p.r > p.g + 20 && p.b > p.g + 20;
        }
    EXPECT_GT(particle_pixels, 100);
}

TEST(RenderCommand, ParsesItsOptionsAndRejectsBadOnes) {
    RenderCommandArgs args;
    args.views = "top,front,top";
    args.size = "320x240";
    args.range = "-1,2.5";
    args.map = "coolwarm";
    args.box = "0,0,0,1,2,3";
    args.cut = "y=-0.001,0.001";
    const RenderOptions o = parse_render_options(args);
    EXPECT_EQ(o.views, (std::vector<View>{View::top, View::front}));
    EXPECT_EQ(o.width, 320);
    EXPECT_EQ(o.height, 240);
    ASSERT_TRUE(o.range);
    EXPECT_EQ(o.range->low, -1);
    EXPECT_EQ(o.range->high, 2.5);
    EXPECT_EQ(o.colour_map, ColourMap::coolwarm);
    ASSERT_TRUE(o.framing);
    EXPECT_EQ(o.framing->max.z, 3);
    ASSERT_TRUE(o.cut);
    EXPECT_EQ(o.cut->axis, 1);

    for (auto bad : {&RenderCommandArgs::views, &RenderCommandArgs::size, &RenderCommandArgs::range,
                     &RenderCommandArgs::map, &RenderCommandArgs::box, &RenderCommandArgs::cut}) {
        RenderCommandArgs a;
        a.*bad = "nonsense";
        EXPECT_THROW(parse_render_options(a), InputError);
    }
    RenderCommandArgs reversed;
    reversed.range = "2,1";
    EXPECT_THROW(parse_render_options(reversed), InputError);
    RenderCommandArgs nothing;
    EXPECT_THROW(run_render_command(nothing), InputError);
}
