#include "bolus/scene/schema.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "bolus/core/error.hpp"

namespace bolus::schema {

namespace {

std::string join_key(std::string_view path, std::string_view key) {
    return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
}

std::string join_list(const std::vector<std::string>& items, bool quoted) {
    std::string out;
    for (const auto& item : items) {
        if (!out.empty()) out += ", ";
        out += quoted ? fmt::format("\"{}\"", item) : item;
    }
    return out;
}

std::string quote(std::string_view s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (c == '\n') {
            out += "\\n";
            continue;
        }
        out += c;
    }
    return out + "\"";
}

std::string number_text(double x) {
    return fmt::format("{}", x);
}

bool has_position(const toml::source_region& r) {
    return static_cast<bool>(r.begin) ||
           (r.path && std::string_view(*r.path).starts_with("--set "));
}

std::optional<double> as_number(const toml::node& n) {
    if (const auto* f = n.as_floating_point()) return f->get();
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    return std::nullopt;
}

// What a node is, for "expected a number, got a string".
std::string describe_node(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::table:
            return "a table";
        case toml::node_type::array:
            return "an array";
        case toml::node_type::string:
            return fmt::format("the string {}", quote(*n.value<std::string>()));
        case toml::node_type::integer:
            return fmt::format("the integer {}", *n.value<std::int64_t>());
        case toml::node_type::floating_point:
            return fmt::format("the number {}", *n.value<double>());
        case toml::node_type::boolean:
            return *n.value<bool>() ? "true" : "false";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        default:
            return "nothing";
    }
}

std::string expected_text(const Param& p) {
    switch (p.type) {
        case Type::number:
            return "a number";
        case Type::integer:
            return "an integer";
        case Type::boolean:
            return "true or false";
        case Type::string:
            return "a string";
        case Type::choice:
            return fmt::format("one of {}", join_list(p.choices, true));
        case Type::vec3:
            return "an array of 3 numbers [x, y, z]";
        case Type::string_list:
            return "an array of strings";
        case Type::bool3:
            return "an array of 3 booleans [x, y, z]";
        case Type::table:
            return "a table";
        case Type::table_list:
            return "an array of tables";
    }
    return "?";
}

void insert_value(toml::table& t, const std::string& key, const Value& v) {
    std::visit(
        [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, Vec3>) {
                t.insert_or_assign(key, toml::array{x.x, x.y, x.z});
            } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
                toml::array a;
                for (const auto& s : x) a.push_back(s);
                t.insert_or_assign(key, std::move(a));
            } else if constexpr (std::is_same_v<T, std::array<bool, 3>>) {
                t.insert_or_assign(key, toml::array{x[0], x[1], x[2]});
            } else {
                t.insert_or_assign(key, x);
            }
        },
        v);
}

// Levenshtein distance, case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::string unknown_key_message(std::string_view key, const std::vector<std::string>& valid) {
    std::string msg = "unknown key";
    if (auto guess = closest_match(key, valid)) msg += fmt::format(" (did you mean `{}`?)", *guess);
    return msg + fmt::format("; valid keys: {}", join_list(valid, false));
}

// ---- validation ----------------------------------------------------------------------------

class Checker {
  public:
    explicit Checker(Diagnostics& out) : out_(out) {}

