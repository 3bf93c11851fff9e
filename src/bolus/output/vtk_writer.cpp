#include "bolus/output/vtk_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "bolus/core/error.hpp"
#include "bolus/core/file_io.hpp"
#include "bolus/core/xml_text.hpp"
#include "bolus/output/raw_bytes.hpp"

namespace bolus {
namespace {

// One array of the appended block: its XML description and how to write its bytes.
struct AppendedArray {
    std::string vtk_type;  // "Float64", "Int32", "Int64", "UInt8"
    std::string name;
    int components = 1;
    std::uint64_t bytes = 0;
    std::function<void(std::ostream&)> write_bytes;
};

// An array whose bytes are a span the caller keeps alive until the file is written.
template <class Element>
AppendedArray span_array(std::string vtk_type, std::string name, int components,
                         std::span<const Element> values) {
    return {std::move(vtk_type), std::move(name), components, values.size_bytes(),
            [values](std::ostream& out) { raw_bytes::write_span(out, values); }};
}

// An array of n generated values value(i), written through a small buffer rather than a
// full-size temporary (connectivity, offsets and cell types of a million particles).
template <class T, class Value>
AppendedArray generated_array(std::string vtk_type, std::string name, std::size_t n, Value value) {
    return {std::move(vtk_type), std::move(name), 1, n * sizeof(T), [n, value](std::ostream& out) {
                constexpr std::size_t chunk = 4096;
                std::vector<T> buffer;
                buffer.reserve(chunk);
                for (std::size_t first = 0; first < n; first += chunk) {
                    buffer.clear();
                    const std::size_t last = std::min(n, first + chunk);
                    for (std::size_t i = first; i < last; ++i) buffer.push_back(value(i));
                    raw_bytes::write_span(out, std::span<const T>(buffer));
                }
            }};
}

// The point-data array of one particle field, its first `count` values.
AppendedArray field_array(const ParticleStore::Field& field, std::size_t count) {
    return std::visit(
        [&](const auto& column) -> AppendedArray {
            using T = typename std::decay_t<decltype(column)>::value_type;
            std::span<const T> values(column.data(), count);
            if constexpr (std::is_same_v<T, double>) {
                return span_array("Float64", field.info.name, 1, values);
            } else if constexpr (std::is_same_v<T, Vec3>) {
                return span_array("Float64", field.info.name, 3, values);
            } else if constexpr (std::is_same_v<T, std::int32_t>) {
                return span_array("Int32", field.info.name, 1, values);
            } else {
                static_assert(std::is_same_v<T, Mat3>);
                return span_array("Float64", field.info.name, 9, values);
            }
        },
        field.data);
}

// Writes `<DataArray .../>` lines for `arrays`, taking each one's offset from `offset`.
void write_array_tags(std::ostream& out, const std::vector<AppendedArray>& arrays,
                      std::uint64_t& offset, std::string_view indent) {
    for (const auto& a : arrays) {
        out << indent << "<DataArray type=\"" << a.vtk_type << "\"";
        if (!a.name.empty()) out << " Name=\"" << xml_escape(a.name) << "\"";
        out << " NumberOfComponents=\"" << a.components << "\" format=\"appended\" offset=\""
            << offset << "\"/>\n";
        offset += sizeof(std::uint64_t) + a.bytes;
    }
}

// The appended block: "_" then, per array, its UInt64 byte count and its bytes, in the order
// the tags were written.
void write_appended_data(std::ostream& out,
                         std::initializer_list<const std::vector<AppendedArray>*> groups) {
    out << "  <AppendedData encoding=\"raw\">\n   _";
    for (const auto* group : groups) {
        for (const auto& a : *group) {
            raw_bytes::write_value(out, a.bytes);
            a.write_bytes(out);
        }
    }
    out << "\n  </AppendedData>\n</VTKFile>\n";
}

constexpr std::string_view xml_declaration = "<?xml version=\"1.0\"?>\n";

std::string vtk_file_tag(std::string_view type) {
    return fmt::format(
        "<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"LittleEndian\" "
        "header_type=\"UInt64\">\n",
        type);
}

constexpr std::uint8_t vtk_vertex = 1;

}  // namespace

void write_vtu(const std::filesystem::path& path, const ParticleStore& store,
               FieldId<Vec3> positions, std::size_t count) {
    if (count > store.size())
        throw std::invalid_argument(
            fmt::format("write_vtu {}: {} particles requested, store has {}", path.string(), count,
                        store.size()));
    if (!positions.valid() || positions.index >= store.fields().size() ||
        !std::holds_alternative<std::vector<Vec3>>(store.fields()[positions.index].data))
        throw std::invalid_argument(
            fmt::format("write_vtu {}: positions is not a Vec3 field of the store", path.string()));

    std::vector<AppendedArray> point_data;
    for (std::size_t f = 0; f < store.fields().size(); ++f) {
        const auto& field = store.fields()[f];
        if (field.info.output && f != positions.index)
            point_data.push_back(field_array(field, count));
    }
    const std::vector<AppendedArray> points = {field_array(store.fields()[positions.index], count)};
    const std::vector<AppendedArray> cells = {
        generated_array<std::int64_t>("Int64", "connectivity", count,
                                      [](std::size_t i) { return std::int64_t(i); }),
        generated_array<std::int64_t>("Int64", "offsets", count,
                                      [](std::size_t i) { return std::int64_t(i + 1); }),
        generated_array<std::uint8_t>("UInt8", "types", count,
                                      [](std::size_t) { return vtk_vertex; }),
    };

    write_file_atomically(path, [&](std::ostream& out) {
        std::uint64_t offset = 0;
        out << xml_declaration << vtk_file_tag("UnstructuredGrid") << "  <UnstructuredGrid>\n"
            << "    <Piece NumberOfPoints=\"" << count << "\" NumberOfCells=\"" << count << "\">\n"
            << "      <PointData>\n";
        write_array_tags(out, point_data, offset, "        ");
        out << "      </PointData>\n      <Points>\n";
        write_array_tags(out, points, offset, "        ");
        out << "      </Points>\n      <Cells>\n";
        write_array_tags(out, cells, offset, "        ");
        out << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
        write_appended_data(out, {&point_data, &points, &cells});
    });
}

void write_vtp(const std::filesystem::path& path, std::span<const Vec3> vertices,
               std::span<const std::array<std::uint32_t, 3>> triangles,
               const std::vector<std::pair<std::string, std::vector<Vec3>>>& vertex_vectors) {
    for (std::size_t t = 0; t < triangles.size(); ++t)
        for (std::uint32_t v : triangles[t])
            if (v >= vertices.size())
                throw std::invalid_argument(
                    fmt::format("write_vtp {}: triangle {} uses vertex {}, only {} vertices",
                                path.string(), t, v, vertices.size()));

    std::vector<AppendedArray> point_data;
    for (const auto& [name, values] : vertex_vectors) {
        if (values.size() != vertices.size())
            throw std::invalid_argument(
                fmt::format("write_vtp {}: vertex array '{}' has {} values for {} vertices",
                            path.string(), name, values.size(), vertices.size()));
        point_data.push_back(span_array("Float64", name, 3, std::span<const Vec3>(values)));
    }
    const std::vector<AppendedArray> points = {span_array("Float64", "", 3, vertices)};
    const std::vector<AppendedArray> polys = {
        generated_array<std::int64_t>(
            "Int64", "connectivity", 3 * triangles.size(),
            [triangles](std::size_t i) { return std::int64_t(triangles[i / 3][i % 3]); }),
        generated_array<std::int64_t>("Int64", "offsets", triangles.size(),
                                      [](std::size_t i) { return std::int64_t(3 * (i + 1)); }),
    };

    write_file_atomically(path, [&](std::ostream& out) {
        std::uint64_t offset = 0;
        out << xml_declaration << vtk_file_tag("PolyData") << "  <PolyData>\n"
            << "    <Piece NumberOfPoints=\"" << vertices.size()
            << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\""
            << triangles.size() << "\">\n"
            << "      <PointData>\n";
        write_array_tags(out, point_data, offset, "        ");
        out << "      </PointData>\n      <Points>\n";
        write_array_tags(out, points, offset, "        ");
        out << "      </Points>\n      <Polys>\n";
        write_array_tags(out, polys, offset, "        ");
        out << "      </Polys>\n    </Piece>\n  </PolyData>\n";
        write_appended_data(out, {&point_data, &points, &polys});
    });
}

// ---------------------------------------------------------------------------------------------
// PvdCollection

PvdCollection::PvdCollection(std::filesystem::path pvd_file) : path_(std::move(pvd_file)) {}

void PvdCollection::add(double time, std::string relative_file, int part, std::string name) {
    if (name.empty()) {
        auto same_part = std::find_if(entries_.rbegin(), entries_.rend(),
                                      [&](const Entry& e) { return e.part == part; });
        name = same_part != entries_.rend() ? same_part->name : fmt::format("part{}", part);
    }
    entries_.push_back({time, std::move(relative_file), part, std::move(name)});
}

void PvdCollection::write() const {
    std::string text(xml_declaration);
    text += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
    text += "  <Collection>\n";
    for (const auto& e : entries_) {
        // {} is the shortest representation that parses back to the same double.
        text += fmt::format(
            "    <DataSet timestep=\"{}\" group=\"\" part=\"{}\" name=\"{}\" file=\"{}\"/>\n",
            e.time, e.part, xml_escape(e.name), xml_escape(e.file));
    }
    text += "  </Collection>\n</VTKFile>\n";
    write_file_atomically(path_, text);
}

void PvdCollection::truncate_after(double time) {
    std::erase_if(entries_, [time](const Entry& e) { return e.time > time; });
}

namespace {

template <class Number>
Number parse_number(const std::string& text, const std::string& where) {
    Number value{};
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size())
        throw InputError(fmt::format("{}: '{}' is not a number", where, text));
    return value;
}

}  // namespace

