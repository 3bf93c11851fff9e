#include "bolus/output/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <string_view>
#include <type_traits>

#include "bolus/core/error.hpp"
#include "bolus/core/file_io.hpp"
#include "bolus/output/raw_bytes.hpp"

namespace bolus {
namespace {

constexpr std::array<char, 8> magic = {'B', 'O', 'L', 'U', 'S', 'C', 'K', 'P'};
constexpr std::uint64_t preamble_bytes =
    magic.size() + sizeof(std::uint32_t) + sizeof(std::uint64_t);

template <class T>
constexpr std::string_view type_name() {
    if constexpr (std::is_same_v<T, double>)
        return "float64";
    else if constexpr (std::is_same_v<T, Vec3>)
        return "vec3";
    else if constexpr (std::is_same_v<T, std::int32_t>)
        return "int32";
    else {
        static_assert(std::is_same_v<T, Mat3>);
        return "mat3";
    }
}

using Column = ParticleStore::Column;

std::string_view column_type(const Column& column) {
    return std::visit(
        [](const auto& c) { return type_name<typename std::decay_t<decltype(c)>::value_type>(); },
        column);
}

std::size_t element_bytes(const Column& column) {
    return std::visit(
        [](const auto& c) { return sizeof(typename std::decay_t<decltype(c)>::value_type); },
        column);
}

// Bytes per particle of a type named in a checkpoint header, 0 for an unknown name.
std::size_t element_bytes(std::string_view type) {
    if (type == type_name<double>()) return sizeof(double);
    if (type == type_name<Vec3>()) return sizeof(Vec3);
    if (type == type_name<std::int32_t>()) return sizeof(std::int32_t);
    if (type == type_name<Mat3>()) return sizeof(Mat3);
    return 0;
}

[[noreturn]] void fail(const std::filesystem::path& path, std::string_view what) {
    throw InputError(fmt::format("checkpoint {}: {}", path.string(), what));
}

// One column listed in a checkpoint header, matched to the store's field.
struct SavedField {
    std::string name;
    std::string type;
    std::uint64_t count = 0;
    std::uint64_t bytes = 0;
    std::size_t store_index = 0;
};

}  // namespace

void save_checkpoint(const std::filesystem::path& path, const ParticleStore& store,
                     const nlohmann::json& state) {
    nlohmann::json fields = nlohmann::json::array();
    for (const auto& field : store.fields()) {
        if (!field.info.checkpoint) continue;
        fields.push_back({{"name", field.info.name},
                          {"type", column_type(field.data)},
                          {"count", store.size()},
                          {"bytes", store.size() * element_bytes(field.data)}});
    }
    const nlohmann::json header = {{"version", checkpoint_version},
                                   {"count", store.size()},
                                   {"state", state},
                                   {"fields", std::move(fields)}};
    const std::string text = header.dump();

    write_file_atomically(path, [&](std::ostream& out) {
        out.write(magic.data(), magic.size());
        raw_bytes::write_value(out, checkpoint_version);
        raw_bytes::write_value(out, std::uint64_t(text.size()));
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        for (const auto& field : store.fields()) {
            if (!field.info.checkpoint) continue;
            std::visit(
                [&](const auto& column) {
                    using T = typename std::decay_t<decltype(column)>::value_type;
                    raw_bytes::write_span(out, std::span<const T>(column));
                },
                field.data);
        }
    });
}

nlohmann::json load_checkpoint(const std::filesystem::path& path, ParticleStore& store) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot be opened");
    std::error_code ec;
    const std::uint64_t file_bytes = std::filesystem::file_size(path, ec);
    if (ec) fail(path, "cannot be opened");

    // Preamble: magic, version, header length.
    std::array<char, 8> file_magic{};
    if (!raw_bytes::read_span(in, std::span<char>(file_magic)))
        fail(path, "truncated (shorter than the 8-byte magic)");
    if (file_magic != magic) fail(path, "not a bolus checkpoint (bad magic, expected BOLUSCKP)");
    std::uint32_t version = 0;
    std::uint64_t header_bytes = 0;
    if (!raw_bytes::read_value(in, version) || !raw_bytes::read_value(in, header_bytes))
        fail(path, "truncated in the preamble");
    if (version != checkpoint_version)
        fail(path, fmt::format("format version {}, this bolus reads version {}", version,
                               checkpoint_version));
    if (header_bytes > file_bytes - preamble_bytes)
        fail(path, fmt::format("truncated: the header claims {} bytes, the file has {} after "
                               "the preamble",
                               header_bytes, file_bytes - preamble_bytes));

