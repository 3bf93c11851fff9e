// `bolus report`: line plots (ticks, colours, legend) and the HTML report of synthetic run and
// sweep folders (tables, plots, failed variants, snapshots), and the errors of a malformed
// probes.csv. Every test writes a few small files: each runs in well under a second.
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
#include "bolus/report/plot.hpp"
#include "bolus/report/report.hpp"

using namespace bolus;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
    return test_files::fresh_dir("report_" + name);
}

int pixels_of(const Image& image, Rgb colour) {
    int n = 0;
    for (const Rgb& p : image.pixels) n += p == colour;
    return n;
}

int dark_pixels_in(const Image& image, int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const Rgb c = image.at(x, y);
            n += c.r < 80 && c.g < 80 && c.b < 80;
        }
    return n;
}

// A probes.csv of a bite: lower_teeth force rising to `peak_fz` at `peak_time` and back, work
// growing, and a bean's statistics.
std::string bite_probes(double peak_fz, double peak_time, int rows = 11) {
    std::string csv =
        "time,dt,step,kinetic_energy,max_speed,total_mass,lower_teeth_Fx,lower_teeth_Fy,"
        "lower_teeth_Fz,lower_teeth_Tx,lower_teeth_Ty,lower_teeth_Tz,lower_teeth_contact_area,"
        "lower_teeth_contact_pressure,lower_teeth_work,fragments,largest_fragment_fraction,"
        "bean_von_mises_mean,bean_von_mises_max,bean_plastic_strain_mean,bean_plastic_strain_max,"
        "bean_damage_mean,bean_damage_max\n";
    const double end = 0.8;
    for (int i = 0; i < rows; ++i) {
        const double t = end * i / (rows - 1);
        const double shape = std::max(0.0, 1 - std::abs(t - peak_time) / 0.4);
        const double fz = std::abs(t - peak_time) < 1e-12 ? peak_fz : 0.9 * peak_fz * shape;
        csv +=
            fmt::format("{},1e-6,{},0,0.01,0.5,0.01,0,{},0,0.002,0,{},{},{},{},1,{},{},{},{},0,0\n",
                        t, i * 10, fz, 1e-6 * (10 + 20 * shape), 1e3 * shape, 1e-4 * t,
                        1 + (t > 0.6), 30e3 * shape, 55.2e3 * shape, 0.3 * t, 7 * t);
    }
    return csv;
}

void write(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
}

std::string summary_json(const std::string& scene) {
    return fmt::format(
        R"({{"status": "finished", "failure": "", "particles": 28000, "steps": 1234,
            "total_steps": 1234, "simulated_time": 0.8, "wall_seconds": 56.5,
            "particle_steps_per_second": 611000, "threads": 2, "bolus_version": "0.1.0",
            "particle_bodies": ["bean"],
            "wall_bodies": [{{"name": "lower_teeth", "moving": true}},
                            {{"name": "upper_teeth", "moving": false}}],
            "scene": {{"name": "{}", "overrides": [],
                      "resolved": {{"scene": {{"name": "{}",
                                               "description": "A jelly bean bitten"}}}}}}}})",
        scene, scene);
}

}  // namespace

