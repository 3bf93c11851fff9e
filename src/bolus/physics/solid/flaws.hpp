// Benz & Asphaug's explicit flaws (Benz & Asphaug 1995, Comput. Phys. Commun. 87, sec. 3.3):
// a body of volume V and N particles gets about N ln N flaws, the j-th (j = 1, 2, ...) with the
// activation strain eps_j = (j / (k V))^{1/m} of a Weibull distribution with flaw density k
// (m^-3) and modulus m, each given to a particle drawn at random. A particle left without
// one gets the next threshold of the sequence. Seeded and reproducible on any platform
// (std::mt19937_64, whose sequence the standard fixes, and a multiply-shift draw).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace bolus {

// The flaws of every particle, by particle id, sorted ascending per particle.
class FlawTable {
  public:
    // Draws the flaws of one group of particles (a brittle material within a body, of total
    // volume `volume`): `ids` are the group's particle ids, in increasing order. A group's
    // flaws depend only on its ids, volume, k, m and seed.
    void add_group(std::span<const std::uint32_t> ids, double volume, double flaw_density,
                   double weibull_modulus, std::uint64_t seed);
    // Packs the table for look-up; call once after the last add_group.
    void finish(std::size_t particle_count);

    // The thresholds of particle `id` (empty for particles of no brittle material).
    std::span<const double> of(std::uint32_t id) const {
        if (static_cast<std::size_t>(id) + 1 >= offset_.size()) return {};
        return {threshold_.data() + offset_[id], threshold_.data() + offset_[id + 1]};
    }
    // How many of particle id's flaws are active at strain eps (threshold <= eps).
    int active(std::uint32_t id, double strain) const {
        int n = 0;
        for (double t : of(id)) {
            if (t > strain) break;
            ++n;
        }
        return n;
    }
    int total(std::uint32_t id) const { return static_cast<int>(of(id).size()); }
    std::size_t size() const { return threshold_.size(); }

  private:
    std::vector<std::vector<double>> pending_;  // by id, until finish()
    std::vector<std::uint64_t> offset_;         // offset_[id] .. offset_[id + 1]
    std::vector<double> threshold_;
};

}  // namespace bolus