    void table(toml::table& t, const Table& spec, const std::string& path,
               const toml::source_region& fallback) {
        const toml::source_region& here = has_position(t.source()) ? t.source() : fallback;
        const Variant* variant = nullptr;
        if (spec.tagged()) {
            std::vector<std::string> names;
            for (const auto& v : spec.variants) names.push_back(v.name);
            const std::string tag_path = join_key(path, spec.tag_key);
            const toml::node* tag = t.get(spec.tag_key);
            if (!tag) {
                out_.error(here, tag_path,
                           fmt::format("missing required key (one of {})", join_list(names, true)));
                return;  // the other keys cannot be judged without the variant
            }
            if (!tag->is_string()) {
                out_.error(tag->source(), tag_path,
                           fmt::format("expected one of {}, got {}", join_list(names, true),
                                       describe_node(*tag)),
                           here);
                return;
            }
            const std::string& name = tag->as_string()->get();
            variant = spec.variant(name);
            if (!variant) {
                std::string msg = fmt::format("unknown choice {}", quote(name));
                if (auto guess = closest_match(name, names))
                    msg += fmt::format(" (did you mean \"{}\"?)", *guess);
                out_.error(tag->source(), tag_path,
                           msg + fmt::format("; valid choices: {}", join_list(names, true)), here);
                return;
            }
        }
        const std::vector<std::string> valid = spec.keys(variant);
        for (auto&& [key, value] : t) {
            if (spec.tagged() && key.str() == spec.tag_key) continue;
            if (spec.find(key.str(), variant)) continue;
            const toml::source_region& at =
                has_position(key.source()) ? key.source() : value.source();
            out_.error(at, join_key(path, key.str()), unknown_key_message(key.str(), valid), here);
        }
        auto check = [&](const Param& p) { param(t, p, path, here); };
        for (const auto& p : spec.params) check(p);
        if (variant)
            for (const auto& p : variant->params) check(p);
    }

  private:
    void param(toml::table& t, const Param& p, const std::string& path,
               const toml::source_region& here) {
        const std::string full = join_key(path, p.key);
        toml::node* n = t.get(p.key);
        if (!n) {
            switch (p.presence) {
                case Param::Presence::required:
                    out_.error(here, full,
                               fmt::format("missing required key ({})", expected_text(p)));
                    return;
                case Param::Presence::optional:
                    return;
                case Param::Presence::defaulted:
                    if (p.type == Type::table) {
                        t.insert_or_assign(p.key, toml::table{});
                        table(*t.get(p.key)->as_table(), *p.table, full, here);
                    } else if (p.default_value) {
                        insert_value(t, p.key, *p.default_value);
                    }
                    return;
            }
        }
        value(*n, p, full, here);
    }

    void wrong_type(const toml::node& n, const Param& p, const std::string& full,
                    const toml::source_region& here) {
        out_.error(n.source(), full,
                   fmt::format("expected {}, got {}", expected_text(p), describe_node(n)), here);
    }

    void range(double x, const toml::node& n, const Param& p, const std::string& full,
               const toml::source_region& here, std::string_view what = {}) {
        if (!std::isfinite(x)) {
            out_.error(n.source(), full, fmt::format("{}must be finite, got {}", what, x), here);
        } else if (!p.in_range(x)) {
            out_.error(n.source(), full,
                       fmt::format("{}must be {}, got {}", what, p.range_text(), number_text(x)),
                       here);
        }
    }

    void choice_of(const toml::node& n, const Param& p, const std::string& full,
                   const toml::source_region& here) {
        const std::string& s = n.as_string()->get();
        if (std::find(p.choices.begin(), p.choices.end(), s) != p.choices.end()) return;
        std::string msg = fmt::format("unknown choice {}", quote(s));
        if (auto guess = closest_match(s, p.choices))
            msg += fmt::format(" (did you mean \"{}\"?)", *guess);
        out_.error(n.source(), full,
                   msg + fmt::format("; valid choices: {}", join_list(p.choices, true)), here);
    }