TEST(PlotTicks, StepsOfOneTwoOrFiveCoverTheRange) {
    const AxisTicks unit = nice_ticks(0, 1);
    EXPECT_DOUBLE_EQ(unit.step, 0.2);
    EXPECT_DOUBLE_EQ(unit.low, 0);
    EXPECT_DOUBLE_EQ(unit.high, 1);
    EXPECT_EQ(unit.values.size(), 6u);

    const AxisTicks small = nice_ticks(0, 0.0137);
    EXPECT_NEAR(small.step, 0.002, 1e-15);
    EXPECT_NEAR(small.high, 0.014, 1e-15);

    const AxisTicks signed_range = nice_ticks(-3.2, 7.9);
    EXPECT_DOUBLE_EQ(signed_range.step, 2);
    EXPECT_DOUBLE_EQ(signed_range.low, -4);
    EXPECT_DOUBLE_EQ(signed_range.high, 8);

    const AxisTicks big = nice_ticks(120, 950);
    EXPECT_DOUBLE_EQ(big.step, 200);
    EXPECT_DOUBLE_EQ(big.low, 0);
    EXPECT_DOUBLE_EQ(big.high, 1000);

    for (const auto& t : {unit, small, signed_range, big}) {
        const double mantissa = t.step / std::pow(10.0, std::floor(std::log10(t.step)));
        EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                    std::abs(mantissa - 5) < 1e-9)
            << t.step;
    }
    const AxisTicks flat = nice_ticks(3, 3);  // a constant widens around its value
    EXPECT_LT(flat.low, 3);
    EXPECT_GT(flat.high, 3);
    const AxisTicks zero = nice_ticks(0, 0);  // all zero: 0 at the bottom
    EXPECT_DOUBLE_EQ(zero.low, 0);
    EXPECT_DOUBLE_EQ(zero.high, 1);

    EXPECT_EQ(tick_label(0.4, 0.2), "0.4");
    EXPECT_EQ(tick_label(0.006, 0.002), "0.006");
    EXPECT_EQ(tick_label(-4, 2), "-4");
    EXPECT_EQ(tick_label(1e-17, 0.2), "0");
    EXPECT_EQ(tick_label(1.5e6, 5e5), "1.5e+06");
    EXPECT_EQ(tick_label(1.4e-4, 2e-5, 1.4e-4), "1.4e-04");  // one axis, one precision
    EXPECT_EQ(tick_label(8e-5, 2e-5, 1.4e-4), "8.0e-05");
}

TEST(PlotTicks, SiPrefixesScaleIntoOneToAThousand) {
    EXPECT_EQ(si_prefix(0.0123).prefix, "m");
    EXPECT_DOUBLE_EQ(si_prefix(0.0123).factor, 1e3);
    EXPECT_EQ(si_prefix(4.5e-6).prefix, "u");
    EXPECT_EQ(si_prefix(2.0).prefix, "");
    EXPECT_EQ(si_prefix(3.2e4).prefix, "k");
    EXPECT_EQ(si_prefix(0).prefix, "");
}

TEST(PlotLines, TwoSeriesDrawBothColoursAndALegend) {
    PlotSpec spec{"Force", "time, s", "force, N", {}, 800, 500};
    Series rising{"rising", {}, {}}, falling{"falling", {}, {}};
    for (int i = 0; i <= 50; ++i) {
        const double t = 0.01 * i;
        rising.x.push_back(t);
        rising.y.push_back(t * t);
        falling.x.push_back(t);
        falling.y.push_back(i == 25 ? std::nan("") : 0.25 - t * t);  // a gap: skipped
    }
    spec.series = {rising, falling};
    const Image image = plot_lines(spec);
    EXPECT_EQ(image.width, 800);
    EXPECT_EQ(image.height, 500);
    EXPECT_GT(pixels_of(image, series_colour(0)), 400);
    EXPECT_GT(pixels_of(image, series_colour(1)), 400);
    EXPECT_NE(series_colour(0), series_colour(1));

    // The legend: a white box with both colour samples and text; without the second series
    // neither the second colour nor a legend sample of the first is there.
    PlotSpec one = spec;
    one.series.pop_back();
    const Image single = plot_lines(one);
    EXPECT_EQ(pixels_of(single, series_colour(1)), 0);
    EXPECT_GT(pixels_of(image, series_colour(0)), pixels_of(single, series_colour(0)));
    // Text: the title at the top, tick labels left of the plot.
    EXPECT_GT(dark_pixels_in(image, 0, 0, 800, 30), 20);
    EXPECT_GT(dark_pixels_in(image, 0, 0, 100, 500), 100);

    const fs::path dir = fresh_dir("plot");
    save_plot(dir / "sub" / "p.png", spec);
    EXPECT_EQ(test_files::read_file(dir / "sub" / "p.png").substr(1, 3), "PNG");
    EXPECT_THROW(plot_lines(PlotSpec{"", "", "", {}, 50, 50}), std::invalid_argument);
}

