// VTU/VTP frames and the PVD collection: the XML lists the right arrays, the appended raw block
// has the right byte counts, and the bytes read back bit-exactly.
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "bolus/core/error.hpp"
#include "bolus/output/vtk_writer.hpp"

using namespace bolus;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
    return test_files::fresh_dir("output_vtk_" + name);
}
using test_files::read_file;

struct ParsedArray {
    std::map<std::string, std::string> attributes;
    std::string bytes;  // the payload of its appended block
};

// A minimal reader of what write_vtu/write_vtp produce: the XML part, each DataArray's
// attributes, and each appended block (checking every UInt64 byte count along the way).
struct ParsedVtk {
    std::string xml;
    std::vector<ParsedArray> arrays;

    const ParsedArray& array(const std::string& name) const {
        for (const auto& a : arrays)
            if (a.attributes.count("Name") && a.attributes.at("Name") == name) return a;
        throw std::runtime_error("no array " + name);
    }
};

ParsedVtk parse_vtk(const fs::path& p) {
    const std::string text = read_file(p);
    ParsedVtk parsed;
    const std::string open = "<AppendedData encoding=\"raw\">";
    const std::size_t appended = text.find(open);
    EXPECT_NE(appended, std::string::npos);
    const std::size_t underscore = text.find('_', appended + open.size());
    EXPECT_NE(underscore, std::string::npos);
    const std::size_t data = underscore + 1;
    parsed.xml = text.substr(0, appended);

    const std::regex tag("<DataArray([^>]*)/>");
    const std::regex attribute("(\\w+)=\"([^\"]*)\"");
    std::uint64_t expected_offset = 0;
    for (auto t = std::sregex_iterator(parsed.xml.begin(), parsed.xml.end(), tag);
         t != std::sregex_iterator(); ++t) {
        ParsedArray a;
        const std::string body = (*t)[1];
        for (auto m = std::sregex_iterator(body.begin(), body.end(), attribute);
             m != std::sregex_iterator(); ++m)
            a.attributes[(*m)[1]] = (*m)[2];
        EXPECT_EQ(a.attributes["format"], "appended");
        const std::uint64_t offset = std::stoull(a.attributes["offset"]);
        EXPECT_EQ(offset, expected_offset) << "blocks are contiguous, in tag order";
        std::uint64_t n = 0;
        std::memcpy(&n, text.data() + data + offset, sizeof n);
        a.bytes = text.substr(data + offset + 8, n);
        EXPECT_EQ(a.bytes.size(), n);
        expected_offset = offset + 8 + n;
        parsed.arrays.push_back(std::move(a));
    }
    EXPECT_EQ(text.substr(data + expected_offset), "\n  </AppendedData>\n</VTKFile>\n");
    return parsed;
}

template <class T>
std::string bytes_of(std::span<const T> values) {
    return std::string(reinterpret_cast<const char*>(values.data()), values.size_bytes());
}

template <class T>
std::vector<T> values_of(const std::string& bytes) {
    std::vector<T> v(bytes.size() / sizeof(T));
    std::memcpy(v.data(), bytes.data(), bytes.size());
    return v;
}

struct TestStore {
    ParticleStore store;
    FieldId<Vec3> position, velocity;
    FieldId<double> density, scratch;
    FieldId<std::int32_t> body, neighbours;
    FieldId<Mat3> stress;

