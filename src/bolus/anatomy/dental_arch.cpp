#include "bolus/anatomy/dental_arch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "bolus/core/error.hpp"

namespace bolus {
namespace {

constexpr double kBetaExponent = 0.8;  // Braun et al. 1998
constexpr double kHalfPi = 1.57079632679489662;

// Braun's beta arch y = -D (1 - (1 - (x/A)^2)^p) through x = A sin(theta), continued past its
// back (theta > pi/2, where it turns parallel to y) by the straight line x = A going back.
struct BetaCurve {
    double half_width, depth;
    Vec3 at(double theta) const {
        if (theta >= kHalfPi) return {half_width, -depth - (theta - kHalfPi) * half_width, 0};
        const double c = std::cos(theta);
        return {half_width * std::sin(theta), -depth * (1 - std::pow(c * c, kBetaExponent)), 0};
    }
    double speed(double theta) const {  // |dP/dtheta|, for sampling
        if (theta >= kHalfPi) return half_width;
        const double c = std::cos(theta), s = std::sin(theta);
        const double dy = depth * 2 * kBetaExponent * std::pow(c, 2 * kBetaExponent - 1) * s;
        return std::hypot(half_width * c, dy);
    }
};

// The parameter past `from` at straight distance `chord` (the curve is convex, so the distance
// grows along it).
double step_chord(const BetaCurve& curve, double from, double chord) {
    const Vec3 p = curve.at(from);
    double lo = from, hi = from + 0.5;
    while (norm(curve.at(hi) - p) < chord) hi += 0.5;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (norm(curve.at(mid) - p) < chord ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

Vec3 horizontal_outward(const Vec3& tangent) {
    return Vec3{-tangent.y, tangent.x, 0};
}

std::vector<ArchSlot> lay_teeth(const BetaCurve& curve,
                                const std::array<CrownSize, kToothTypes>& crowns, int count,
                                double* end_theta = nullptr) {
    std::vector<ArchSlot> slots(static_cast<std::size_t>(count));
    double theta = 0;
    for (int i = 0; i < count; ++i) {
        ArchSlot& s = slots[static_cast<std::size_t>(i)];
        s.type = i;
        s.mesiodistal = crowns[static_cast<std::size_t>(i)].mesiodistal;
        s.buccolingual = crowns[static_cast<std::size_t>(i)].buccolingual;
        s.height = crowns[static_cast<std::size_t>(i)].height;
        const double next = step_chord(curve, theta, s.mesiodistal);
        s.mesial_contact = curve.at(theta);
        s.distal_contact = curve.at(next);
        s.centre = 0.5 * (s.mesial_contact + s.distal_contact);
        s.tangent = normalized(s.distal_contact - s.mesial_contact);
        s.outward = horizontal_outward(s.tangent);
        theta = next;
    }
    if (end_theta) *end_theta = theta;
    for (int i = 0; i < count; ++i) {
        ArchSlot& s = slots[static_cast<std::size_t>(i)];
        // The midline plane x = 0 for the central incisor; elsewhere the bisector of the chords.
        s.mesial_plane_normal =
            i == 0 ? Vec3{1, 0, 0}
                   : normalized(s.tangent + slots[static_cast<std::size_t>(i - 1)].tangent);
        s.distal_plane_normal =
            i + 1 < count ? normalized(s.tangent + slots[static_cast<std::size_t>(i + 1)].tangent)
                          : s.tangent;
    }
    return slots;
}

// For the depth D: the half width A that puts the canine crown centre at x = canine_half (it
// moves outward as A grows).
double fit_half_width(double depth, const std::array<CrownSize, kToothTypes>& crowns,
                      double canine_half) {
    double lo = 0.5 * canine_half, hi = 4 * canine_half;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double x = lay_teeth(BetaCurve{mid, depth}, crowns, 3)[2].centre.x;
        (x < canine_half ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace

DentalArch::DentalArch(const std::array<CrownSize, kToothTypes>& crowns, int teeth_per_side,
                       double canine_width, double molar_width, const std::string& jaw) {
    const double canine_half = 0.5 * canine_width, molar_half = 0.5 * molar_width;
    const auto molar_x = [&](double depth) {
        const BetaCurve curve{fit_half_width(depth, crowns, canine_half), depth};
        return lay_teeth(curve, crowns, 6)[5].centre.x;
    };
    // The molars move outward as the arch deepens (A must grow to keep the canines in place).
    double lo = 5e-3, hi = 120e-3;
    const double x_lo = molar_x(lo), x_hi = molar_x(hi);
    if (!(x_lo <= molar_half && x_hi >= molar_half))
        throw InputError(fmt::format(
            "mouth: {0}_molar_width = {1:.4g} m does not fit a dental arch with {0}_canine_width "
            "= {2:.4g} m and these crown widths: with them it must lie in [{3:.4g}, {4:.4g}] m",
            jaw, molar_width, canine_width, 2 * x_lo, 2 * x_hi));
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (molar_x(mid) < molar_half ? lo : hi) = mid;
    }
    depth_ = 0.5 * (lo + hi);
    half_width_ = fit_half_width(depth_, crowns, canine_half);
    const BetaCurve curve{half_width_, depth_};
    double end_theta = 0;
    slots_ = lay_teeth(curve, crowns, teeth_per_side, &end_theta);

    // The fine polyline, about 0.2 mm a segment, on to 30 mm past the last tooth.
    const double step = 0.2e-3;
    polyline_.push_back(curve.at(0));
    double theta = 0, past = 0;
    while (past < 30e-3) {
        const double next = theta + step / std::max(curve.speed(theta), 1e-4);
        polyline_.push_back(curve.at(next));
        if (next > end_theta) past += norm(polyline_.back() - polyline_[polyline_.size() - 2]);
        theta = next;
    }
    arc_.assign(polyline_.size(), 0);
    for (std::size_t i = 1; i < polyline_.size(); ++i)
        arc_[i] = arc_[i - 1] + norm(polyline_[i] - polyline_[i - 1]);
    end_arc_ = project(slots_.back().distal_contact).s;
    for (const ArchSlot& s : slots_) slot_arc_.push_back(project(s.centre).s);
}

ArchSlot DentalArch::slot(int type, bool right) const {
    ArchSlot s = slots_.at(static_cast<std::size_t>(type));
    if (right) return s;
    const auto mirror = [](Vec3 p) { return Vec3{-p.x, p.y, p.z}; };
    s.mesial_contact = mirror(s.mesial_contact);
    s.distal_contact = mirror(s.distal_contact);
    s.centre = mirror(s.centre);
    s.tangent = mirror(s.tangent);
    s.outward = mirror(s.outward);
    s.mesial_plane_normal = mirror(s.mesial_plane_normal);
    s.distal_plane_normal = mirror(s.distal_plane_normal);
    return s;
}

ArchCoordinates DentalArch::project(const Vec3& p) const {
    const Vec3 q{std::abs(p.x), p.y, 0};
    // Nearest coarse vertex (every 10th), then the fine segments around it.
    constexpr std::size_t coarse = 10;
    std::size_t best_vertex = 0;
    double best = std::numeric_limits<double>::max();
    for (std::size_t i = 0; i < polyline_.size(); i += coarse) {
        const double d = norm2(polyline_[i] - q);
        if (d < best) best = d, best_vertex = i;
    }
    const std::size_t first = best_vertex > 2 * coarse ? best_vertex - 2 * coarse : 0;
    const std::size_t last = std::min(polyline_.size() - 1, best_vertex + 2 * coarse);
    best = std::numeric_limits<double>::max();
    ArchCoordinates result;
    for (std::size_t i = first; i < last; ++i) {
        const Vec3 a = polyline_[i], ab = polyline_[i + 1] - a;
        const double len2 = norm2(ab);
        const double t = std::clamp(dot(q - a, ab) / len2, 0.0, 1.0);
        const Vec3 c = a + t * ab;
        const double d = norm2(q - c);
        if (d < best) {
            best = d;
            const Vec3 outward = horizontal_outward(ab / std::sqrt(len2));
            const double dist = std::sqrt(d);
            result.s = arc_[i] + t * std::sqrt(len2);
            result.v = dot(q - c, outward) >= 0 ? dist : -dist;
        }
    }
    if (p.x < 0) result.s = -result.s;
    return result;
}

double DentalArch::interpolate(double s, double ArchSlot::*field) const {
    const double a = std::abs(s);
    if (a <= slot_arc_.front()) return slots_.front().*field;
    for (std::size_t i = 1; i < slot_arc_.size(); ++i)
        if (a <= slot_arc_[i]) {
            const double w = (a - slot_arc_[i - 1]) / (slot_arc_[i] - slot_arc_[i - 1]);
            return (1 - w) * (slots_[i - 1].*field) + w * (slots_[i].*field);
        }
    return slots_.back().*field;
}

double DentalArch::half_buccolingual(double s) const {
    return 0.5 * interpolate(s, &ArchSlot::buccolingual);
}

double DentalArch::crown_height(double s) const {
    return interpolate(s, &ArchSlot::height);
}

}  // namespace bolus
