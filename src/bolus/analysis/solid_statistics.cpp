// Volume-weighted solid statistics over a group; see solid_statistics.hpp.
#include "bolus/analysis/solid_statistics.hpp"

#include <algorithm>
#include <stdexcept>

namespace bolus {

namespace {

void check_sizes(const StatInput& in) {
    const std::size_t n = in.position.size();
    if (in.body.size() != n || in.is_solid.size() != n || in.volume.size() != n ||
        in.von_mises.size() != n || in.plastic_strain.size() != n || in.damage.size() != n)
        throw std::logic_error("solid_statistics: fields must have one entry per particle");
}

bool inside_box(const Vec3& x, const Vec3& lo, const Vec3& hi) {
    for (int a = 0; a < 3; ++a)
        if (x[a] < lo[a] || x[a] > hi[a]) return false;
    return true;
}

// Running sums of one quantity: volume-weighted, plain, and the maximum.
struct Accumulator {
    double weighted = 0, plain = 0, max = 0;

    void add(double volume, double q, bool first) {
        weighted += volume * q;
        plain += q;
        max = first ? q : std::max(max, q);
    }
    double mean(double total_volume, std::size_t count) const {
        return total_volume > 0 ? weighted / total_volume : plain / static_cast<double>(count);
    }
};

}  // namespace

bool in_group(const StatInput& in, const StatGroup& group, std::size_t i) {
    if (in.is_solid[i] == 0) return false;
    if (group.body >= 0 && in.body[i] != group.body) return false;
    return !group.has_box || inside_box(in.position[i], group.box_min, group.box_max);
}

SolidStats solid_statistics(const StatInput& in, const StatGroup& group) {
    check_sizes(in);
    SolidStats stats;
    double total_volume = 0;
    Accumulator von_mises, plastic_strain, damage;
    for (std::size_t i = 0; i < in.position.size(); ++i) {
        if (!in_group(in, group, i)) continue;
        const bool first = stats.particles == 0;
        const double v = in.volume[i];
        total_volume += v;
        von_mises.add(v, in.von_mises[i], first);
        plastic_strain.add(v, in.plastic_strain[i], first);
        damage.add(v, in.damage[i], first);
        ++stats.particles;
    }
    if (stats.particles == 0) return stats;
    stats.von_mises_mean = von_mises.mean(total_volume, stats.particles);
    stats.von_mises_max = von_mises.max;
    stats.plastic_strain_mean = plastic_strain.mean(total_volume, stats.particles);
    stats.plastic_strain_max = plastic_strain.max;
    stats.damage_mean = damage.mean(total_volume, stats.particles);
    stats.damage_max = damage.max;
    return stats;
}

}  // namespace bolus