    void value(toml::node& n, const Param& p, const std::string& full,
               const toml::source_region& here) {
        switch (p.type) {
            case Type::number:
                if (auto x = as_number(n))
                    range(*x, n, p, full, here);
                else
                    wrong_type(n, p, full, here);
                return;
            case Type::integer:
                if (const auto* i = n.as_integer())
                    range(static_cast<double>(i->get()), n, p, full, here);
                else
                    wrong_type(n, p, full, here);
                return;
            case Type::boolean:
                if (!n.is_boolean()) wrong_type(n, p, full, here);
                return;
            case Type::string:
                if (!n.is_string()) wrong_type(n, p, full, here);
                return;
            case Type::choice:
                if (!n.is_string())
                    wrong_type(n, p, full, here);
                else
                    choice_of(n, p, full, here);
                return;
            case Type::vec3:
            case Type::bool3: {
                const auto* a = n.as_array();
                if (!a || a->size() != 3) return wrong_type(n, p, full, here);
                for (std::size_t i = 0; i < 3; ++i) {
                    const toml::node& e = *a->get(i);
                    if (p.type == Type::bool3) {
                        if (!e.is_boolean()) return wrong_type(n, p, full, here);
                    } else if (auto x = as_number(e)) {
                        range(*x, e, p, full, here, fmt::format("component {} ", "xyz"[i]));
                    } else {
                        return wrong_type(n, p, full, here);
                    }
                }
                return;
            }
            case Type::string_list: {
                const auto* a = n.as_array();
                if (!a) return wrong_type(n, p, full, here);
                for (auto&& e : *a) {
                    if (!e.is_string()) return wrong_type(n, p, full, here);
                    if (!p.choices.empty()) choice_of(e, p, full, here);
                }
                return;
            }
            case Type::table:
                if (auto* t = n.as_table())
                    table(*t, *p.table, full, here);
                else
                    wrong_type(n, p, full, here);
                return;
            case Type::table_list: {
                auto* a = n.as_array();
                if (!a) return wrong_type(n, p, full, here);
                for (std::size_t i = 0; i < a->size(); ++i) {
                    const std::string item = fmt::format("{}[{}]", full, i);
                    if (auto* t = a->get(i)->as_table()) {
                        table(*t, *p.table, item, here);
                    } else {
                        out_.error(
                            a->get(i)->source(), item,
                            fmt::format("expected a table, got {}", describe_node(*a->get(i))),
                            here);
                    }
                }
                return;
            }
        }
    }

    Diagnostics& out_;
};

// ---- overrides -----------------------------------------------------------------------------

struct Segment {
    std::string key;
    std::optional<std::size_t> index;
};

