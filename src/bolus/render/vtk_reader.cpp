#include "bolus/render/vtk_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <utility>

#include "bolus/core/error.hpp"
#include "bolus/core/xml_text.hpp"

namespace bolus {
namespace {

using Attributes = std::vector<std::pair<std::string, std::string>>;

// One tag of the XML header: its name ("DataArray", "/Points", ...), its attributes, and the
// section (PointData, Points, Cells, Polys, ...) it lies in.
struct Tag {
    std::string name;
    Attributes attributes;
    std::string section;
};

const std::string* attribute(const Tag& tag, std::string_view key) {
    for (const auto& [k, v] : tag.attributes)
        if (k == key) return &v;
    return nullptr;
}

// Everything one file's reading needs: its name for messages, its bytes, where the appended
// data starts and the size of each array's byte-count header.
class VtkFile {
  public:
    VtkFile(const std::filesystem::path& path, std::string_view expected_type)
        : where_(path.string()) {
        std::ifstream in(path, std::ios::binary);
        if (!in) throw InputError(fmt::format("cannot read {}", where_));
        bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());

        const std::size_t appended = bytes_.find("<AppendedData");
        if (appended == std::string::npos)
            throw InputError(fmt::format(
                "{}: no <AppendedData> block (only bolus's raw appended files are read)", where_));
        parse_header(std::string_view(bytes_).substr(0, appended));

        const Tag* file = find_tag("VTKFile");
        if (!file) throw InputError(fmt::format("{}: not a VTK XML file (no <VTKFile>)", where_));
        const std::string* type = attribute(*file, "type");
        if (!type || *type != expected_type)
            throw InputError(fmt::format("{}: a VTK '{}' file, expected '{}'", where_,
                                         type ? *type : "?", expected_type));
        if (const std::string* order = attribute(*file, "byte_order");
            order && *order != "LittleEndian")
            throw InputError(
                fmt::format("{}: byte order {} (only LittleEndian is read)", where_, *order));
        if (attribute(*file, "compressor"))
            throw InputError(fmt::format("{}: compressed data is not read", where_));
        const std::string* header = attribute(*file, "header_type");
        if (!header || *header == "UInt32")
            header_bytes_ = 4;
        else if (*header == "UInt64")
            header_bytes_ = 8;
        else
            throw InputError(
                fmt::format("{}: header_type {} (UInt32 or UInt64 expected)", where_, *header));

        const std::size_t tag_end = bytes_.find('>', appended);
        const std::string appended_tag = bytes_.substr(appended, tag_end - appended);
        if (appended_tag.find("encoding=\"raw\"") == std::string::npos)
            throw InputError(
                fmt::format("{}: <AppendedData> is not raw (base64 is not read)", where_));
        const std::size_t underscore =
            tag_end == std::string::npos ? std::string::npos : bytes_.find('_', tag_end);
        if (underscore == std::string::npos)
            throw InputError(fmt::format("{}: <AppendedData> without its '_' marker", where_));
        data_start_ = underscore + 1;
    }

    const std::string& where() const { return where_; }
    const std::vector<Tag>& tags() const { return tags_; }

    const Tag* find_tag(std::string_view name) const {
        for (const auto& t : tags_)
            if (t.name == name) return &t;
        return nullptr;
    }

    std::size_t count_attribute(const Tag& tag, std::string_view key) const {
        const std::string* text = attribute(tag, key);
        if (!text) throw InputError(fmt::format("{}: <{}> without {}", where_, tag.name, key));
        return parse_count(*text, key);
    }