    TestStore() {
        position = store.add<Vec3>({"position", "m", "particle position"});
        density = store.add<double>({"density", "kg/m^3", "mass density"}, 1000.0);
        velocity = store.add<Vec3>({"velocity", "m/s", "velocity"});
        body = store.add<std::int32_t>({"body", "1", "body index"}, -1);
        stress = store.add<Mat3>({"stress", "Pa", "Cauchy stress"});
        scratch = store.add<double>({"scratch", "1", "not for output", false, true});
        neighbours = store.add<std::int32_t>({"neighbour_count", "1", "derived", true, false});
        store.append(5);
        for (std::size_t i = 0; i < 5; ++i) {
            const double x = 0.1 * double(i) + 0.2;  // not exactly representable
            store[position][i] = {x, -x / 3, 1e-300 * x};
            store[density][i] = 1000 + x;
            store[velocity][i] = {x, x * x, -0.0};
            store[body][i] = std::int32_t(i) - 2;
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) store[stress][i](r, c) = x * (3 * r + c) + 1.0 / 7;
            store[scratch][i] = 42;
            store[neighbours][i] = 30 + std::int32_t(i);
        }
        store[density][3] = std::numeric_limits<double>::quiet_NaN();
    }
};

}  // namespace

TEST(VtkWriter, VtuListsOutputArraysWithComponents) {
    const fs::path dir = fresh_dir("vtu_arrays");
    TestStore t;
    write_vtu(dir / "frame.vtu", t.store, t.position, 4);
    const ParsedVtk vtu = parse_vtk(dir / "frame.vtu");

    EXPECT_NE(vtu.xml.find("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                           "byte_order=\"LittleEndian\" header_type=\"UInt64\">"),
              std::string::npos);
    EXPECT_NE(vtu.xml.find("<Piece NumberOfPoints=\"4\" NumberOfCells=\"4\">"), std::string::npos);

    struct Expected {
        std::string name, type;
        int components;
    };
    const Expected point_data[] = {{"density", "Float64", 1},
                                   {"velocity", "Float64", 3},
                                   {"body", "Int32", 1},
                                   {"stress", "Float64", 9},
                                   {"neighbour_count", "Int32", 1}};
    const std::size_t type_bytes[] = {8, 8, 4, 8, 4};
    // PointData first (no position, no scratch), then Points, then the three cell arrays.
    ASSERT_EQ(vtu.arrays.size(), 5u + 1u + 3u);
    for (std::size_t k = 0; k < 5; ++k) {
        const auto& a = vtu.arrays[k];
        EXPECT_EQ(a.attributes.at("Name"), point_data[k].name);
        EXPECT_EQ(a.attributes.at("type"), point_data[k].type);
        EXPECT_EQ(a.attributes.at("NumberOfComponents"), std::to_string(point_data[k].components));
        EXPECT_EQ(a.bytes.size(), 4 * point_data[k].components * type_bytes[k]);
    }
    EXPECT_EQ(vtu.xml.find("scratch"), std::string::npos);
    const std::size_t points_tag = vtu.xml.find("<Points>");
    ASSERT_NE(points_tag, std::string::npos);
    EXPECT_LT(vtu.xml.find("Name=\"position\""), vtu.xml.find("</Points>"));
    EXPECT_GT(vtu.xml.find("Name=\"position\""), points_tag);
    EXPECT_EQ(vtu.arrays[5].attributes.at("NumberOfComponents"), "3");
    EXPECT_EQ(vtu.array("connectivity").attributes.at("type"), "Int64");
    EXPECT_EQ(vtu.array("offsets").attributes.at("type"), "Int64");
    EXPECT_EQ(vtu.array("types").attributes.at("type"), "UInt8");
    EXPECT_FALSE(fs::exists(dir / "frame.vtu.tmp"));
}

TEST(VtkWriter, VtuBytesReadBackBitwise) {
    const fs::path dir = fresh_dir("vtu_bytes");
    TestStore t;
    write_vtu(dir / "frame.vtu", t.store, t.position, 4);
    const ParsedVtk vtu = parse_vtk(dir / "frame.vtu");
    const auto& cs = t.store;
    EXPECT_EQ(vtu.array("position").bytes, bytes_of(cs[t.position].first(4)));
    EXPECT_EQ(vtu.array("density").bytes, bytes_of(cs[t.density].first(4)));  // NaN included
    EXPECT_EQ(vtu.array("velocity").bytes, bytes_of(cs[t.velocity].first(4)));
    EXPECT_EQ(vtu.array("body").bytes, bytes_of(cs[t.body].first(4)));
    EXPECT_EQ(vtu.array("stress").bytes, bytes_of(cs[t.stress].first(4)));
    EXPECT_EQ(values_of<std::int64_t>(vtu.array("connectivity").bytes),
              (std::vector<std::int64_t>{0, 1, 2, 3}));
    EXPECT_EQ(values_of<std::int64_t>(vtu.array("offsets").bytes),
              (std::vector<std::int64_t>{1, 2, 3, 4}));
    EXPECT_EQ(values_of<std::uint8_t>(vtu.array("types").bytes),
              (std::vector<std::uint8_t>{1, 1, 1, 1}));
}