// Parses `a.b[2].c` into segments; nullopt when malformed.
std::optional<std::vector<Segment>> parse_path(std::string_view path) {
    std::vector<Segment> out;
    std::size_t i = 0;
    while (true) {
        Segment s;
        while (i < path.size() && (std::isalnum(static_cast<unsigned char>(path[i])) ||
                                   path[i] == '_' || path[i] == '-'))
            s.key += path[i++];
        if (s.key.empty()) return std::nullopt;
        if (i < path.size() && path[i] == '[') {
            std::size_t close = path.find(']', i);
            if (close == std::string_view::npos || close == i + 1) return std::nullopt;
            std::size_t idx = 0;
            for (std::size_t k = i + 1; k < close; ++k) {
                if (!std::isdigit(static_cast<unsigned char>(path[k]))) return std::nullopt;
                idx = idx * 10 + static_cast<std::size_t>(path[k] - '0');
            }
            s.index = idx;
            i = close + 1;
        }
        out.push_back(std::move(s));
        if (i == path.size()) return out;
        if (path[i] != '.') return std::nullopt;
        ++i;
    }
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

// The override's value as a TOML node whose source names the override.
toml::table parse_override_value(std::string_view text, const std::string& label) {
    try {
        return toml::parse(fmt::format("v = {}", text), label);
    } catch (const toml::parse_error&) {
        return toml::parse(fmt::format("v = {}", quote(text)), label);  // a bare string
    }
}

// ---- reference document --------------------------------------------------------------------

std::string cell(std::string_view s) {
    std::string out;
    for (char c : s) {
        if (c == '|') out += '\\';
        out += c;
    }
    return out;
}

std::string default_text(const Param& p) {
    switch (p.presence) {
        case Param::Presence::required:
            return "required";
        case Param::Presence::optional:
            return "optional";
        case Param::Presence::defaulted:
            if (p.type == Type::table) return "all defaults";
            if (p.type == Type::table_list) return "none";
            return p.default_value ? fmt::format("`{}`", toml_text(*p.default_value)) : "";
    }
    return "";
}

std::string limits_text(const Param& p) {
    if (!p.choices.empty()) {
        std::string out;
        for (const auto& c : p.choices)
            out += (out.empty() ? "" : ", ") + fmt::format("`\"{}\"`", c);
        return out;
    }
    return p.range_text();
}

class Documenter {
  public:
    std::string run(const Table& root, std::string_view title, std::string_view intro) {
        out_ += fmt::format("# {}\n\n{}\n", title, intro);
        if (!root.params.empty()) rows(root.params, "");
        sections(root, "", 2);
        return out_;
    }

  private:
    void rows(const std::vector<Param>& params, std::string_view tag_row) {
        out_ += "\n| Key | Type | Default | Unit | Range / choices | Description |\n";
        out_ += "|---|---|---|---|---|---|\n";
        if (!tag_row.empty()) out_ += tag_row;
        for (const auto& p : params) {
            out_ +=
                fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", p.key, type_name(p.type),
                            cell(default_text(p)), cell(p.unit), cell(limits_text(p)), cell(p.doc));
        }
    }

    void sections(const Table& t, const std::string& path, int level) {
        auto sub = [&](const std::vector<Param>& params) {
            for (const auto& p : params)
                if (p.table) section(p, join_key(path, p.key), level);
        };
        sub(t.params);
        for (const auto& v : t.variants) sub(v.params);
    }

    void section(const Param& p, const std::string& path, int level) {
        const std::string heading =
            level == 2 ? (p.type == Type::table_list ? fmt::format("`[[{}]]`", path)
                                                     : fmt::format("`[{}]`", path))
                       : fmt::format("`{}`", path);
        out_ +=
            fmt::format("\n{} {}\n\n", std::string(static_cast<std::size_t>(level), '#'), heading);
        std::string doc = p.doc;
        if (p.type == Type::table_list) doc += " Zero or more, each written as its own table.";
        out_ += doc + "\n";
        const Table& t = *p.table;
        if (auto seen = documented_.find(&t); seen != documented_.end()) {
            out_ += fmt::format("\nSame keys as `{}`.\n", seen->second);
            return;
        }
        documented_.emplace(&t, path);
        if (!t.doc.empty()) out_ += "\n" + t.doc + "\n";
        if (t.tagged()) {
            std::vector<std::string> names;
            for (const auto& v : t.variants) names.push_back(v.name);
            std::string choices;
            for (const auto& n : names)
                choices += (choices.empty() ? "" : ", ") + fmt::format("`\"{}\"`", n);
            const std::string tag_row = fmt::format("| `{}` | choice | required |  | {} | {} |\n",
                                                    t.tag_key, choices, cell(t.tag_doc));
            rows(t.params, tag_row);
            for (const auto& v : t.variants) {
                out_ += fmt::format("\n**`{} = \"{}\"`**: {}\n", t.tag_key, v.name, v.doc);
                if (!v.params.empty()) rows(v.params, "");
            }
        } else {
            rows(t.params, "");
        }
        sections(t, path, level + 1);
    }

    std::string out_;
    std::map<const Table*, std::string> documented_;
};

}  // namespace

// ---- declarations --------------------------------------------------------------------------

const char* type_name(Type type) {
    switch (type) {
        case Type::number:
            return "number";
        case Type::integer:
            return "integer";
        case Type::boolean:
            return "boolean";
        case Type::string:
            return "string";
        case Type::choice:
            return "choice";
        case Type::vec3:
            return "[x, y, z] numbers";
        case Type::string_list:
            return "array of strings";
        case Type::bool3:
            return "[x, y, z] booleans";
        case Type::table:
            return "table";
        case Type::table_list:
            return "array of tables";
    }
    return "?";
}