    // The values of one appended DataArray, converted to double.
    VtkArray read_array(const Tag& tag) const {
        VtkArray array;
        if (const std::string* name = attribute(tag, "Name")) array.name = *name;
        const std::string label = array.name.empty() ? "<unnamed>" : array.name;
        const std::string* type = attribute(tag, "type");
        if (!type) throw InputError(fmt::format("{}: DataArray {} has no type", where_, label));
        array.type = *type;
        if (const std::string* c = attribute(tag, "NumberOfComponents"))
            array.components = static_cast<int>(parse_count(*c, "NumberOfComponents"));
        if (array.components < 1)
            throw InputError(
                fmt::format("{}: DataArray {} has {} components", where_, label, array.components));
        const std::string* format = attribute(tag, "format");
        if (!format || *format != "appended")
            throw InputError(fmt::format(
                "{}: DataArray {} is not in the appended block (format {}; only appended is read)",
                where_, label, format ? *format : "ascii"));
        const std::string* offset_text = attribute(tag, "offset");
        if (!offset_text)
            throw InputError(fmt::format("{}: DataArray {} has no offset", where_, label));
        const std::size_t offset = parse_count(*offset_text, "offset");

        const std::size_t header_at = data_start_ + offset;
        if (header_at + header_bytes_ > bytes_.size())
            throw InputError(fmt::format(
                "{}: truncated: array {} starts at byte {} of the appended data, the file ends "
                "at {}",
                where_, label, offset, bytes_.size() - std::min(bytes_.size(), data_start_)));
        std::uint64_t size = 0;
        if (header_bytes_ == 8) {
            std::memcpy(&size, bytes_.data() + header_at, 8);
        } else {
            std::uint32_t size32 = 0;
            std::memcpy(&size32, bytes_.data() + header_at, 4);
            size = size32;
        }
        const std::size_t values_at = header_at + header_bytes_;
        if (size > bytes_.size() - values_at)
            throw InputError(
                fmt::format("{}: truncated: array {} needs {} bytes, only {} are left in the file",
                            where_, label, size, bytes_.size() - values_at));
        const char* data = bytes_.data() + values_at;
        bool known = true;
        auto convert = [&]<class T>(T) {
            if (size % sizeof(T) != 0)
                throw InputError(fmt::format("{}: array {} has {} bytes, not a whole number of {}",
                                             where_, label, size, array.type));
            const std::size_t n = size / sizeof(T);
            array.values.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                T value;
                std::memcpy(&value, data + i * sizeof(T), sizeof(T));
                array.values[i] = static_cast<double>(value);
            }
        };
        if (array.type == "Float64")
            convert(double{});
        else if (array.type == "Float32")
            convert(float{});
        else if (array.type == "Int64")
            convert(std::int64_t{});
        else if (array.type == "UInt64")
            convert(std::uint64_t{});
        else if (array.type == "Int32")
            convert(std::int32_t{});
        else if (array.type == "UInt32")
            convert(std::uint32_t{});
        else if (array.type == "Int16")
            convert(std::int16_t{});
        else if (array.type == "UInt16")
            convert(std::uint16_t{});
        else if (array.type == "Int8")
            convert(std::int8_t{});
        else if (array.type == "UInt8")
            convert(std::uint8_t{});
        else
            known = false;
        if (!known)
            throw InputError(
                fmt::format("{}: array {} has the unknown type {}", where_, label, array.type));
        if (array.values.size() % static_cast<std::size_t>(array.components) != 0)
            throw InputError(
                fmt::format("{}: array {} has {} values, not a multiple of its {} "
                            "components",
                            where_, label, array.values.size(), array.components));
        return array;
    }

    // The DataArray tags of `section` ("PointData", "Points", ...), in file order.
    std::vector<const Tag*> arrays_in(std::string_view section) const {
        std::vector<const Tag*> out;
        for (const auto& t : tags_)
            if (t.name == "DataArray" && t.section == section) out.push_back(&t);
        return out;
    }

    std::vector<Vec3> read_points(std::size_t count) const {
        const auto tags = arrays_in("Points");
        if (tags.size() != 1)
            throw InputError(
                fmt::format("{}: <Points> holds {} arrays, expected 1", where_, tags.size()));
        const VtkArray a = read_array(*tags[0]);
        if (a.components != 3 || a.tuples() != count)
            throw InputError(
                fmt::format("{}: <Points> has {} values of {} components for {} "
                            "points",
                            where_, a.values.size(), a.components, count));
        std::vector<Vec3> points(count);
        for (std::size_t i = 0; i < count; ++i)
            points[i] = {a.values[3 * i], a.values[3 * i + 1], a.values[3 * i + 2]};
        return points;
    }

    std::vector<VtkArray> read_point_data(std::size_t count) const {
        std::vector<VtkArray> arrays;
        for (const Tag* t : arrays_in("PointData")) {
            VtkArray a = read_array(*t);
            if (a.tuples() != count || a.values.size() % static_cast<std::size_t>(a.components))
                throw InputError(fmt::format("{}: point array {} has {} tuples for {} points",
                                             where_, a.name, a.tuples(), count));
            arrays.push_back(std::move(a));
        }
        return arrays;
    }

  private:
    std::size_t parse_count(const std::string& text, std::string_view key) const {
        std::size_t value = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (ec != std::errc() || end != text.data() + text.size())
            throw InputError(fmt::format("{}: {}=\"{}\" is not a count", where_, key, text));
        return value;
    }

