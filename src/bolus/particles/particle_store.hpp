// ParticleStore: the particles as a structure of arrays, with a typed field registry.
//
// Each field is declared once, with its name, unit, a sentence, and whether it is written to
// output and to checkpoints. Everything that walks "all fields" (spatial sorting, VTU output,
// checkpoints, appending particles) goes through the registry, so a new field is covered
// everywhere the moment it is declared. Access is by typed handle, never by string look-up in
// a hot loop:
//
//     auto rho = store.add<double>({"density", "kg/m^3", "mass density"}, 1000.0);
//     std::span<double> d = store[rho];
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "bolus/core/mat3.hpp"
#include "bolus/core/vec3.hpp"

namespace bolus {

struct FieldInfo {
    std::string name;
    std::string unit;         // SI unit, "1" for dimensionless
    std::string description;  // one sentence, for the output documentation
    bool output = true;       // written to VTU frames
    bool checkpoint = true;   // written to checkpoints (false only for derived fields)
};

// A typed handle to one field of a ParticleStore.
template <class T>
struct FieldId {
    std::uint32_t index = UINT32_MAX;
    bool valid() const { return index != UINT32_MAX; }
};

class ParticleStore {
  public:
    // One column's storage; the alternatives are the value types a field may have.
    using Column = std::variant<std::vector<double>, std::vector<Vec3>, std::vector<std::int32_t>,
                                std::vector<Mat3>>;

    struct Field {
        FieldInfo info;
        Column data;
    };

    // Declares a field; existing particles get `initial`. Names are unique.
    template <class T>
    FieldId<T> add(FieldInfo info, T initial = T{}) {
        if (find_index(info.name)) throw_duplicate(info.name);
        fields_.push_back({std::move(info), std::vector<T>(size_, initial)});
        defaults_.push_back(Column{std::vector<T>{initial}});
        return FieldId<T>{static_cast<std::uint32_t>(fields_.size() - 1)};
    }

    // The handle of an already declared field, if it exists with type T.
    template <class T>
    std::optional<FieldId<T>> find(const std::string& name) const {
        auto i = find_index(name);
        if (!i || !std::holds_alternative<std::vector<T>>(fields_[*i].data)) return std::nullopt;
        return FieldId<T>{static_cast<std::uint32_t>(*i)};
    }

    template <class T>
    std::span<T> operator[](FieldId<T> id) {
        return std::get<std::vector<T>>(fields_[id.index].data);
    }
    template <class T>
    std::span<const T> operator[](FieldId<T> id) const {
        return std::get<std::vector<T>>(fields_[id.index].data);
    }

    std::size_t size() const { return size_; }

    // Exchanges the values of two fields of one type, in O(1) (their storage changes hands):
    // spans taken of either before the call then see the other's values.
    template <class T>
    void swap(FieldId<T> a, FieldId<T> b) {
        std::get<std::vector<T>>(fields_[a.index].data)
            .swap(std::get<std::vector<T>>(fields_[b.index].data));
    }

    // Appends n particles, every field at its declared initial value; returns the first index.
    std::size_t append(std::size_t n);

    // Reorders every field so that particle i takes the values of old particle order[i].
    void permute(std::span<const std::uint32_t> order);
    // Keeps only the particles listed, in that order (each at most once): the store shrinks to
    // order.size() (particles removed from a run: a solid's chip that left the domain).
    void select(std::span<const std::uint32_t> order);

    const std::vector<Field>& fields() const { return fields_; }
    std::vector<Field>& fields() { return fields_; }

    // Approximate bytes held per particle by all fields (for the memory figures).
    std::size_t bytes_per_particle() const;

  private:
    std::optional<std::size_t> find_index(const std::string& name) const;
    [[noreturn]] static void throw_duplicate(const std::string& name);

    std::vector<Field> fields_;
    std::vector<Column> defaults_;  // one-element column per field: its initial value
    std::size_t size_ = 0;
};

}  // namespace bolus