PvdCollection PvdCollection::load(const std::filesystem::path& pvd_file) {
    std::ifstream in(pvd_file, std::ios::binary);
    if (!in) throw InputError(fmt::format("cannot read the collection {}", pvd_file.string()));
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();
    const std::string where = pvd_file.string();
    if (text.find("<Collection") == std::string::npos)
        throw InputError(fmt::format("{}: not a VTK collection (no <Collection>)", where));

    PvdCollection collection(pvd_file);
    constexpr std::string_view open = "<DataSet";
    for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at)) {
        const std::size_t end = text.find('>', at);
        if (end == std::string::npos)
            throw InputError(fmt::format("{}: unterminated <DataSet", where));
        std::string_view body(text.data() + at + open.size(), end - at - open.size());
        if (!body.empty() && body.back() == '/') body.remove_suffix(1);
        Entry entry;
        bool has_time = false, has_file = false;
        for (auto& [key, value] : xml_attributes(body, where)) {
            if (key == "timestep") {
                entry.time = parse_number<double>(value, where);
                has_time = true;
            } else if (key == "file") {
                entry.file = std::move(value);
                has_file = true;
            } else if (key == "part") {
                entry.part = parse_number<int>(value, where);
            } else if (key == "name") {
                entry.name = std::move(value);
            }
        }
        if (!has_time || !has_file)
            throw InputError(fmt::format("{}: a DataSet without timestep or file", where));
        collection.entries_.push_back(std::move(entry));
        at = end;
    }
    return collection;
}

}  // namespace bolus