    void parse_header(std::string_view header) {
        static constexpr std::string_view sections[] = {
            "PointData", "CellData", "Points", "Cells", "Polys", "Verts", "Lines", "Strips"};
        std::string section;
        for (std::size_t at = header.find('<'); at != std::string_view::npos;
             at = header.find('<', at)) {
            const std::size_t end = header.find('>', at);
            if (end == std::string_view::npos)
                throw InputError(fmt::format("{}: unterminated tag in the XML header", where_));
            std::string_view body = header.substr(at + 1, end - at - 1);
            at = end;
            if (body.empty() || body[0] == '?' || body[0] == '!') continue;
            const bool self_closing = body.back() == '/';
            if (self_closing) body.remove_suffix(1);
            std::size_t name_end = 0;
            while (name_end < body.size() &&
                   !std::isspace(static_cast<unsigned char>(body[name_end])))
                ++name_end;
            Tag tag;
            tag.name = std::string(body.substr(0, name_end));
            tag.section = section;
            tag.attributes = xml_attributes(body.substr(name_end), where_);
            const bool is_section =
                std::find(std::begin(sections), std::end(sections), tag.name) != std::end(sections);
            if (is_section && !self_closing) section = tag.name;
            if (!tag.name.empty() && tag.name[0] == '/' && tag.name.substr(1) == section)
                section.clear();
            tags_.push_back(std::move(tag));
        }
    }

    std::string where_;
    std::string bytes_;
    std::vector<Tag> tags_;
    std::size_t data_start_ = 0;
    std::size_t header_bytes_ = 8;
};

const VtkArray* find_array(const std::vector<VtkArray>& arrays, std::string_view name) {
    for (const auto& a : arrays)
        if (a.name == name) return &a;
    return nullptr;
}

const VtkArray& require(const std::vector<VtkArray>& arrays, std::string_view name,
                        const std::string& where, std::string_view section) {
    const VtkArray* a = find_array(arrays, name);
    if (!a) throw InputError(fmt::format("{}: <{}> has no '{}' array", where, section, name));
    return *a;
}

}  // namespace

const VtkArray* VtuFrame::find(std::string_view name) const {
    return find_array(point_data, name);
}

const VtkArray* VtpSurface::find(std::string_view name) const {
    return find_array(point_data, name);
}

VtuFrame read_vtu(const std::filesystem::path& path) {
    const VtkFile file(path, "UnstructuredGrid");
    const Tag* piece = file.find_tag("Piece");
    if (!piece) throw InputError(fmt::format("{}: no <Piece>", file.where()));
    const std::size_t count = file.count_attribute(*piece, "NumberOfPoints");
    VtuFrame frame;
    frame.points = file.read_points(count);
    frame.point_data = file.read_point_data(count);
    return frame;
}

VtpSurface read_vtp(const std::filesystem::path& path) {
    const VtkFile file(path, "PolyData");
    const Tag* piece = file.find_tag("Piece");
    if (!piece) throw InputError(fmt::format("{}: no <Piece>", file.where()));
    const std::size_t count = file.count_attribute(*piece, "NumberOfPoints");
    const std::size_t polys = file.count_attribute(*piece, "NumberOfPolys");
    VtpSurface surface;
    surface.points = file.read_points(count);
    surface.point_data = file.read_point_data(count);
    if (polys == 0) return surface;

    std::vector<VtkArray> poly_arrays;
    for (const Tag* t : file.arrays_in("Polys")) poly_arrays.push_back(file.read_array(*t));
    const VtkArray& connectivity = require(poly_arrays, "connectivity", file.where(), "Polys");
    const VtkArray& offsets = require(poly_arrays, "offsets", file.where(), "Polys");
    if (offsets.values.size() != polys)
        throw InputError(fmt::format("{}: {} polygon offsets for {} polygons", file.where(),
                                     offsets.values.size(), polys));
    std::size_t first = 0;
    for (std::size_t p = 0; p < polys; ++p) {
        const double end_value = offsets.values[p];
        const std::size_t end = end_value >= 0 ? static_cast<std::size_t>(end_value) : 0;
        if (end < first || end > connectivity.values.size())
            throw InputError(
                fmt::format("{}: polygon {} ends at {}, outside its connectivity of "
                            "{}",
                            file.where(), p, end_value, connectivity.values.size()));
        std::vector<std::uint32_t> corners;
        for (std::size_t k = first; k < end; ++k) {
            const double v = connectivity.values[k];
            if (!(v >= 0 && v < static_cast<double>(count)))
                throw InputError(fmt::format("{}: polygon {} uses vertex {}, only {} vertices",
                                             file.where(), p, v, count));
            corners.push_back(static_cast<std::uint32_t>(v));
        }
        for (std::size_t k = 1; k + 1 < corners.size(); ++k)
            surface.triangles.push_back({corners[0], corners[k], corners[k + 1]});
        first = end;
    }
    return surface;
}

}  // namespace bolus