TEST(PlotLines, NoFiniteDataStillDrawsAxes) {
    PlotSpec spec{"Empty", "x", "y", {Series{"nan", {0, 1}, {std::nan(""), INFINITY}}}, 800, 500};
    const Image image = plot_lines(spec);
    EXPECT_EQ(pixels_of(image, series_colour(0)), 0);
    EXPECT_GT(dark_pixels_in(image, 0, 0, 800, 500), 100);
}

TEST(ReportRun, TablesPeakForceAndItsTimeAndWritesThePlots) {
    const fs::path run = fresh_dir("run");
    write(run / "probes.csv", bite_probes(-2.345, 0.32, 11));  // 0.32 = row 4 of 0..0.8
    write(run / "summary.json", summary_json("jelly-bean-bite"));
    ReportOptions options;
    options.images = false;
    const fs::path index = write_report(run, options);
    EXPECT_EQ(index, run / "report" / "index.html");
    const std::string html = test_files::read_file(index);
    EXPECT_NE(html.find("jelly-bean-bite"), std::string::npos);
    EXPECT_NE(html.find("A jelly bean bitten"), std::string::npos);
    EXPECT_NE(html.find("procedural geometry"), std::string::npos);
    EXPECT_NE(html.find("<td>-2.345</td><td>0.32</td>"), std::string::npos) << html;
    EXPECT_NE(html.find(">28000</td>"), std::string::npos);  // particles
    EXPECT_NE(html.find("611000"), std::string::npos);       // throughput
    // Work at the end: 1e-4 J/s x 0.8 s = 0.08 mJ; max contact area 30 mm^2.
    EXPECT_NE(html.find("<td>0.08</td>"), std::string::npos);
    EXPECT_NE(html.find("<td>30</td>"), std::string::npos);
    // The bean at the default snapshots 0.2, 0.4, 0.6, 0.8 s: at 0.4 s (shape 0.8) the mean
    // von Mises stress is 24 kPa and the max 44.16 kPa.
    EXPECT_NE(html.find("bean (the food)"), std::string::npos);
    EXPECT_NE(html.find("<td>0.4</td><td>0.4</td><td>24</td><td>44.16</td>"), std::string::npos)
        << html;
    for (const char* plot : {"force.png", "torque.png", "work.png", "contact_area.png",
                             "contact_pressure.png", "von_mises.png", "plastic_strain.png",
                             "damage.png", "fragments.png", "largest_fragment.png"}) {
        EXPECT_TRUE(fs::exists(run / "report" / plot)) << plot;
        EXPECT_NE(html.find(fmt::format("src=\"{}\"", plot)), std::string::npos) << plot;
    }
    EXPECT_FALSE(fs::exists(run / "report" / "fluid_speed.png"));
    EXPECT_EQ(html.find("Snapshots"), std::string::npos);
}