std::string toml_text(const Value& value) {
    return std::visit(
        [](const auto& x) -> std::string {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, double>)
                return number_text(x);
            else if constexpr (std::is_same_v<T, std::int64_t>)
                return fmt::format("{}", x);
            else if constexpr (std::is_same_v<T, bool>)
                return x ? "true" : "false";
            else if constexpr (std::is_same_v<T, std::string>)
                return quote(x);
            else if constexpr (std::is_same_v<T, Vec3>)
                return fmt::format("[{}, {}, {}]", number_text(x.x), number_text(x.y),
                                   number_text(x.z));
            else if constexpr (std::is_same_v<T, std::array<bool, 3>>)
                return fmt::format("[{}, {}, {}]", x[0], x[1], x[2]);
            else {
                std::string out = "[";
                for (const auto& s : x) out += (out.size() > 1 ? ", " : "") + quote(s);
                return out + "]";
            }
        },
        value);
}

namespace {

Param make(std::string key, Type type) {
    Param p;
    p.key = std::move(key);
    p.type = type;
    return p;
}

[[noreturn]] void bad_declaration(const Param& p, std::string_view why) {
    throw std::logic_error(fmt::format("scene schema: parameter `{}`: {}", p.key, why));
}

bool value_fits(Type type, const Value& v) {
    switch (type) {
        case Type::number:
            return std::holds_alternative<double>(v);
        case Type::integer:
            return std::holds_alternative<std::int64_t>(v);
        case Type::boolean:
            return std::holds_alternative<bool>(v);
        case Type::string:
        case Type::choice:
            return std::holds_alternative<std::string>(v);
        case Type::vec3:
            return std::holds_alternative<Vec3>(v);
        case Type::string_list:
            return std::holds_alternative<std::vector<std::string>>(v);
        case Type::bool3:
            return std::holds_alternative<std::array<bool, 3>>(v);
        default:
            return false;
    }
}

void check_default(const Param& p) {
    if (!p.default_value) return;
    const Value& v = *p.default_value;
    auto check_number = [&](double x) {
        if (!p.in_range(x)) bad_declaration(p, "the default is outside the declared range");
    };
    if (const auto* x = std::get_if<double>(&v)) check_number(*x);
    if (const auto* x = std::get_if<std::int64_t>(&v)) check_number(static_cast<double>(*x));
    if (const auto* x = std::get_if<Vec3>(&v))
        for (int i = 0; i < 3; ++i) check_number((*x)[i]);
    auto check_choice = [&](const std::string& s) {
        if (!p.choices.empty() &&
            std::find(p.choices.begin(), p.choices.end(), s) == p.choices.end())
            bad_declaration(p, "the default is not one of the choices");
    };
    if (const auto* s = std::get_if<std::string>(&v); s && p.type == Type::choice) check_choice(*s);
    if (const auto* l = std::get_if<std::vector<std::string>>(&v))
        for (const auto& s : *l) check_choice(s);
}

}  // namespace

Param&& Param::with_default(Value value) && {
    if (type == Type::number && std::holds_alternative<std::int64_t>(value))
        value = static_cast<double>(std::get<std::int64_t>(value));
    if (!value_fits(type, value)) bad_declaration(*this, "the default does not match the type");
    default_value = std::move(value);
    presence = Presence::defaulted;
    check_default(*this);
    return std::move(*this);
}

Param&& Param::optional() && {
    presence = Presence::optional;
    return std::move(*this);
}

Param&& Param::defaulted() && {
    if (type != Type::table) bad_declaration(*this, "only tables are defaulted without a value");
    presence = Presence::defaulted;
    return std::move(*this);
}

Param&& Param::with_unit(std::string u) && {
    unit = std::move(u);
    return std::move(*this);
}

Param&& Param::at_least(double min) && {
    lower = Bound{min, true};
    check_default(*this);
    return std::move(*this);
}

Param&& Param::above(double min) && {
    lower = Bound{min, false};
    check_default(*this);
    return std::move(*this);
}

Param&& Param::at_most(double max) && {
    upper = Bound{max, true};
    check_default(*this);
    return std::move(*this);
}

Param&& Param::below(double max) && {
    upper = Bound{max, false};
    check_default(*this);
    return std::move(*this);
}

Param&& Param::describe(std::string sentence) && {
    doc = std::move(sentence);
    return std::move(*this);
}