    // JSON header.
    std::string text(header_bytes, '\0');
    if (!raw_bytes::read_span(in, std::span<char>(text))) fail(path, "truncated in the header");
    nlohmann::json header;
    std::uint64_t count = 0;
    std::vector<SavedField> saved;
    try {
        header = nlohmann::json::parse(text);
        count = header.at("count").get<std::uint64_t>();
        for (const auto& f : header.at("fields")) {
            saved.push_back({f.at("name").get<std::string>(), f.at("type").get<std::string>(),
                             f.at("count").get<std::uint64_t>(),
                             f.at("bytes").get<std::uint64_t>()});
        }
        if (!header.contains("state")) fail(path, "the header has no \"state\"");
    } catch (const nlohmann::json::exception& e) {
        fail(path, fmt::format("malformed header: {}", e.what()));
    }

    // Match the saved fields to the store's declared fields.
    const auto& fields = store.fields();
    std::uint64_t expected_bytes = preamble_bytes + header_bytes;
    for (std::size_t s = 0; s < saved.size(); ++s) {
        auto& f = saved[s];
        for (std::size_t t = 0; t < s; ++t)
            if (saved[t].name == f.name)
                fail(path, fmt::format("field '{}' is saved twice", f.name));
        const std::size_t bytes_each = element_bytes(f.type);
        if (bytes_each == 0)
            fail(path, fmt::format("field '{}' has unknown type '{}'", f.name, f.type));
        if (f.count != count)
            fail(path,
                 fmt::format("field '{}' has {} values for {} particles", f.name, f.count, count));
        if (f.bytes != count * bytes_each)
            fail(path, fmt::format("field '{}' claims {} bytes, {} {} values take {}", f.name,
                                   f.bytes, count, f.type, count * bytes_each));
        auto it = std::find_if(fields.begin(), fields.end(),
                               [&](const auto& field) { return field.info.name == f.name; });
        if (it == fields.end())
            fail(path, fmt::format("field '{}' is saved but not declared in this scene", f.name));
        if (!it->info.checkpoint)
            fail(path,
                 fmt::format("field '{}' is saved but is not a checkpointed field here", f.name));
        if (column_type(it->data) != f.type)
            fail(path, fmt::format("field '{}' is {} in the checkpoint but {} in this scene",
                                   f.name, f.type, column_type(it->data)));
        f.store_index = static_cast<std::size_t>(it - fields.begin());
        expected_bytes += f.bytes;
    }
    for (const auto& field : fields) {
        if (!field.info.checkpoint) continue;
        if (std::none_of(saved.begin(), saved.end(),
                         [&](const SavedField& f) { return f.name == field.info.name; }))
            fail(path, fmt::format("field '{}' of this scene is missing from the checkpoint",
                                   field.info.name));
    }
    if (file_bytes < expected_bytes)
        fail(path, fmt::format("truncated: {} bytes, the header describes {}", file_bytes,
                               expected_bytes));
    if (file_bytes > expected_bytes)
        fail(path,
             fmt::format("{} unexpected bytes after the last column", file_bytes - expected_bytes));
    // Everything checks out: size the store to the checkpoint (it shrinks when the run removed
    // particles) and read the columns in place.
    if (store.size() > count) {
        std::vector<std::uint32_t> first(count);
        for (std::size_t i = 0; i < count; ++i) first[i] = static_cast<std::uint32_t>(i);
        store.select(first);
    }
    if (store.size() < count) store.append(count - store.size());
    for (const auto& f : saved) {
        auto& field = store.fields()[f.store_index];
        std::visit(
            [&](auto& column) {
                if (!raw_bytes::read_span(in, std::span(column.data(), count)))
                    fail(path, fmt::format("read error in field '{}'", f.name));
            },
            field.data);
    }
    return header.at("state");
}

}  // namespace bolus
