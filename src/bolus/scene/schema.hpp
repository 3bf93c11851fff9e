// A small declaration mechanism for the parameters of a TOML input file (STYLE.md lesson 7).
// Each parameter is declared once, with its key, type, default (or "required"), unit, range or
// choices and one sentence; validation, default filling, --set overrides, typed reading and the
// reference document all derive from that one declaration.
//
//   Table sim;
//   sim.params.push_back(number("end_time").with_default(1.0).with_unit("s").above(0)
//                            .describe("Simulated time at which the run stops."));
//
// A Table is a TOML table (`[simulation]`, an inline `{...}` table or one element of `[[fluid]]`).
// A tagged Table has a discriminator key (`shape = "box"`) whose value chooses a Variant; the
// valid keys are then the table's own params plus that variant's.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <toml++/toml.h>

#include "bolus/core/vec3.hpp"

namespace bolus::schema {

enum class Type {
    number,   // a finite real (a TOML integer is accepted)
    integer,  // a TOML integer
    boolean,
    string,
    choice,       // a string out of a fixed list
    vec3,         // [x, y, z] of numbers
    string_list,  // [ "a", "b" ], optionally each out of a fixed list
    bool3,        // [x, y, z] of booleans
    table,        // a sub-table, described by `Param::table`
    table_list,   // an array of tables (`[[fluid]]`), each described by `Param::table`
};

const char* type_name(Type type);

// A default value, of the C++ type that goes with the parameter's Type.
using Value = std::variant<double, std::int64_t, bool, std::string, Vec3, std::vector<std::string>,
                           std::array<bool, 3>>;

// Renders a value as it would be written in TOML (`1e-12`, `[0, 0, -9.81]`, `"cubic-spline"`).
std::string toml_text(const Value& value);

struct Bound {
    double value = 0;
    bool inclusive = true;
};

struct Table;

struct Param {
    // Absent from the file: an error (required), filled with `default_value` or, for tables,
    // with a table of defaults (defaulted), or simply left absent (optional).
    enum class Presence { required, defaulted, optional };

    std::string key;
    Type type = Type::number;
    Presence presence = Presence::required;
    std::optional<Value> default_value;
    std::string unit;                    // "m", "Pa s", "deg", "1" (dimensionless) or empty
    std::optional<Bound> lower, upper;   // numbers, integers, and each component of a vec3
    std::vector<std::string> choices;    // choice, and (when not empty) each string of a list
    std::string doc;                     // one sentence
    std::shared_ptr<const Table> table;  // table and table_list

    // Fluent modifiers; each checks that the declaration is consistent (std::logic_error).
    Param&& with_default(Value value) &&;
    Param&& optional() &&;   // may be absent, with no default
    Param&& defaulted() &&;  // tables: absent means every key at its default
    Param&& with_unit(std::string unit) &&;
    Param&& at_least(double min) &&;
    Param&& above(double min) &&;
    Param&& at_most(double max) &&;
    Param&& below(double max) &&;
    Param&& describe(std::string sentence) &&;

    // Range and choices as text for messages and the reference: "> 0", "[1, 2.5]", "(0, 1]".
    std::string range_text() const;
    // Whether `x` is inside the declared bounds.
    bool in_range(double x) const;
};

// Declarations of each Type; required until `with_default`, `optional` or `defaulted`.
Param number(std::string key);
Param integer(std::string key);
Param boolean(std::string key);
Param string(std::string key);
Param choice(std::string key, std::vector<std::string> choices);
Param vec3(std::string key);
Param string_list(std::string key, std::vector<std::string> choices = {});
Param bool3(std::string key);
Param table(std::string key, Table table);
Param table(std::string key, std::shared_ptr<const Table> table);  // one Table in several places
Param table_list(std::string key, Table table);                    // absent means an empty list

struct Variant {
    std::string name;  // the discriminator's value
    std::string doc;
    std::vector<Param> params;
};

struct Table {
    std::string doc;
    std::vector<Param> params;
    // Tagged tables: the discriminator key (required, a choice among the variants' names).
    std::string tag_key;
    std::string tag_doc;
    std::vector<Variant> variants;