std::string Param::range_text() const {
    if (lower && upper) {
        return fmt::format("{}{}, {}{}", lower->inclusive ? "[" : "(", number_text(lower->value),
                           number_text(upper->value), upper->inclusive ? "]" : ")");
    }
    if (lower)
        return fmt::format("{} {}", lower->inclusive ? ">=" : ">", number_text(lower->value));
    if (upper)
        return fmt::format("{} {}", upper->inclusive ? "<=" : "<", number_text(upper->value));
    return "";
}

bool Param::in_range(double x) const {
    if (lower && (lower->inclusive ? x < lower->value : x <= lower->value)) return false;
    if (upper && (upper->inclusive ? x > upper->value : x >= upper->value)) return false;
    return true;
}

Param number(std::string key) {
    return make(std::move(key), Type::number);
}
Param integer(std::string key) {
    return make(std::move(key), Type::integer);
}
Param boolean(std::string key) {
    return make(std::move(key), Type::boolean);
}
Param string(std::string key) {
    return make(std::move(key), Type::string);
}
Param vec3(std::string key) {
    return make(std::move(key), Type::vec3);
}
Param bool3(std::string key) {
    return make(std::move(key), Type::bool3);
}

Param choice(std::string key, std::vector<std::string> choices) {
    Param p = make(std::move(key), Type::choice);
    p.choices = std::move(choices);
    return p;
}

Param string_list(std::string key, std::vector<std::string> choices) {
    Param p = make(std::move(key), Type::string_list);
    p.choices = std::move(choices);
    return p;
}

Param table(std::string key, Table t) {
    Param p = make(std::move(key), Type::table);
    p.table = std::make_shared<const Table>(std::move(t));
    return p;
}

Param table(std::string key, std::shared_ptr<const Table> t) {
    Param p = make(std::move(key), Type::table);
    p.table = std::move(t);
    return p;
}

Param table_list(std::string key, Table t) {
    Param p = make(std::move(key), Type::table_list);
    p.table = std::make_shared<const Table>(std::move(t));
    p.presence = Param::Presence::defaulted;
    return p;
}

const Variant* Table::variant(std::string_view name) const {
    for (const auto& v : variants)
        if (v.name == name) return &v;
    return nullptr;
}

const Param* Table::find(std::string_view key, const Variant* only) const {
    for (const auto& p : params)
        if (p.key == key) return &p;
    for (const auto& v : variants) {
        if (only && &v != only) continue;
        for (const auto& p : v.params)
            if (p.key == key) return &p;
    }
    return nullptr;
}

std::vector<std::string> Table::keys(const Variant* only) const {
    std::vector<std::string> out;
    if (tagged()) out.push_back(tag_key);
    for (const auto& p : params) out.push_back(p.key);
    for (const auto& v : variants) {
        if (only && &v != only) continue;
        for (const auto& p : v.params)
            if (std::find(out.begin(), out.end(), p.key) == out.end()) out.push_back(p.key);
    }
    return out;
}

// ---- diagnostics ---------------------------------------------------------------------------

std::string location(const toml::source_region& r) {
    const std::string file = r.path ? *r.path : std::string();
    if (file.starts_with("--set ")) return file;
    if (!r.begin) return file;
    return fmt::format("{}:{}:{}", file, r.begin.line, r.begin.column);
}

void Diagnostics::error(const toml::source_region& where, std::string_view path,
                        std::string_view message, const toml::source_region& fallback) {
    const toml::source_region& at = has_position(where) ? where : fallback;
    Entry e;
    const std::string loc = location(at);
    e.text = loc.empty() ? std::string() : loc + ": ";
    if (!path.empty()) e.text += fmt::format("{}: ", path);
    e.text += message;
    e.file = at.path ? *at.path : std::string();
    e.line = at.begin.line;
    e.column = at.begin.column;
    errors_.push_back(std::move(e));
}