TEST(ReportRun, SnapshotsRenderTheNearestFramesForEachField) {
    const fs::path run = fresh_dir("frames");
    write(run / "probes.csv", bite_probes(1.5, 0.4, 5));
    write(run / "summary.json", summary_json("tiny"));
    ParticleStore store;
    const auto position = store.add<Vec3>({"position", "m", "where"});
    store.add<Vec3>({"velocity", "m/s", "v"});
    store.add<double>({"mass", "kg", "m"}, 1e-9);
    store.add<double>({"density", "kg/m^3", "rho"}, 1000.0);
    const auto von_mises = store.add<double>({"von_mises", "Pa", "stress"});
    store.append(8);
    for (std::size_t i = 0; i < 8; ++i)
        store[position][i] = {1e-3 * double(i & 1), 1e-3 * double(i >> 1 & 1),
                              1e-3 * double(i >> 2)};
    PvdCollection pvd(run / "run.pvd");
    for (int frame = 0; frame < 3; ++frame) {
        for (std::size_t i = 0; i < 8; ++i) store[von_mises][i] = 1e3 * frame * double(i);
        const std::string file = fmt::format("frames/particles_{:06d}.vtu", frame);
        write_vtu(run / file, store, position, 8);
        pvd.add(0.4 * frame, file, 0, "particles");
    }
    pvd.write();
    ReportOptions options;
    options.snapshot_times = {0.35, 0.8};
    const std::string html = test_files::read_file(write_report(run, options));
    EXPECT_NE(html.find("Snapshots"), std::string::npos);
    // The default fields: von_mises only (the frames have no plastic strain or damage).
    for (const char* png :
         {"snapshot_von_mises_000001_side.png", "snapshot_von_mises_000001_front.png",
          "snapshot_von_mises_000002_side.png"}) {
        EXPECT_TRUE(fs::exists(run / "report" / png)) << png;
        EXPECT_NE(html.find(png), std::string::npos) << png;
    }
    EXPECT_FALSE(fs::exists(run / "report" / "snapshot_von_mises_000000_side.png"));
    // One range for both times: 0 to the largest value of the last frame, 2e3 x 7 Pa.
    EXPECT_NE(html.find("colour range 0 to 1.4e+04"), std::string::npos) << html;

    options.snapshot_fields = {"no_such_field"};
    EXPECT_THROW(write_report(run, options), InputError);
}

TEST(ReportSweep, OverlaysEveryVariantAndListsTheFailedOne) {
    const fs::path sweep = fresh_dir("sweep");
    write(sweep / "soft" / "probes.csv", bite_probes(-1.25, 0.4));
    write(sweep / "soft" / "summary.json", summary_json("jelly-bean-bite"));
    write(sweep / "stiff" / "probes.csv", bite_probes(-1.75, 0.48));
    write(sweep / "stiff" / "summary.json", summary_json("jelly-bean-bite"));
    write(sweep / "sweep.json", R"({
        "scene": {"name": "jelly-bean-bite", "source": "builtin:jelly-bean-bite"},
        "variants": [
          {"name": "soft", "status": "ok", "exit_code": 0, "wall_seconds": 10.5,
           "folder": "x/soft", "overrides": ["material[0].bulk_modulus=2.1e6"], "error": ""},
          {"name": "stiff", "status": "ok", "exit_code": 0, "wall_seconds": 11.5,
           "folder": "x/stiff", "overrides": ["material[0].bulk_modulus=4.2e6"], "error": ""},
          {"name": "broken", "status": "failed", "exit_code": -1, "wall_seconds": 0,
           "folder": null, "overrides": ["material[0].bulk_modulus=-1"],
           "error": "scene.toml:40: variant \"broken\": bulk_modulus must be > 0"}]})");
    ReportOptions options;
    options.images = false;
    const std::string html = test_files::read_file(write_report(sweep, options));
    EXPECT_NE(html.find("Sweep: jelly-bean-bite"), std::string::npos);
    EXPECT_NE(html.find("<td class=\"text\">soft</td>"), std::string::npos);
    EXPECT_NE(html.find("<td class=\"text\">stiff</td>"), std::string::npos);
    EXPECT_NE(html.find("<td>-1.25</td><td>0.4</td>"), std::string::npos) << html;
    EXPECT_NE(html.find("<td>-1.75</td><td>0.48</td>"), std::string::npos);
    EXPECT_NE(html.find("material[0].bulk_modulus=4.2e6"), std::string::npos);
    EXPECT_NE(html.find("<tr class=\"failed\"><td class=\"text\">broken</td>"), std::string::npos);
    EXPECT_NE(html.find("bulk_modulus must be &gt; 0"), std::string::npos);
    EXPECT_NE(html.find("3 variants, 2 ok"), std::string::npos);
    for (const char* plot : {"force.png", "force_magnitude.png", "work.png"})
        EXPECT_TRUE(fs::exists(sweep / "report" / plot)) << plot;
    EXPECT_NE(html.find("src=\"force.png\""), std::string::npos);
}