    bool tagged() const { return !tag_key.empty(); }
    const Variant* variant(std::string_view name) const;
    // The param `key` among the table's own and `variant`'s (all variants' when null).
    const Param* find(std::string_view key, const Variant* variant) const;
    // Every valid key, in declaration order, for messages.
    std::vector<std::string> keys(const Variant* variant) const;
};

// "file:line:column" of a source region; "--set key=value" for an override's value; the
// source's file name alone when no line is known; "" when nothing is known.
std::string location(const toml::source_region& where);

// Errors gathered during one pass over a file, reported together (sorted by position).
class Diagnostics {
  public:
    // `where` falls back to `fallback` when it holds no position.
    void error(const toml::source_region& where, std::string_view path, std::string_view message,
               const toml::source_region& fallback = {});
    bool empty() const { return errors_.empty(); }
    std::size_t size() const { return errors_.size(); }
    std::string text() const;   // one error a line, in file order
    void throw_if_any() const;  // InputError(text()) when there is any error

  private:
    struct Entry {
        std::string text;
        std::string file;
        std::uint32_t line = 0, column = 0;
    };
    std::vector<Entry> errors_;
};

// Checks `root` against `spec` strictly (unknown keys with a suggestion, types, required keys,
// ranges, choices) and fills every absent defaulted key with its default. Errors go to `out`;
// `root_where` locates the file itself (for keys missing at the top level).
void validate(toml::table& root, const Table& spec, Diagnostics& out,
              const toml::source_region& root_where);

// Applies one `--set key=value` override (key a dotted path such as `wall[1].motion.angle.period`,
// value parsed as TOML, else taken as a bare string) to `root`, before validation.
// A key that `spec` does not declare, or a path that does not exist, is an InputError.
void apply_override(toml::table& root, const Table& spec, std::string_view assignment);

// The closest of `candidates` to `word` when it is plausibly a typo of it.
std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates);

// Typed reading of a table that `validate` accepted. Every read names a key that must be declared
// with that type (std::logic_error otherwise), so a reader cannot drift from the declarations.
class Reader {
  public:
    Reader(const toml::table& table, const Table& spec, std::string path,
           toml::source_region fallback);

    double number(std::string_view key) const;
    std::optional<double> optional_number(std::string_view key) const;
    std::int64_t integer(std::string_view key) const;
    bool boolean(std::string_view key) const;
    std::string string(std::string_view key) const;  // string and choice
    Vec3 vec3(std::string_view key) const;
    std::vector<std::string> string_list(std::string_view key) const;
    std::array<bool, 3> bool3(std::string_view key) const;
    std::optional<Reader> table(std::string_view key) const;  // absent when optional
    std::vector<Reader> table_list(std::string_view key) const;
    const std::string& tag() const { return tag_; }  // tagged tables: the variant's name

    bool has(std::string_view key) const;
    std::string path(std::string_view key) const;  // full dotted key, e.g. `fluid[0].name`
    const toml::source_region& where(std::string_view key) const;  // the value, else the table
    const toml::source_region& where() const { return where_; }
    const std::string& path() const { return path_; }

  private:
    const Param& declared(std::string_view key, Type type) const;
    const toml::node& node(std::string_view key, Type type) const;

    const toml::table* table_;
    const Table* spec_;
    const Variant* variant_ = nullptr;
    std::string tag_;
    std::string path_;
    toml::source_region where_;
};

// The reference document of `spec` in Markdown: a section for each table with a row for each key
// (type, default, unit, range or choices, sentence). `root_name` heads the top-level section.
std::string reference_markdown(const Table& spec, std::string_view title, std::string_view intro);

}  // namespace bolus::schema