std::string Diagnostics::text() const {
    std::vector<const Entry*> sorted;
    for (const auto& e : errors_) sorted.push_back(&e);
    std::stable_sort(sorted.begin(), sorted.end(), [](const Entry* a, const Entry* b) {
        return std::tie(a->file, a->line, a->column) < std::tie(b->file, b->line, b->column);
    });
    std::string out;
    for (const auto* e : sorted) out += (out.empty() ? "" : "\n") + e->text;
    return out;
}

void Diagnostics::throw_if_any() const {
    if (!errors_.empty()) throw InputError(text());
}

void validate(toml::table& root, const Table& spec, Diagnostics& out,
              const toml::source_region& root_where) {
    Checker(out).table(root, spec, "", root_where);
}

std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates) {
    std::optional<std::string> best;
    std::size_t best_distance = std::max<std::size_t>(1, word.size() / 3) + 1;
    for (const auto& c : candidates) {
        const std::size_t d = edit_distance(word, c);
        if (d < best_distance) {
            best_distance = d;
            best = c;
        }
    }
    return best;
}

// ---- overrides -----------------------------------------------------------------------------

void apply_override(toml::table& root, const Table& spec, std::string_view assignment) {
    auto fail = [&](std::string_view why) -> void {
        throw InputError(fmt::format("--set {}: {}", assignment, why));
    };
    const std::size_t eq = assignment.find('=');
    if (eq == std::string_view::npos) fail("expected key=value");
    const std::string_view key_path = trim(assignment.substr(0, eq));
    const std::string_view value_text = trim(assignment.substr(eq + 1));
    const auto segments = parse_path(key_path);
    if (!segments)
        fail(fmt::format("`{}` is not a key path (such as fluid[0].viscosity)", key_path));

    toml::table parsed = parse_override_value(value_text, fmt::format("--set {}", assignment));
    toml::node& value = *parsed.get("v");

    toml::table* here = &root;
    const Table* spec_here = &spec;
    std::string path;
    for (std::size_t i = 0; i < segments->size(); ++i) {
        const Segment& s = (*segments)[i];
        const bool last = i + 1 == segments->size();
        const std::string full = join_key(path, s.key);
        const Param* p = spec_here->find(s.key, nullptr);
        const bool is_tag = spec_here->tagged() && s.key == spec_here->tag_key;
        if (!p && !is_tag)
            fail(fmt::format("`{}`: {}", full,
                             unknown_key_message(s.key, spec_here->keys(nullptr))));
        if (s.index && (!p || p->type != Type::table_list))
            fail(fmt::format("`{}` is not an array of tables and takes no [index]", full));
        if (last) {
            if (s.index) {
                auto* a = here->get(s.key) ? here->get(s.key)->as_array() : nullptr;
                if (!a || *s.index >= a->size())
                    fail(fmt::format("there is no `{}[{}]` in the scene", full, *s.index));
                value.visit([&](auto& v) {
                    a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(*s.index), std::move(v));
                });
            } else {
                value.visit([&](auto& v) { here->insert_or_assign(s.key, std::move(v)); });
            }
            return;
        }
        if (is_tag || (p->type != Type::table && p->type != Type::table_list))
            fail(fmt::format("`{}` is {}, not a table", full,
                             is_tag ? "a string" : expected_text(*p)));
        toml::node* n = here->get(s.key);
        if (p->type == Type::table) {
            if (!n) n = here->insert_or_assign(s.key, toml::table{}).first->second.as_table();
            if (!n->is_table()) fail(fmt::format("`{}` is not a table in the scene", full));
            here = n->as_table();
            path = full;
        } else {
            if (!s.index)
                fail(
                    fmt::format("`{}` is an array of tables: name one, as in `{}[0]`", full, full));
            auto* a = n ? n->as_array() : nullptr;
            if (!a || *s.index >= a->size() || !a->get(*s.index)->is_table())
                fail(fmt::format("there is no `{}[{}]` in the scene ({} given)", full, *s.index,
                                 a ? a->size() : 0));
            here = a->get(*s.index)->as_table();
            path = fmt::format("{}[{}]", full, *s.index);
        }
        spec_here = p->table.get();
    }
}