TEST(ReportSweep, TrendsFitEachVariedParameterAndLeaveSingleVariantsOut) {
    // Three yield stresses with peaks on a line, one K variant (no trend of its own).
    const fs::path sweep = fresh_dir("sweep_trends");
    const double peaks[] = {-0.4, -0.7, -1.0};
    std::string variants;
    for (int k = 0; k < 3; ++k) {
        const std::string name = fmt::format("Y{}", k);
        write(sweep / name / "probes.csv", bite_probes(peaks[k], 0.4));
        write(sweep / name / "summary.json", summary_json("jelly-bean-bite"));
        variants += fmt::format(
            R"({{"name": "{}", "status": "ok", "overrides": ["material[0].yield_stress={}e3"]}},)",
            name, 30 * (k + 1));
    }
    write(sweep / "K" / "probes.csv", bite_probes(-0.6, 0.4));
    write(sweep / "K" / "summary.json", summary_json("jelly-bean-bite"));
    write(sweep / "sweep.json",
          R"({"scene": {"name": "jelly-bean-bite"}, "variants": [)" + variants +
              R"({"name": "K", "status": "ok", "overrides": ["material[0].bulk_modulus=2e6",
                                                             "material[0].shear_modulus=1e6"]}]})");
    ReportOptions options;
    options.images = false;
    const std::string html = test_files::read_file(write_report(sweep, options));
    const auto trends = html.find("<h2>Trends</h2>");
    ASSERT_NE(trends, std::string::npos) << html;
    EXPECT_NE(html.find("<h3>material[0].yield_stress</h3>", trends), std::string::npos);
    EXPECT_EQ(html.find("<h3>material[0].bulk_modulus", trends), std::string::npos);
    // |F| = sqrt(Fz^2 + 0.01^2) (bite_probes' Fx): 0.1 + 1e-5 x but for the last digits; the
    // spread (1.0 - 0.4) / 0.7.
    EXPECT_NE(html.find("<td class=\"text\">Y2</td><td>90000</td><td>1</td>", trends),
              std::string::npos);
    EXPECT_NE(html.find("<td>0.1002 + 9.999e-06 x</td>", trends), std::string::npos) << html;
    EXPECT_NE(html.find("<td class=\"text\">R<sup>2</sup></td><td></td><td>1</td>", trends),
              std::string::npos);
    EXPECT_NE(html.find("<td>85.7 %</td>", trends), std::string::npos);
}

TEST(ReportErrors, MalformedProbesNameTheFileAndLine) {
    const fs::path run = fresh_dir("bad");
    write(run / "probes.csv", "time,lower_teeth_Fz,lower_teeth_work\n0,1,0\n0.1,abc,0\n0.2,1,0\n");
    try {
        write_report(run, {});
        FAIL() << "no error";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("probes.csv:3"), std::string::npos) << message;
        EXPECT_NE(message.find("lower_teeth_Fz"), std::string::npos) << message;
        EXPECT_NE(message.find("'abc'"), std::string::npos) << message;
    }
    write(run / "probes.csv", "time,a,b\n0,1,2\n0.1,1\n0.2,1,2\n");
    try {
        read_probe_data(run / "probes.csv");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("probes.csv:3"), std::string::npos) << e.what();
    }
    // A short last line without its newline (a killed run) is dropped, not an error.
    write(run / "probes.csv", "time,a,b\n0,1,2\n0.1,1,2\n0.2,1");
    EXPECT_EQ(read_probe_data(run / "probes.csv").rows(), 2u);

    const fs::path empty = fresh_dir("empty");
    EXPECT_THROW(write_report(empty, {}), InputError);
    EXPECT_THROW(write_report(empty / "missing", {}), InputError);
}