TEST(VtkWriter, VtuOfNoParticlesIsValid) {
    const fs::path dir = fresh_dir("vtu_empty");
    TestStore t;
    write_vtu(dir / "frame.vtu", t.store, t.position, 0);
    const ParsedVtk vtu = parse_vtk(dir / "frame.vtu");
    EXPECT_NE(vtu.xml.find("NumberOfPoints=\"0\""), std::string::npos);
    for (const auto& a : vtu.arrays) EXPECT_TRUE(a.bytes.empty());
}

TEST(VtkWriter, VtuRejectsBadArguments) {
    const fs::path dir = fresh_dir("vtu_bad");
    TestStore t;
    EXPECT_THROW(write_vtu(dir / "f.vtu", t.store, t.position, 6), std::invalid_argument);
    EXPECT_THROW(write_vtu(dir / "f.vtu", t.store, FieldId<Vec3>{}, 1), std::invalid_argument);
    // The index of a non-Vec3 field.
    EXPECT_THROW(write_vtu(dir / "f.vtu", t.store, FieldId<Vec3>{t.density.index}, 1),
                 std::invalid_argument);
    EXPECT_FALSE(fs::exists(dir / "f.vtu"));
}

TEST(VtkWriter, VtpWritesPolysAndVertexVectors) {
    const fs::path dir = fresh_dir("vtp");
    const std::vector<Vec3> vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.1}, {1, 1, 0.3}};
    const std::vector<std::array<std::uint32_t, 3>> triangles = {{0, 1, 2}, {1, 3, 2}};
    const std::vector<Vec3> velocity = {{0.1, 0, 0}, {0.2, 0, 0}, {0.3, 0, 0}, {0.4, 0, -0.0}};
    write_vtp(dir / "wall.vtp", vertices, triangles, {{"velocity", velocity}});
    const ParsedVtk vtp = parse_vtk(dir / "wall.vtp");

    EXPECT_NE(vtp.xml.find("<VTKFile type=\"PolyData\" version=\"1.0\" "
                           "byte_order=\"LittleEndian\" header_type=\"UInt64\">"),
              std::string::npos);
    EXPECT_NE(vtp.xml.find("NumberOfPoints=\"4\""), std::string::npos);
    EXPECT_NE(vtp.xml.find("NumberOfPolys=\"2\""), std::string::npos);
    ASSERT_EQ(vtp.arrays.size(), 4u);  // velocity, points, connectivity, offsets
    EXPECT_EQ(vtp.array("velocity").attributes.at("NumberOfComponents"), "3");
    EXPECT_EQ(vtp.array("velocity").bytes, bytes_of(std::span<const Vec3>(velocity)));
    EXPECT_EQ(vtp.arrays[1].attributes.at("NumberOfComponents"), "3");
    EXPECT_EQ(vtp.arrays[1].bytes, bytes_of(std::span<const Vec3>(vertices)));
    const std::size_t polys = vtp.xml.find("<Polys>");
    ASSERT_NE(polys, std::string::npos);
    EXPECT_GT(vtp.xml.find("Name=\"connectivity\""), polys);
    EXPECT_EQ(values_of<std::int64_t>(vtp.array("connectivity").bytes),
              (std::vector<std::int64_t>{0, 1, 2, 1, 3, 2}));
    EXPECT_EQ(values_of<std::int64_t>(vtp.array("offsets").bytes),
              (std::vector<std::int64_t>{3, 6}));
}

