#include "bolus/physics/solid/flaws.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace bolus {

void FlawTable::add_group(std::span<const std::uint32_t> ids, double volume, double flaw_density,
                          double weibull_modulus, std::uint64_t seed) {
    const std::size_t count = ids.size();
    if (count == 0) return;
    if (pending_.size() <= ids.back()) pending_.resize(static_cast<std::size_t>(ids.back()) + 1);
    const double kv = flaw_density * volume, inv_m = 1.0 / weibull_modulus;
    const auto flaws = static_cast<std::uint64_t>(
        std::max(1.0, std::round(count * std::log(static_cast<double>(count)))));
    auto threshold = [&](std::uint64_t j) { return std::pow(static_cast<double>(j) / kv, inv_m); };
    std::mt19937_64 rng(seed);
    std::uint64_t j = 1;
    for (; j <= flaws; ++j) {
        const auto pick =
            static_cast<std::size_t>((static_cast<unsigned __int128>(rng()) * count) >> 64);
        pending_[ids[pick]].push_back(threshold(j));
    }
    for (const std::uint32_t id : ids)
        if (pending_[id].empty()) pending_[id].push_back(threshold(j++));
}

void FlawTable::finish(std::size_t particle_count) {
    pending_.resize(std::max(pending_.size(), particle_count));
    offset_.assign(1, 0);
    threshold_.clear();
    for (auto& p : pending_) {
        std::sort(p.begin(), p.end());
        threshold_.insert(threshold_.end(), p.begin(), p.end());
        offset_.push_back(threshold_.size());
    }
    pending_.clear();
    pending_.shrink_to_fit();
}

}  // namespace bolus