// ---- reader --------------------------------------------------------------------------------

Reader::Reader(const toml::table& table, const Table& spec, std::string path,
               toml::source_region fallback)
    : table_(&table), spec_(&spec), path_(std::move(path)) {
    where_ = has_position(table.source()) ? table.source() : std::move(fallback);
    if (spec.tagged()) {
        const auto tag = table[spec.tag_key].value<std::string>();
        variant_ = tag ? spec.variant(*tag) : nullptr;
        if (!variant_)
            throw std::logic_error(fmt::format("scene schema: `{}` read before validation", path_));
        tag_ = *tag;
    }
}

const Param& Reader::declared(std::string_view key, Type type) const {
    const Param* p = spec_->find(key, variant_);
    const bool string_like = type == Type::string && p && p->type == Type::choice;
    if (!p || (p->type != type && !string_like))
        throw std::logic_error(fmt::format("scene schema: `{}` is not declared as a {}",
                                           join_key(path_, key), type_name(type)));
    return *p;
}

const toml::node& Reader::node(std::string_view key, Type type) const {
    declared(key, type);
    const toml::node* n = table_->get(key);
    if (!n)
        throw std::logic_error(
            fmt::format("scene schema: `{}` absent after validation", join_key(path_, key)));
    return *n;
}

bool Reader::has(std::string_view key) const {
    return table_->get(key) != nullptr;
}

std::string Reader::path(std::string_view key) const {
    return join_key(path_, key);
}

const toml::source_region& Reader::where(std::string_view key) const {
    const toml::node* n = table_->get(key);
    return n && has_position(n->source()) ? n->source() : where_;
}

double Reader::number(std::string_view key) const {
    return *as_number(node(key, Type::number));
}

std::optional<double> Reader::optional_number(std::string_view key) const {
    declared(key, Type::number);
    const toml::node* n = table_->get(key);
    return n ? as_number(*n) : std::nullopt;
}

std::int64_t Reader::integer(std::string_view key) const {
    return node(key, Type::integer).as_integer()->get();
}

bool Reader::boolean(std::string_view key) const {
    return node(key, Type::boolean).as_boolean()->get();
}

std::string Reader::string(std::string_view key) const {
    return node(key, Type::string).as_string()->get();
}

Vec3 Reader::vec3(std::string_view key) const {
    const auto& a = *node(key, Type::vec3).as_array();
    return {*as_number(*a.get(0)), *as_number(*a.get(1)), *as_number(*a.get(2))};
}

std::vector<std::string> Reader::string_list(std::string_view key) const {
    std::vector<std::string> out;
    for (auto&& e : *node(key, Type::string_list).as_array()) out.push_back(e.as_string()->get());
    return out;
}

std::array<bool, 3> Reader::bool3(std::string_view key) const {
    const auto& a = *node(key, Type::bool3).as_array();
    return {a.get(0)->as_boolean()->get(), a.get(1)->as_boolean()->get(),
            a.get(2)->as_boolean()->get()};
}

std::optional<Reader> Reader::table(std::string_view key) const {
    const Param& p = declared(key, Type::table);
    const toml::node* n = table_->get(key);
    if (!n) {
        if (p.presence == Param::Presence::optional) return std::nullopt;
        throw std::logic_error(
            fmt::format("scene schema: `{}` absent after validation", path(key)));
    }
    return Reader(*n->as_table(), *p.table, path(key), where_);
}

std::vector<Reader> Reader::table_list(std::string_view key) const {
    const Param& p = declared(key, Type::table_list);
    std::vector<Reader> out;
    const toml::node* n = table_->get(key);
    if (!n) return out;
    const auto& a = *n->as_array();
    for (std::size_t i = 0; i < a.size(); ++i)
        out.emplace_back(*a.get(i)->as_table(), *p.table, fmt::format("{}[{}]", path(key), i),
                         where_);
    return out;
}

std::string reference_markdown(const Table& spec, std::string_view title, std::string_view intro) {
    return Documenter().run(spec, title, intro);
}

}  // namespace bolus::schema