TEST(VtkWriter, VtpRejectsBadIndexAndArraySize) {
    const fs::path dir = fresh_dir("vtp_bad");
    const std::vector<Vec3> vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const std::vector<std::array<std::uint32_t, 3>> bad = {{0, 1, 3}};
    EXPECT_THROW(write_vtp(dir / "w.vtp", vertices, bad), std::invalid_argument);
    const std::vector<std::array<std::uint32_t, 3>> good = {{0, 1, 2}};
    EXPECT_THROW(write_vtp(dir / "w.vtp", vertices, good, {{"v", std::vector<Vec3>(2)}}),
                 std::invalid_argument);
    EXPECT_FALSE(fs::exists(dir / "w.vtp"));
}

TEST(OutputPvd, WriteLoadTruncate) {
    const fs::path dir = fresh_dir("pvd");
    PvdCollection pvd(dir / "run.pvd");
    const double t1 = 0.1 + 0.2;  // 0.30000000000000004: must survive the text round trip
    pvd.add(0, "frames/particles_0.vtu", 0, "particles");
    pvd.add(0, "frames/jaw_0.vtp", 1, "jaw & teeth");
    pvd.add(t1, "frames/particles_1.vtu");
    pvd.add(t1, "frames/jaw_1.vtp", 1);
    pvd.add(1e-5 * 7, "frames/particles_2.vtu", 0);
    pvd.write();

    const std::string text = read_file(dir / "run.pvd");
    EXPECT_NE(text.find("<VTKFile type=\"Collection\""), std::string::npos);
    EXPECT_NE(text.find("<DataSet timestep=\"0\" group=\"\" part=\"1\" name=\"jaw &amp; teeth\" "
                        "file=\"frames/jaw_0.vtp\"/>"),
              std::string::npos);

    PvdCollection loaded = PvdCollection::load(dir / "run.pvd");
    ASSERT_EQ(loaded.entries().size(), 5u);
    EXPECT_EQ(loaded.entries()[2].time, t1);           // bitwise, not near
    EXPECT_EQ(loaded.entries()[2].name, "particles");  // reused from part 0
    EXPECT_EQ(loaded.entries()[3].name, "jaw & teeth");
    EXPECT_EQ(loaded.entries()[3].part, 1);
    EXPECT_EQ(loaded.entries()[4].time, 1e-5 * 7);
    EXPECT_EQ(loaded.entries()[4].file, "frames/particles_2.vtu");

    loaded.truncate_after(t1);
    ASSERT_EQ(loaded.entries().size(), 5u);  // the boundary is kept
    loaded.truncate_after(0.3);              // just below t1: both parts at t1 go
    ASSERT_EQ(loaded.entries().size(), 3u);
    EXPECT_EQ(loaded.entries()[2].time, 1e-5 * 7);
    loaded.add(0.2, "frames/particles_2b.vtu");
    EXPECT_EQ(loaded.entries().back().name, "particles");
    loaded.write();
    const PvdCollection again = PvdCollection::load(dir / "run.pvd");
    ASSERT_EQ(again.entries().size(), 4u);
    EXPECT_EQ(again.entries().back().file, "frames/particles_2b.vtu");
    EXPECT_EQ(again.entries().back().time, 0.2);
}

TEST(OutputPvd, LoadErrorsAreInputErrorsNamingTheFile) {
    const fs::path dir = fresh_dir("pvd_bad");
    const fs::path missing = dir / "missing.pvd";
    try {
        PvdCollection::load(missing);
        FAIL() << "no throw";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos);
    }
    const fs::path bad = dir / "bad.pvd";
    std::ofstream(bad) << "<VTKFile type=\"Collection\"><Collection>"
                          "<DataSet timestep=\"abc\" file=\"x.vtu\"/></Collection></VTKFile>";
    try {
        PvdCollection::load(bad);
        FAIL() << "no throw";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos);
    }
}
