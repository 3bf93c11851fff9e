// Fragment labelling by union-find over intact bonds; see fragments.hpp.
#include "bolus/analysis/fragments.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace bolus {

namespace {

// Disjoint sets over particle indices. Every set's root is its lowest member, so the root
// doubles as the tie-break key for equal-volume fragments.
class DisjointSets {
  public:
    explicit DisjointSets(std::size_t n) : parent_(n) {
        std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
    }

    // The root of i's set, compressing the path walked.
    std::uint32_t find(std::uint32_t i) {
        std::uint32_t root = i;
        while (parent_[root] != root) root = parent_[root];
        while (parent_[i] != root) {
            const std::uint32_t next = parent_[i];
            parent_[i] = root;
            i = next;
        }
        return root;
    }

    // Merges the sets of a and b under the lower of the two roots.
    void join(std::uint32_t a, std::uint32_t b) {
        a = find(a);
        b = find(b);
        if (a < b)
            parent_[b] = a;
        else if (b < a)
            parent_[a] = b;
    }

  private:
    std::vector<std::uint32_t> parent_;
};

struct Component {
    double volume = 0;  // m^3
    std::size_t particles = 0;
    std::uint32_t lowest = 0;  // lowest particle index in the component
};

void check_sizes(const FragmentInput& in, std::size_t labels) {
    const std::size_t n = in.position.size();
    if (in.body.size() != n || in.damage.size() != n || in.volume.size() != n ||
        in.is_solid.size() != n || labels != n)
        throw std::logic_error(
            "label_fragments: fields and labels must have one entry per particle");
}

// Unions every bonded listed pair.
void join_bonds(const FragmentInput& in, const NeighbourLists& pairs, double support,
                const PeriodicBox& box, DisjointSets& sets) {
    const std::size_t n = in.position.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (!is_intact_solid(in, i)) continue;
        for (const std::uint32_t j : pairs.of(i)) {
            if (j >= n) throw std::logic_error("label_fragments: neighbour index out of range");
            if (is_bonded(in, i, j, support, box)) sets.join(static_cast<std::uint32_t>(i), j);
        }
    }
}

// Components in order of their lowest particle index; component_of[i] is i's component or -1.
std::vector<Component> gather_components(const FragmentInput& in, DisjointSets& sets,
                                         std::vector<std::int32_t>& component_of) {
    const std::size_t n = in.position.size();
    std::vector<Component> components;
    std::vector<std::int32_t> component_of_root(n, -1);
    component_of.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
        if (!is_intact_solid(in, i)) continue;
        const std::uint32_t root = sets.find(static_cast<std::uint32_t>(i));
        if (component_of_root[root] < 0) {
            component_of_root[root] = static_cast<std::int32_t>(components.size());
            components.push_back({0, 0, static_cast<std::uint32_t>(i)});
        }
        Component& c = components[component_of_root[root]];
        c.volume += in.volume[i];
        ++c.particles;
        component_of[i] = component_of_root[root];
    }
    return components;
}

}  // namespace

bool is_bonded(const FragmentInput& in, std::size_t i, std::size_t j, double support,
               const PeriodicBox& box) {
    if (!is_intact_solid(in, i) || !is_intact_solid(in, j) || in.body[i] != in.body[j])
        return false;
    const Vec3 r = box.any() ? box.separation(in.position[i], in.position[j])
                             : in.position[i] - in.position[j];
    return norm2(r) < support * support;
}

FragmentSummary label_fragments(const FragmentInput& in, const NeighbourLists& pairs,
                                double support, const PeriodicBox& box, std::size_t min_particles,
                                std::span<std::int32_t> labels) {
    check_sizes(in, labels.size());
    const std::size_t n = in.position.size();
    min_particles = std::max<std::size_t>(min_particles, 1);

    DisjointSets sets(n);
    join_bonds(in, pairs, support, box, sets);
    std::vector<std::int32_t> component_of;
    const std::vector<Component> components = gather_components(in, sets, component_of);

    FragmentSummary summary;
    for (std::size_t i = 0; i < n; ++i) {
        if (in.is_solid[i] == 0) continue;
        summary.solid_volume += in.volume[i];
        if (!is_intact_solid(in, i)) summary.dust_volume += in.volume[i];
    }

    // Counted fragments, largest first, then by lowest particle index.
    std::vector<std::size_t> order;
    for (std::size_t c = 0; c < components.size(); ++c) {
        if (components[c].particles >= min_particles)
            order.push_back(c);
        else
            summary.dust_volume += components[c].volume;
    }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        if (components[a].volume != components[b].volume)
            return components[a].volume > components[b].volume;
        return components[a].lowest < components[b].lowest;
    });

    std::vector<std::int32_t> label_of_component(components.size(), -1);
    for (std::size_t rank = 0; rank < order.size(); ++rank) {
        label_of_component[order[rank]] = static_cast<std::int32_t>(rank);
        summary.volumes.push_back(components[order[rank]].volume);
    }
    for (std::size_t i = 0; i < n; ++i)
        labels[i] = component_of[i] < 0 ? -1 : label_of_component[component_of[i]];

    summary.count = order.size();
    if (!summary.volumes.empty() && summary.solid_volume > 0)
        summary.largest_fraction = summary.volumes.front() / summary.solid_volume;
    return summary;
}

}  // namespace bolus
