#include "bolus/particles/particle_store.hpp"

#include <stdexcept>

#include "bolus/core/parallel.hpp"

namespace bolus {

std::size_t ParticleStore::append(std::size_t n) {
    const std::size_t first = size_;
    size_ += n;
    for (std::size_t f = 0; f < fields_.size(); ++f) {
        std::visit(
            [&](auto& column) {
                using V = std::decay_t<decltype(column)>;
                const auto& init = std::get<V>(defaults_[f]);
                column.resize(size_, init.front());
            },
            fields_[f].data);
    }
    return first;
}

void ParticleStore::permute(std::span<const std::uint32_t> order) {
    if (order.size() != size_) throw std::logic_error("ParticleStore::permute: wrong size");
    // One field at a time, so the extra memory is one column, not a copy of the store.
    for (auto& field : fields_) {
        std::visit(
            [&](auto& column) {
                std::decay_t<decltype(column)> sorted(size_);
                parallel_for(size_, [&](std::size_t i) { sorted[i] = column[order[i]]; });
                column.swap(sorted);
            },
            field.data);
    }
}

void ParticleStore::select(std::span<const std::uint32_t> order) {
    if (order.size() > size_) throw std::logic_error("ParticleStore::select: too many indices");
    for (auto& field : fields_) {
        std::visit(
            [&](auto& column) {
                std::decay_t<decltype(column)> kept(order.size());
                parallel_for(order.size(), [&](std::size_t i) { kept[i] = column[order[i]]; });
                column.swap(kept);
            },
            field.data);
    }
    size_ = order.size();
}

std::size_t ParticleStore::bytes_per_particle() const {
    std::size_t bytes = 0;
    for (const auto& f : fields_)
        std::visit(
            [&](const auto& c) { bytes += sizeof(typename std::decay_t<decltype(c)>::value_type); },
            f.data);
    return bytes;
}

std::optional<std::size_t> ParticleStore::find_index(const std::string& name) const {
    for (std::size_t i = 0; i < fields_.size(); ++i)
        if (fields_[i].info.name == name) return i;
    return std::nullopt;
}

void ParticleStore::throw_duplicate(const std::string& name) {
    throw std::logic_error("particle field declared twice: " + name);
}

}  // namespace bolus
