#include "bolus/geometry/lattice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bolus/core/error.hpp"

namespace bolus {

LatticeRange lattice_range(double lo, double hi, double dx) {
    const auto first = static_cast<std::int64_t>(std::ceil(lo / dx - 0.5));
    const auto last = static_cast<std::int64_t>(std::floor(hi / dx - 0.5));
    return {first, std::max<std::int64_t>(0, last - first + 1)};
}

LatticeBlock lattice_block(const Box& box, double dx) {
    if (!(dx > 0) || !std::isfinite(dx))
        throw InputError(fmt::format("lattice spacing dx must be positive, got {}", dx));
    if (!is_finite(box.min) || !is_finite(box.max))
        throw InputError("lattice block bounds are not finite");
    const Vec3 size = box_size(box);
    const double estimate = (size.x / dx + 1) * (size.y / dx + 1) * (size.z / dx + 1);
    if (estimate > 2147483648.0)
        throw InputError(fmt::format(
            "a {} x {} x {} m block at spacing {} m would hold about {:.3g} particles; check the "
            "units",
            size.x, size.y, size.z, dx, estimate));
    LatticeBlock block;
    block.dx = dx;
    for (int a = 0; a < 3; ++a) block.axes[a] = lattice_range(box.min[a], box.max[a], dx);
    return block;
}

}  // namespace bolus
