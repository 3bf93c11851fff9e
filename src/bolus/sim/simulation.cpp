#include "bolus/sim/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "bolus/analysis/fragments.hpp"
#include "bolus/anatomy/mouth_scene.hpp"
#include "bolus/core/error.hpp"
#include "bolus/core/parallel.hpp"
#include "bolus/geometry/closest_point.hpp"
#include "bolus/geometry/fill.hpp"
#include "bolus/geometry/inside_test.hpp"
#include "bolus/geometry/lattice.hpp"
#include "bolus/geometry/mesh_edges.hpp"
#include "bolus/geometry/mesh_io.hpp"
#include "bolus/geometry/mesh_report.hpp"
#include "bolus/geometry/shapes.hpp"
#include "bolus/integrate/predictor_corrector.hpp"
#include "bolus/physics/fluid_pair.hpp"
#include "bolus/physics/solid/plasticity.hpp"
#include "bolus/physics/time_step.hpp"

namespace bolus {
namespace {

Shape to_shape(const ShapeConfig& c) {
    switch (c.kind) {
        case ShapeConfig::Kind::box:
            return Box{c.min, c.max};
        case ShapeConfig::Kind::sphere:
            return Sphere{c.center, c.radius};
        case ShapeConfig::Kind::cylinder:
            return Cylinder{c.center, c.axis, c.radius, c.length, c.inner_radius};
        case ShapeConfig::Kind::ellipsoid:
            return Ellipsoid{c.center, c.radii};
        case ShapeConfig::Kind::torus:
            return Torus{c.center, c.axis, c.radius, c.minor_radius};
        case ShapeConfig::Kind::mesh:
        case ShapeConfig::Kind::food:
            break;
    }
    throw std::logic_error("to_shape: a mesh is not a primitive");
}

bool is_mesh_region(const ShapeConfig& region) {
    return region.kind == ShapeConfig::Kind::mesh || region.kind == ShapeConfig::Kind::food;
}

TriangleMesh region_mesh(const ShapeConfig& region) {
    if (region.generated_mesh) return *region.generated_mesh;
    if (region.kind == ShapeConfig::Kind::food)
        throw std::logic_error("region_mesh: a food region not expanded (expand_mouth)");
    TriangleMesh mesh = load_mesh(region.mesh_file, region.mesh_scale);
    transform(mesh, 1.0, region.mesh_translate);
    return mesh;
}

// Which of `points` lie inside the region (a primitive or a closed mesh).
std::vector<char> inside_region(const ShapeConfig& region, std::span<const Vec3> points) {
    std::vector<char> in(points.size(), 0);
    if (is_mesh_region(region)) {
        const TriangleMesh mesh = region_mesh(region);
        parallel_for(points.size(), [&](std::size_t k) { in[k] = inside(mesh, points[k]); });
    } else {
        const Shape shape = to_shape(region);
        parallel_for(points.size(), [&](std::size_t k) { in[k] = contains(shape, points[k]); });
    }
    return in;
}

std::vector<Vec3> fill_region(const ShapeConfig& region, double dx) {
    if (is_mesh_region(region)) return fill_lattice(region_mesh(region), dx);
    return fill_lattice(to_shape(region), dx);
}

}  // namespace

void compute_pressure(const ParticleStore& store, const ParticleFields& f,
                      const std::vector<ParticleBody>& bodies,
                      const std::vector<SolidMaterial>& materials, std::span<const double> density,
                      std::span<double> pressure) {
    const auto body = store[f.body];
    if (!f.material.valid()) {
        parallel_for(density.size(), [&](std::size_t i) {
            pressure[i] = tait_pressure(density[i], bodies[body[i]].eos);
        });
        return;
    }
    const auto material = store[f.material];
    parallel_for(density.size(), [&](std::size_t i) {
        const std::int32_t m = material[i];
        pressure[i] = m < 0 ? tait_pressure(density[i], bodies[body[i]].eos)
                            : solid_pressure(density[i], materials[m].density,
                                             materials[m].sound_speed());  // eq. 7
    });
}

Simulation::Simulation(SceneConfig scene) : scene_(expand_mouth(std::move(scene))) {
    const SceneConfig& s = scene_;
    h_ = s.h_over_dx * s.spacing;
    support_ = 2 * h_;  // both kernels have support 2h
    // Fluids cross a skin of 0.1 support in about 8 steps at the bench's speeds, solids in about
    // 70: at 0.05 the solid bench and the jelly bean's bite ran 2-4 % and 8 % faster (fewer pairs
    // for more rebuilds), the fluid bench 12 % slower (docs/performance.md).
    skin_ = s.skin.value_or(s.fluids.empty() ? 0.05 : 0.1) * support_;
    sound_speed_ = s.sound_speed ? *s.sound_speed : 10 * s.max_speed;  // eq. 4
    box_ = PeriodicBox{s.domain_min, s.domain_max, s.periodic};

    f_.position = store_.add<Vec3>({"position", "m", "particle centre"});
    f_.velocity = store_.add<Vec3>({"velocity", "m/s", "particle velocity"});
    f_.acceleration = store_.add<Vec3>({"acceleration", "m/s^2", "last evaluated acceleration"});
    f_.previous_acceleration = store_.add<Vec3>(
        {"previous_acceleration", "m/s^2", "the evaluation before (for the predictor)", false});
    f_.density = store_.add<double>({"density", "kg/m^3", "mass density"});
    f_.density_rate = store_.add<double>({"density_rate", "kg/m^3/s", "d rho / dt (eq. 1)"});
    f_.previous_density_rate = store_.add<double>(
        {"previous_density_rate", "kg/m^3/s", "the evaluation before (for the predictor)", false});
    f_.pressure = store_.add<double>({"pressure", "Pa", "Tait pressure (eq. 3)", true, false});
    f_.mass = store_.add<double>({"mass", "kg", "particle mass"});
    f_.viscosity = store_.add<double>({"viscosity", "Pa s", "dynamic viscosity mu", false});
    f_.rest_density = store_.add<double>({"rest_density", "kg/m^3", "rho0 of the body", false});
    f_.id = store_.add<std::int32_t>({"id", "1", "particle number at the start, for tracking"});
    f_.body = store_.add<std::int32_t>({"body", "1", "index of the particle's body"});

    materials_ = s.materials;
    if (!s.solids.empty()) declare_solid_fields();
    build_walls();
    // The walls where they are at t = 0 (a bite starts with the jaw open) before the fills
    // keep clear of them.
    walls_.move_all_vertices(0);
    walls_.update_all_samples();
    fill_bodies();
    fill_solids();
    if (store_.size() == 0)
        throw InputError(
            fmt::format("{}: the scene has no particles: add a [[fluid]] or a "
                        "[[solid]]",
                        s.source_file));
    {
        std::vector<double> count(bodies_.size(), 0);
        const auto x = store_[f_.position];
        const auto body = store_[f_.body];
        for (std::size_t i = 0; i < x.size(); ++i) {
            bodies_[body[i]].initial_centroid += x[i];
            count[body[i]] += 1;
        }
        for (std::size_t b = 0; b < bodies_.size(); ++b)
            if (count[b] > 0) bodies_[b].initial_centroid /= count[b];
    }

    settings_.kernel = s.kernel;
    settings_.h = h_;
    settings_.spacing = s.spacing;
    settings_.sound_speed = sound_speed_;
    settings_.gravity = s.gravity + s.body_force;
    settings_.penalty = PenaltyParams{s.penalty_strength * sound_speed_ * sound_speed_,
                                      s.penalty_range * s.spacing, s.penalty_p1, s.penalty_p2};
    settings_.density_diffusion = s.density_diffusion;
    settings_.xsph = s.xsph;
    settings_.fluid_alpha = s.fluid_artificial_viscosity;
    visit_kernel(s.kernel, h_, [&](auto k) {
        const double eta2 = viscous_eta2(h_);
        settings_.cleary_xi = s.cleary_xi ? *s.cleary_xi : lattice_cleary_xi(k, s.spacing, eta2);
        if (s.wall_half_space_viscosity)
            settings_.wall_viscous_weight = WallViscousWeight(k, s.spacing, eta2);
    });
    settings_.box = box_;
    settings_.artificial_viscosity = s.artificial_viscosity;
    settings_.artificial_stress = s.artificial_stress;
    settings_.gradient_correction = s.gradient_correction;
    settings_.tension_free_separation = s.tension_free_separation;
    settings_.shepard_stress = s.shepard_stress;
    settings_.torque_free_stress = s.torque_free_stress && !s.total_lagrangian;  // TL bonds: apart
    settings_.solid_xsph = s.solid_xsph;
    settings_.solid_wall_viscosity = s.wall_viscosity;
    settings_.solid_wall_viscosity_normal = s.wall_viscosity_normal;
    if (has_solids()) {
        for (const SolidMaterial& m : materials_)
            solid_view_.materials.push_back({m.sound_speed(), m.shear_modulus, m.wall_friction});
    }
    if (total_lagrangian()) {
        settings_.total_lagrangian = true;
        total_lagrangian_settings_ = {s.kernel, h_, s.artificial_viscosity, s.hourglass, box_};
        const auto x = store_[f_.position];
        total_lagrangian_.build_bonds(
            total_lagrangian_view(x, store_[f_.velocity], store_[f_.density], store_[f_.pressure],
                                  store_[f_.deviatoric_stress]),
            total_lagrangian_settings_);
    }

    // The first evaluation, at t = 0, gives the rates the first prediction uses.
    rebuild_lists();
    walls_.move_all_vertices(0);
    walls_.update_samples(active_samples_);
    evaluate(store_[f_.position], store_[f_.velocity], store_[f_.density],
             has_solids() ? std::span<const Mat3>(store_[f_.deviatoric_stress])
                          : std::span<const Mat3>());
    remember_rates();  // no earlier evaluation: the first prediction uses these rates as they are
    dt_ = next_time_step(scan_particles());
}

std::vector<Vec3> Simulation::clear_of_walls(std::vector<Vec3> points) const {
    // A filled lattice point is dropped when it lies inside a closed wall body (a paddle in the
    // tank) or closer than 0.45 dx to any wall surface: there the penalty would start it with
    // an energy of order D, an explosion. Points dx / 2 from a wall (a fill that exactly fits a
    // tank) stay.
    const double dx = scene_.spacing, clearance = 0.45 * dx;
    std::vector<char> drop(points.size(), 0);
    auto lattice_key = [dx](const Vec3& p) {
        const auto index = [dx](double x) { return std::llround(x / dx - 0.5) & 0x1fffff; };
        return (index(p.x) << 42) | (index(p.y) << 21) | index(p.z);
    };
    for (const WallBody& body : walls_.bodies()) {
        // Closed and facing outwards (after flip_normals): a solid, whose inside is no fluid's.
        // A closed body facing inwards is a container: its inside is where the fluid goes.
        if (!open_edges(body.rest_mesh).empty()) continue;
        if (signed_volume(body.rest_mesh) * (body.flip_normals ? -1 : 1) <= 0) continue;
        // Where the body is at t = 0 (a bite starts with the jaw open).
        TriangleMesh now = body.rest_mesh;
        now.vertices = body.vertices;
        std::unordered_set<long long> solid;
        for (const Vec3& q : lattice_points_inside(now, lattice_block(bounding_box(now), dx)))
            solid.insert(lattice_key(q));
        for (std::size_t i = 0; i < points.size(); ++i)
            if (solid.count(lattice_key(points[i]))) drop[i] = 1;
    }
    const WallSamples& ws = walls_.samples();
    const double reach = clearance + 0.87 * wall_sample_spacing();
    CellGrid grid;
    grid.build(ws.position, reach, PeriodicBox{});
    parallel_for(points.size(), [&](std::size_t i) {
        grid.for_each_near(points[i], [&](std::uint32_t k) {
            if (drop[i] || norm2(points[i] - ws.position[k]) >= reach * reach) return;
            const WallBody& body = walls_.bodies()[ws.body[k]];
            const auto& t = body.rest_mesh.triangles[ws.triangle[k]];
            const Vec3 c = closest_point_on_triangle(points[i], body.vertices[t[0]],
                                                     body.vertices[t[1]], body.vertices[t[2]]);
            if (norm2(points[i] - c) < clearance * clearance) drop[i] = 1;
        });
    });
    std::vector<Vec3> kept;
    kept.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!drop[i]) kept.push_back(points[i]);
    return kept;
}

std::vector<Vec3> Simulation::body_points(const char* kind, const std::string& name,
                                          const ShapeConfig& region) const {
    const double dx = scene_.spacing;
    std::vector<Vec3> points = clear_of_walls(fill_region(region, dx));
    if (points.empty())
        throw InputError(
            fmt::format("{}: {} '{}': its region holds no lattice point at spacing "
                        "{} m (is the region smaller than the spacing?)",
                        scene_.source_file, kind, name, dx));
    return points;
}

void Simulation::fill_bodies() {
    const SceneConfig& s = scene_;
    const double dx = s.spacing, volume = dx * dx * dx;
    const Vec3 g = s.gravity;
    const double g_norm = norm(g);
    for (const FluidConfig& fluid : s.fluids) {
        const std::vector<Vec3> points = body_points("fluid", fluid.name, fluid.region);
        const std::int32_t body = static_cast<std::int32_t>(bodies_.size());
        bodies_.push_back(
            {fluid.name, TaitParams{fluid.density, sound_speed_, fluid.gamma}, fluid.viscosity});
        const std::size_t first = store_.append(points.size());
        auto x = store_[f_.position];
        auto v = store_[f_.velocity];
        auto rho = store_[f_.density];
        auto m = store_[f_.mass];
        auto mu = store_[f_.viscosity];
        auto rho0 = store_[f_.rest_density];
        auto id = store_[f_.id];
        auto b = store_[f_.body];
        // Hydrostatic start: p = rho0 |g| (depth below the body's top), through Tait's inverse.
        double top = -std::numeric_limits<double>::infinity();
        const Vec3 up = g_norm > 0 ? -g / g_norm : Vec3{0, 0, 1};
        for (const Vec3& p : points) top = std::max(top, dot(p, up));
        top += 0.5 * dx;
        for (std::size_t k = 0; k < points.size(); ++k) {
            const std::size_t i = first + k;
            x[i] = points[k];
            v[i] = fluid.initial_velocity;
            const double depth = top - dot(points[k], up);
            rho[i] = fluid.hydrostatic_start && g_norm > 0
                         ? tait_density(fluid.density * g_norm * depth, bodies_.back().eos)
                         : fluid.density;
            m[i] = fluid.density * volume;
            mu[i] = fluid.viscosity;
            rho0[i] = fluid.density;
            id[i] = static_cast<std::int32_t>(i);
            b[i] = body;
        }
    }
}

void Simulation::declare_solid_fields() {
    f_.material = store_.add<std::int32_t>(
        {"material", "1", "index of the particle's solid material, -1 for fluid"}, -1);
    f_.deviatoric_stress =
        store_.add<Mat3>({"deviatoric_stress", "Pa", "deviatoric stress S (eqs. 9-10)"});
    f_.stress_rate = store_.add<Mat3>({"stress_rate", "Pa/s", "dS/dt (eq. 10)", false});
    f_.previous_stress_rate = store_.add<Mat3>(
        {"previous_stress_rate", "Pa/s", "the evaluation before (for the predictor)", false});
    f_.plastic_strain = store_.add<double>(
        {"plastic_strain", "1", "accumulated von Mises plastic strain (eq. 15)"});
    f_.yield_stress =
        store_.add<double>({"yield_stress", "Pa", "current yield stress (eq. 16)", false});
    f_.damage = store_.add<double>({"damage", "1", "Grady-Kipp damage D in [0, 1] (eq. 19)"});
    f_.active_flaws =
        store_.add<std::int32_t>({"active_flaws", "1", "flaws active at the last step (eq. 21)"});
    f_.von_mises = store_.add<double>(
        {"von_mises", "Pa", "von Mises stress sqrt(3/2 S:S) (output frames)", true, false});
    f_.principal_stress =
        store_.add<Vec3>({"principal_stress", "Pa",
                          "principal stresses, ascending, tension positive (output "
                          "frames)",
                          true, false});
    f_.fragment = store_.add<std::int32_t>(
        {"fragment", "1", "fragment number, 0 the largest; -1 fluid or dust (output frames)", true,
         false},
        -1);
    f_.clamped = store_.add<std::int32_t>(
        {"clamped", "1", "clamp number + 1 of a held particle, 0 for a free one", false});
    if (scene_.total_lagrangian)
        f_.reference_position = store_.add<Vec3>(
            {"reference_position", "m", "position at t = 0, whose bonds carry the stress", false});
}

void Simulation::fill_solids() {
    const SceneConfig& s = scene_;
    const double dx = s.spacing, volume = dx * dx * dx;
    auto material_index = [&](const std::string& name) {
        for (std::size_t m = 0; m < materials_.size(); ++m)
            if (materials_[m].name == name) return static_cast<std::int32_t>(m);
        throw std::logic_error("fill_solids: unknown material " + name);  // the schema checks
    };
    for (const SolidConfig& solid : s.solids) {
        const std::vector<Vec3> points = body_points("solid", solid.name, solid.region);
        const std::int32_t body = static_cast<std::int32_t>(bodies_.size());
        const std::int32_t main = material_index(solid.material);
        bodies_.push_back({solid.name, TaitParams{}, 0.0, main});
        // Each point's material: the body's, unless a later inclusion contains it.
        std::vector<std::int32_t> point_material(points.size(), main);
        // An inclusion or a clamp that takes no particle of the body is a mistake in the scene
        // (a region beside the body, or smaller than the spacing), not a run without it.
        auto none_inside = [&](const char* what, std::size_t index, const std::vector<char>& in) {
            if (std::find(in.begin(), in.end(), char{1}) != in.end()) return;
            throw InputError(fmt::format(
                "{}: solid '{}': its {} {} holds none of the body's particles at spacing {} m "
                "(is its region outside the body, or smaller than the spacing?)",
                s.source_file, solid.name, what, index, dx));
        };
        for (std::size_t c = 0; c < solid.inclusions.size(); ++c) {
            const InclusionConfig& inc = solid.inclusions[c];
            const std::int32_t m = material_index(inc.material);
            const std::vector<char> in = inside_region(inc.region, points);
            none_inside("inclusion", c, in);
            for (std::size_t k = 0; k < points.size(); ++k)
                if (in[k]) point_material[k] = m;
        }
        std::vector<std::int32_t> clamped(points.size(), 0);  // clamp number + 1
        for (std::size_t c = 0; c < solid.clamps.size(); ++c) {
            const ClampConfig& clamp = solid.clamps[c];
            const std::vector<char> in = inside_region(clamp.region, points);
            none_inside("clamp", c, in);
            const auto number = static_cast<std::int32_t>(clamps_.size() + 1);
            for (std::size_t k = 0; k < points.size(); ++k)
                if (in[k]) clamped[k] = number;
            clamps_.push_back({fmt::format("{}_clamp{}", solid.name, c), clamp.velocity, Vec3{}});
        }
        const std::size_t first = store_.append(points.size());
        auto x = store_[f_.position];
        auto v = store_[f_.velocity];
        auto rho = store_[f_.density];
        auto m = store_[f_.mass];
        auto rho0 = store_[f_.rest_density];
        auto id = store_[f_.id];
        auto b = store_[f_.body];
        auto mat = store_[f_.material];
        auto yield = store_[f_.yield_stress];
        auto clamp_flag = store_[f_.clamped];
        for (std::size_t k = 0; k < points.size(); ++k) {
            const std::size_t i = first + k;
            const SolidMaterial& sm = materials_[point_material[k]];
            x[i] = points[k];
            v[i] = solid.initial_velocity +
                   cross(solid.angular_velocity, points[k] - solid.rotation_center);
            if (clamped[k]) v[i] = clamps_[clamped[k] - 1].velocity;
            rho[i] = sm.density;
            m[i] = sm.density * volume;
            rho0[i] = sm.density;
            id[i] = static_cast<std::int32_t>(i);
            b[i] = body;
            mat[i] = point_material[k];
            yield[i] = sm.yield_stress;
            clamp_flag[i] = clamped[k];
            if (total_lagrangian()) store_[f_.reference_position][i] = points[k];
        }
        // Flaws for each brittle material of the body, over that material's volume.
        for (std::size_t mi = 0; mi < materials_.size(); ++mi) {
            const SolidMaterial& sm = materials_[mi];
            if (!sm.brittle()) continue;
            std::vector<std::uint32_t> ids;
            for (std::size_t k = 0; k < points.size(); ++k)
                if (point_material[k] == static_cast<std::int32_t>(mi))
                    ids.push_back(static_cast<std::uint32_t>(first + k));
            flaws_.add_group(ids, static_cast<double>(ids.size()) * volume, sm.flaw_density,
                             sm.weibull_modulus, solid.seed * 1000003u + mi);
        }
    }
    flaws_.finish(store_.size());
    for (const Vec3& p : store_[f_.position]) {
        for (int a = 0; a < 3; ++a)
            if (p[a] < s.domain_min[a] || p[a] > s.domain_max[a])
                throw InputError(
                    fmt::format("{}: a particle at ({:.4g}, {:.4g}, {:.4g}) m lies outside "
                                "simulation.domain_min/domain_max; enlarge the domain",
                                s.source_file, p.x, p.y, p.z));
    }
}

void Simulation::build_walls() {
    for (const WallConfig& w : scene_.walls) {
        WallBody body;
        body.name = w.name;
        if (w.source == WallConfig::Source::box) {
            // Outward normals, like any closed solid; a tank sets flip_normals.
            body.rest_mesh = make_box_mesh(w.box_min, w.box_max, w.box_open_faces, false);
        } else if (w.source == WallConfig::Source::generated) {
            body.rest_mesh = *w.generated_mesh;
        } else {
            body.rest_mesh = load_mesh(w.mesh_file, w.mesh_scale);
            transform(body.rest_mesh, 1.0, w.mesh_translate);
        }
        body.rest_mesh.name = w.name;
        body.flip_normals = w.flip_normals;
        body.torque_point = w.torque_point;
        if (w.motion.moving()) body.motion.emplace(w.motion);
        if (w.skin.enabled()) {
            try {
                body.skin.emplace(w.skin, body.rest_mesh.vertices);
            } catch (const InputError& e) {
                throw InputError(
                    fmt::format("{}: wall '{}': {}", scene_.source_file, w.name, e.what()));
            }
        }
        walls_.add(std::move(body), wall_sample_spacing());
    }
    wall_view_.body_count = walls_.bodies().size();
    wall_work_.assign(walls_.bodies().size(), 0.0);
    for (const auto& b : walls_.bodies()) {
        wall_view_.torque_points.push_back(b.torque_point);
        wall_view_.vertices.push_back(b.vertices);
        wall_view_.triangles.push_back(b.rest_mesh.triangles);
    }
}

bool Simulation::lists_need_rebuild() const {
    if (rebuild_requested_) return true;
    const auto x = store_[f_.position];
    const auto v = store_[f_.velocity];
    const bool periodic = box_.any();
    const bool strays_known = stray_at_build_.size() == x.size();
    // The farthest any particle has moved since the build, plus half a step at its speed (the
    // next evaluation is at the half-step positions x + dt/2 v): of the strays and of the rest.
    const auto [settled, stray] = parallel_max_each<2>(x.size(), {0.0, 0.0}, [&](std::size_t i) {
        const Vec3 d =
            periodic ? box_.separation(x[i], position_at_build_[i]) : x[i] - position_at_build_[i];
        const double travel = norm(d) + 0.5 * dt_ * norm(v[i]);
        return strays_known && stray_at_build_[i] ? std::array<double, 2>{0.0, travel}
                                                  : std::array<double, 2>{travel, 0.0};
    });
    const double wall =
        walls_.max_displacement_since_build(time_) + 0.5 * dt_ * walls_.max_speed(time_);
    // Two particles close in by at most the sum of their travels, a particle and a wall by the
    // sum of theirs. A pair left out of the lists was a skin beyond the support at the build,
    // and one with a stray the stray margin further still.
    const double any = std::max(settled, stray), stray_room = skin_ + stray_margin();
    return 2 * settled > skin_ || settled + wall > skin_ || stray + any > stray_room ||
           stray + wall > stray_room;
}

void Simulation::rebuild_lists() {
    const double radius = support_ + skin_;
    auto x = store_[f_.position];
    if (box_.any()) parallel_for(x.size(), [&](std::size_t i) { x[i] = box_.wrap(x[i]); });

    // Sort the particles by cell, so neighbours sit close in memory, then list pairs.
    const double cell = search_cell_size(x, radius, box_);
    grid_.build(store_[f_.position], cell, box_);
    store_.permute(grid_.sorted());
    grid_.points_now_in_cell_order();
    pairs_.build(store_[f_.position], grid_, radius, box_, /*half=*/true);
    if (bonds_apart()) {  // the pairs within each solid body apart (physics/bonded_pairs.hpp)
        const auto material = store_[f_.material];
        const auto body = store_[f_.body];
        body_group_.resize(material.size());
        parallel_for(material.size(),
                     [&](std::size_t i) { body_group_[i] = material[i] >= 0 ? body[i] : -1; });
        NeighbourLists::split_by_group(pairs_, body_group_, bonds_within_, bonds_across_);
    }
    const auto xs = store_[f_.position];
    position_at_build_.assign(xs.begin(), xs.end());

    // Wall samples: only those in the cells within reach of a particle take part (a coarse
    // map of at most about 8 cells a particle).
    walls_.move_all_vertices(time_);
    // (Within the strays' reach, which is further: whether a stray has a wall near is asked
    // of these samples below.)
    const double stray_reach = radius + stray_margin();
    std::vector<std::uint32_t> near_ids =
        walls_.samples_near(OccupancyMask(xs, stray_reach, box_.periodic, 8 * xs.size() + 4096));
    const WallSamples& ws = walls_.samples();
    std::vector<Vec3> near_positions(near_ids.size());
    for (std::size_t s = 0; s < near_ids.size(); ++s) near_positions[s] = ws.position[near_ids[s]];
    // The samples in cell order too, so that a row of cells is a range of them.
    const double wall_cell = search_cell_size(near_positions, radius, box_);
    wall_grid_.build(near_positions, wall_cell, box_);
    {
        const auto by_cell = wall_grid_.sorted();
        std::vector<Vec3> positions(by_cell.size());
        std::vector<std::uint32_t> ids(by_cell.size());
        for (std::size_t s = 0; s < by_cell.size(); ++s) {
            positions[s] = near_positions[by_cell[s]];
            ids[s] = near_ids[by_cell[s]];
        }
        near_positions.swap(positions);
        near_ids.swap(ids);
    }
    wall_grid_.points_now_in_cell_order();
    wall_pairs_.build_cross(xs, near_positions, near_ids, wall_grid_, radius, box_);
    // The samples some particle lists, numbered in the order the (sorted) particles first
    // meet them: the pair pass then reads them from small packed arrays, close together.
    // (sample_to_active_ is all UINT32_MAX between builds: a million samples are not reset.)
    std::vector<std::uint32_t>& local = sample_to_active_;
    local.resize(ws.size(), UINT32_MAX);
    active_samples_.clear();
    for (std::uint32_t k : wall_pairs_.indices())
        if (local[k] == UINT32_MAX) {
            local[k] = static_cast<std::uint32_t>(active_samples_.size());
            active_samples_.push_back(k);
        }
    wall_pairs_.remap(local);
    for (const std::uint32_t k : active_samples_) local[k] = UINT32_MAX;

    // The strays: particles with no other particle and no wall sample within the stray reach
    // (torn particles thrown across the mouth). They may travel further than the skin before
    // the lists go stale (lists_need_rebuild). A particle with a pair in its own half list or
    // its wall list is no stray; the few others are searched. Along a periodic axis the grid
    // searches 27 cells of the radius, which reach no further: no strays there.
    stray_at_build_.assign(xs.size(), 0);
    if (!box_.any()) {
        const double reach2 = stray_reach * stray_reach;
        parallel_for(xs.size(), [&](std::size_t i) {
            if (!pairs_.of(i).empty() || !wall_pairs_.of(i).empty()) return;
            const Vec3 xi = xs[i];
            bool alone = true;
            grid_.for_each_run_near(xi, stray_reach, /*forward=*/false,
                                    [&](std::uint32_t begin, std::uint32_t end) {
                                        for (std::uint32_t j = begin; j < end && alone; ++j)
                                            alone = j == i || norm2(xi - xs[j]) >= reach2;
                                    });
            wall_grid_.for_each_run_near(xi, stray_reach, /*forward=*/false,
                                         [&](std::uint32_t begin, std::uint32_t end) {
                                             for (std::uint32_t k = begin; k < end && alone; ++k)
                                                 alone = norm2(xi - near_positions[k]) >= reach2;
                                         });
            stray_at_build_[i] = alone;
        });
    }
    walls_.set_active(active_samples_);
    packed_stale_ = true;
    walls_.mark_built(time_);
    rebuild_requested_ = false;
    ++rebuilds_;
}

void Simulation::pack_active_samples() {
    const WallSamples& ws = walls_.samples();
    PackedSamples& p = packed_;
    const std::size_t a = active_samples_.size();
    p.position.resize(a);
    p.velocity.resize(a);
    p.normal.resize(a);
    p.area.resize(a);
    p.edge_clearance.resize(a);
    p.body.resize(a);
    p.triangle.resize(a);
    parallel_for(a, [&](std::size_t l) {
        const std::uint32_t k = active_samples_[l];
        p.position[l] = ws.position[k];
        p.velocity[l] = ws.velocity[k];
        p.normal[l] = ws.normal[k];
        p.area[l] = ws.area[k];
        p.edge_clearance[l] = ws.edge_clearance[k];
        p.body[l] = ws.body[k];
        p.triangle[l] = ws.triangle[k];
    });
    wall_view_.position = p.position;
    wall_view_.velocity = p.velocity;
    wall_view_.normal = p.normal;
    wall_view_.area = p.area;
    wall_view_.edge_clearance = p.edge_clearance;
    wall_view_.body = p.body;
    wall_view_.triangle = p.triangle;
}

void Simulation::evaluate(std::span<const Vec3> x, std::span<const Vec3> v,
                          std::span<const double> rho, std::span<const Mat3> stress) {
    const std::size_t n = store_.size();
    half_pressure_.resize(n);
    compute_pressure(store_, f_, bodies_, materials_, rho, half_pressure_);
    if (has_solids()) {
        solid_view_.material = store_[f_.material];
        solid_view_.body = store_[f_.body];
        solid_view_.deviatoric_stress = stress;
        solid_view_.damage = store_[f_.damage];
        rates_.stress_rate = store_[f_.stress_rate];
    }
    const std::span<const double> pressure = half_pressure_;
    // Static walls' samples change only with the active set (at a list build).
    if (packed_stale_ || walls_.any_moving()) pack_active_samples();
    packed_stale_ = false;
    const ParticleView view{
        x, v, rho, pressure, store_[f_.mass], store_[f_.viscosity], store_[f_.rest_density]};
    rates_.acceleration = store_[f_.acceleration];
    rates_.density_rate = store_[f_.density_rate];
    if (uses_xsph()) xsph_drift_.assign(n, Vec3{});
    rates_.xsph_drift = xsph_drift_;
    if (total_lagrangian()) {
        total_lagrangian_.evaluate(total_lagrangian_view(x, v, rho, pressure, stress),
                                   total_lagrangian_settings_);
        solid_view_.bond_acceleration = total_lagrangian_.acceleration();
        solid_view_.bond_velocity_gradient = total_lagrangian_.velocity_gradient();
    }
    settings_.time_step = dt_;  // the step's (0 before the first)
    evaluate_rates(view, solid_view_, pairs_, wall_view_, wall_pairs_, settings_, rates_,
                   workspace_,
                   bonds_apart() ? SplitPairs{&bonds_within_, &bonds_across_} : SplitPairs{});
    if (total_lagrangian()) rates_.artificial_viscosity_heating += total_lagrangian_.heating();
    if (has_solids()) {
        // Clamped particles follow their clamp: the force on them is the clamp's load.
        const auto clamped = store_[f_.clamped];
        const auto a = store_[f_.acceleration];
        const auto m = store_[f_.mass];
        for (Clamp& c : clamps_) c.force = Vec3{};
        for (std::size_t i = 0; i < n; ++i)
            if (clamped[i]) {
                clamps_[clamped[i] - 1].force += m[i] * a[i];
                a[i] = Vec3{};
                if (uses_xsph()) xsph_drift_[i] = Vec3{};  // it moves with its clamp only
            }
    }
}

void Simulation::step() {
    if (lists_need_rebuild()) rebuild_lists();
    const std::size_t n = store_.size();
    const double dt = dt_;
    half_position_.resize(n);
    half_velocity_.resize(n);
    half_density_.resize(n);

    // The spans of the rates change hands with retire_rates() below: taken afresh after it.
    const auto integrator_state = [this] {
        return IntegratorState{store_[f_.position],
                               store_[f_.velocity],
                               store_[f_.density],
                               store_[f_.acceleration],
                               store_[f_.density_rate],
                               store_[f_.previous_acceleration],
                               store_[f_.previous_density_rate]};
    };
    predict_half_step(integrator_state(), {half_position_, half_velocity_, half_density_}, dt);
    if (has_solids()) {
        half_stress_.resize(n);
        predict_half_step<Mat3>(store_[f_.deviatoric_stress], store_[f_.stress_rate],
                                store_[f_.previous_stress_rate], half_stress_, dt);
        // The half-step stress stays on the yield surface too (no plastic strain is booked).
        const auto material = store_[f_.material];
        const auto yield = store_[f_.yield_stress];
        parallel_for(n, [&](std::size_t i) {
            const std::int32_t m = material[i];
            if (m < 0 || !materials_[m].plastic()) return;
            half_stress_[i] =
                to_mat3(radial_return(symmetric_part(half_stress_[i]), yield[i],
                                      materials_[m].shear_modulus, materials_[m].hardening)
                            .stress);
        });
        hold_clamped(half_velocity_);
    }
    retire_rates();
    walls_.move_vertices(time_ + 0.5 * dt);
    walls_.update_samples(active_samples_);
    evaluate(half_position_, half_velocity_, half_density_, half_stress_);
    add_wall_work(time_ + 0.5 * dt, dt);
    artificial_viscosity_heat_ += rates_.artificial_viscosity_heating * dt;  // at the half step
    correct_full_step(integrator_state(), dt,
                      uses_xsph() ? std::span<const Vec3>(xsph_drift_) : std::span<const Vec3>());
    if (has_solids()) {
        correct_full_step<Mat3>(store_[f_.deviatoric_stress], store_[f_.stress_rate], dt);
        keep_solid_density_floor(store_[f_.density]);
        update_plasticity_and_damage(dt);
        hold_clamped(store_[f_.velocity]);
    }
    time_ += dt;
    ++step_;
    if (time_ < scene_.settle_time) {
        // Dynamic relaxation (settling phase): v <- v exp(-dt / tau), tau = settle_time / 10.
        const double factor = std::exp(-dt * 10 / scene_.settle_time);
        auto v = store_[f_.velocity];
        parallel_for(n, [&](std::size_t i) { v[i] *= factor; });
    }
    walls_.move_vertices(time_);
    if (has_solids() || scene_.remove_escaped_fluid) remove_escaped_particles();
    compute_pressure(store_, f_, bodies_, materials_, store_[f_.density], store_[f_.pressure]);
    const ParticleScan scan = scan_particles();
    check_state(scan);
    dt_ = next_time_step(scan);
    if (dt_ < scene_.min_time_step) {
        const auto a = store_[f_.acceleration];
        std::size_t worst = 0;
        for (std::size_t i = 1; i < a.size(); ++i)
            if (norm2(a[i]) > norm2(a[worst])) worst = i;
        fail(worst,
             fmt::format("the time step collapsed to {:.3g} s (below simulation.min_time_step = "
                         "{:.3g} s); this particle has the largest acceleration, {:.3g} m/s^2",
                         dt_, scene_.min_time_step, norm(a[worst])),
             "particles crushed into a wall (penalty.strength too high, or a wall moving "
             "faster than max_speed), or an unstable pressure field (sound speed too low)");
    }
}

void Simulation::add_wall_work(double t, double dt) {
    const auto& bodies = walls_.bodies();
    for (std::size_t b = 0; b < bodies.size(); ++b) {
        const WallConfig& config = scene_.walls[b];
        if (!config.work_point || !bodies[b].motion || bodies[b].skin) continue;
        const RigidMotion& m = *bodies[b].motion;
        const Vec3 v = m.velocity_of(m.pose(t).apply(*config.work_point), t);
        wall_work_[b] -= dot(rates_.wall_force[b], v) * dt;
    }
}

void Simulation::remember_rates() {
    const auto a = store_[f_.acceleration];
    const auto d = store_[f_.density_rate];
    std::copy(a.begin(), a.end(), store_[f_.previous_acceleration].begin());
    std::copy(d.begin(), d.end(), store_[f_.previous_density_rate].begin());
    if (has_solids()) {
        const auto r = store_[f_.stress_rate];
        std::copy(r.begin(), r.end(), store_[f_.previous_stress_rate].begin());
    }
}

void Simulation::retire_rates() {
    // The evaluation that follows writes every particle's rates, so the older ones need not be
    // copied: the two fields trade storage.
    store_.swap(f_.acceleration, f_.previous_acceleration);
    store_.swap(f_.density_rate, f_.previous_density_rate);
    if (has_solids()) store_.swap(f_.stress_rate, f_.previous_stress_rate);
}

void Simulation::hold_clamped(std::span<Vec3> velocity) {
    const auto clamped = store_[f_.clamped];
    parallel_for(velocity.size(), [&](std::size_t i) {
        if (clamped[i]) velocity[i] = clamps_[clamped[i] - 1].velocity;
    });
}

void Simulation::remove_escaped_particles() {
    const auto x = store_[f_.position];
    const std::size_t n = x.size();
    // The material field exists only in scenes with solids (-1 for fluid particles).
    const std::span<const std::int32_t> material =
        has_solids() ? std::span<const std::int32_t>(store_[f_.material])
                     : std::span<const std::int32_t>();
    const bool fluid_too = scene_.remove_escaped_fluid;
    const auto removable = [&](std::size_t i) {
        return fluid_too || (!material.empty() && material[i] >= 0);
    };
    const auto outside = [&](std::size_t i) {
        for (int a = 0; a < 3; ++a)
            if (!box_.periodic[a] &&
                (x[i][a] < scene_.domain_min[a] || x[i][a] > scene_.domain_max[a]))
                return true;
        return false;
    };
    // The usual step: none escaped, told by a parallel scan.
    if (parallel_max(n, 0.0,
                     [&](std::size_t i) { return removable(i) && outside(i) ? 1.0 : 0.0; }) == 0)
        return;
    std::size_t first = 0;  // the first escaped particle
    while (!(removable(first) && outside(first))) ++first;
    std::vector<std::uint32_t> kept;
    kept.reserve(n);
    std::size_t candidates = 0;
    for (std::size_t i = 0; i < n; ++i) {
        candidates += removable(i);
        if (i >= first && removable(i) && outside(i))
            ++removed_particles_;
        else
            kept.push_back(static_cast<std::uint32_t>(i));
    }
    // A few escaped particles are chips, a squeezed-out layer or drops; many at once are a
    // blow-up, and removing them would hide it.
    const std::size_t escaped = n - kept.size();
    if (escaped > std::max<std::size_t>(50, candidates / 20)) {
        fail(first,
             fmt::format("{} particles left the domain in one step (of {}): at ({:.4g}, "
                         "{:.4g}, {:.4g}) m",
                         escaped, candidates, x[first].x, x[first].y, x[first].z),
             "a blow-up, often two walls closing to less than a particle spacing with food "
             "between them (at a coarse resolution factor, the last moments of a bite)");
    }
    store_.select(kept);
    rebuild_requested_ = true;
    rebuild_lists();  // the lists index the particles: rebuilt before anything reads them
}

void Simulation::keep_solid_density_floor(std::span<double> density) {
    const double ratio = scene_.solid_min_density_ratio;
    if (ratio <= 0) return;
    const auto material = store_[f_.material];
    parallel_for(density.size(), [&](std::size_t i) {
        const std::int32_t m = material[i];
        if (m >= 0) density[i] = std::max(density[i], ratio * materials_[m].density);
    });
}

void Simulation::update_plasticity_and_damage(double dt) {
    const auto material = store_[f_.material];
    const auto S = store_[f_.deviatoric_stress];
    const auto eps_p = store_[f_.plastic_strain];
    const auto yield = store_[f_.yield_stress];
    const auto damage = store_[f_.damage];
    const auto active = store_[f_.active_flaws];
    const auto rho = store_[f_.density];
    const auto mass = store_[f_.mass];
    const auto id = store_[f_.id];
    parallel_for(S.size(), [&](std::size_t i) {
        const std::int32_t mi = material[i];
        if (mi < 0) return;
        const SolidMaterial& m = materials_[mi];
        if (m.plastic()) {  // eqs. 14-18 on the trial stress of the corrector
            const RadialReturn rr =
                radial_return(symmetric_part(S[i]), yield[i], m.shear_modulus, m.hardening);
            S[i] = to_mat3(rr.stress);
            eps_p[i] += rr.plastic_strain_increment;
            yield[i] = rr.yield_stress;
            if (m.tears())
                damage[i] = std::max(damage[i], ductile_damage(eps_p[i], m.failure_strain));
        }
        if (m.brittle() && damage[i] < 1) {  // eqs. 19-22 with the undamaged stress
            const double p = solid_pressure(rho[i], m.density, m.sound_speed());
            const SymTensor3 sigma = total_stress(p, symmetric_part(S[i]));
            if (largest_eigenvalue_bound(sigma) <= 0) {
                active[i] = 0;
                return;
            }
            const double strain = effective_tensile_strain(principal_values(sigma)[0],
                                                           m.bulk_modulus, m.shear_modulus);
            int total = 0;
            if (m.flaws == FlawModel::particle_threshold) {
                const ThresholdFlaws f =
                    threshold_flaws(strain, mass[i] / rho[i], m.flaw_density, m.weibull_modulus);
                active[i] = f.active;
                total = f.total;
            } else {
                const auto pid = static_cast<std::uint32_t>(id[i]);
                active[i] = flaws_.active(pid, strain);
                total = flaws_.total(pid);
            }
            damage[i] = grow_damage(damage[i], strain, m.damage_alpha(), m.weibull_modulus,
                                    active[i], total, dt);
        }
    });
}

Simulation::FragmentReport Simulation::update_derived_fields() {
    FragmentReport report;
    if (!has_solids()) return report;
    const std::size_t n = store_.size();
    const auto material = store_[f_.material];
    const auto S = store_[f_.deviatoric_stress];
    const auto pressure = store_[f_.pressure];
    const auto damage = store_[f_.damage];
    const auto vm = store_[f_.von_mises];
    const auto principal_stress = store_[f_.principal_stress];
    parallel_for(n, [&](std::size_t i) {
        if (material[i] < 0) {
            vm[i] = 0;
            principal_stress[i] = Vec3{-pressure[i], -pressure[i], -pressure[i]};
            return;
        }
        const SymTensor3 s = symmetric_part(S[i]);
        vm[i] = von_mises(s);
        const auto value =
            principal_values(damaged_stress(total_stress(pressure[i], s), damage[i]));
        principal_stress[i] = Vec3{value[2], value[1], value[0]};  // ascending
    });
    // Fragments over the current lists (built with radius support + skin, re-checked).
    std::vector<std::uint8_t> is_solid(n);
    std::vector<double> volume(n);
    const auto m = store_[f_.mass];
    const auto rho = store_[f_.density];
    for (std::size_t i = 0; i < n; ++i) {
        is_solid[i] = material[i] >= 0;
        volume[i] = m[i] / rho[i];
    }
    const FragmentInput in{store_[f_.position], store_[f_.body], damage, volume, is_solid};
    const FragmentSummary f = label_fragments(
        in, pairs_, support_, box_, static_cast<std::size_t>(scene_.fragment_min_particles),
        store_[f_.fragment]);
    report.count = f.count;
    report.largest_fraction = f.largest_fraction;
    report.dust_volume = f.dust_volume;
    report.solid_volume = f.solid_volume;
    report.volumes = f.volumes;
    return report;
}

Simulation::ParticleScan Simulation::scan_particles() const {
    const auto x = store_[f_.position];
    const auto v = store_[f_.velocity];
    const auto rho = store_[f_.density];
    const auto mu = store_[f_.viscosity];
    const auto a = store_[f_.acceleration];
    const std::size_t n = x.size();
    // One pass for all three: the lowest index of a bad particle (as the largest -i, so the
    // report does not depend on the threads) and the two maxima that set eq. 5's step.
    const auto [worst, nu, a2] = parallel_max_each<3>(
        n, {-static_cast<double>(n), 0.0, 0.0}, [&](std::size_t i) -> std::array<double, 3> {
            bool ok = is_finite(x[i]) && is_finite(v[i]) && std::isfinite(rho[i]) && rho[i] > 0;
            for (int k = 0; k < 3 && ok; ++k)
                ok = box_.periodic[k] ||
                     (x[i][k] >= scene_.domain_min[k] && x[i][k] <= scene_.domain_max[k]);
            return {ok ? -static_cast<double>(n) : -static_cast<double>(i), mu[i] / rho[i],
                    norm2(a[i])};
        });
    return {static_cast<std::size_t>(-worst), nu, a2};
}

double Simulation::next_time_step(const ParticleScan& scan) const {
    const double c = sound_speed_, h = h_, courant = scene_.courant;
    const double xi = settings_.cleary_xi;
    double dt = 1e300;
    if (store_.size() > 0 && !scene_.fluids.empty())
        dt = std::min({viscous_courant_step(h, c, xi, scan.max_kinematic_viscosity, courant),
                       viscous_diffusion_step(h, xi, scan.max_kinematic_viscosity),
                       force_step(h, std::sqrt(scan.max_acceleration2))});
    if (scene_.fluids.empty() && !has_solids()) dt = courant * h / c;
    if (has_solids()) {
        // eq. 13 at the fastest solid's longitudinal wave speed, sqrt((K + 4 G / 3) / rho0),
        // not eq. 8's c = sqrt(K / rho0): the step must resolve the fastest wave
        // (physics/solid/elastic.hpp).
        double c_solid = 0;
        for (const SolidMaterial& m : materials_) c_solid = std::max(c_solid, m.wave_speed());
        // In total Lagrangian form the inverse shape matrix K stiffens the surface particles:
        // their frequencies rise as the square root of it.
        const double k = total_lagrangian() ? total_lagrangian_.stiffness_scale() : 1.0;
        dt = std::min(dt, scene_.solid_courant * h / (c_solid * std::sqrt(k)));
    }
    if (walls_.size() > 0) dt = std::min(dt, penalty_time_step());
    // A particle pressed deep into a wall, or pinched between two faces closer than 2 r0 (a
    // gap between teeth at a coarse resolution factor), is a stiffer spring than the one the
    // fixed limit assumes: omega dt <= 1 for the stiffest (physics/wall_penalty.hpp).
    if (rates_.penalty_stiffness > 0) dt = std::min(dt, 1 / std::sqrt(rates_.penalty_stiffness));
    return dt;
}

double Simulation::penalty_time_step() const {
    // The stiffest penalty is that of the fastest material (D = strength c^2).
    PenaltyParams p = settings_.penalty;
    for (const SolidMaterial& m : materials_)
        p.strength = std::max(p.strength, settings_.penalty.strength * m.sound_speed() *
                                              m.sound_speed() / (sound_speed_ * sound_speed_));
    return bolus::penalty_time_step(p);
}

void Simulation::check_state(const ParticleScan& scan) const {
    const auto x = store_[f_.position];
    const auto v = store_[f_.velocity];
    const auto rho = store_[f_.density];
    if (scan.first_bad >= x.size()) return;
    const std::size_t i = scan.first_bad;
    if (!is_finite(x[i]) || !is_finite(v[i]) || !std::isfinite(rho[i]))
        fail(i, "its position, velocity or density is not finite (NaN or inf)",
             "an unstable time step or material parameters (check courant, sound_speed, "
             "penalty.strength)");
    if (!(rho[i] > 0))
        fail(i, fmt::format("its density became {:.4g} kg/m^3", rho[i]),
             "extreme expansion: the sound speed is too low for the flow");
    fail(i, fmt::format("it left the domain at ({:.4g}, {:.4g}, {:.4g}) m", x[i].x, x[i].y, x[i].z),
         "a leak through a wall (a wall thinner than penalty.range, a gap in a mesh, or normals "
         "facing away from the fluid: try flip_normals), a chip a fracture threw off (solids), "
         "or a domain box that is too small");
}

void Simulation::fail(std::size_t i, const std::string& what, const std::string& cause) const {
    const auto id = store_[f_.id];
    const auto body = store_[f_.body];
    throw NumericalError(
        fmt::format("at t = {:.6g} s (step {}): particle {} of body '{}': {}.\n  likely cause: {}",
                    time_, step_, id[i], bodies_[body[i]].name, what, cause));
}

double Simulation::kinetic_energy() const {
    const auto v = store_[f_.velocity];
    const auto m = store_[f_.mass];
    return parallel_sum(v.size(), [&](std::size_t i) { return 0.5 * m[i] * norm2(v[i]); });
}

double Simulation::max_speed() const {
    const auto v = store_[f_.velocity];
    return std::sqrt(parallel_max(v.size(), 0.0, [&](std::size_t i) { return norm2(v[i]); }));
}

double Simulation::elastic_energy() const {
    if (!has_solids()) return 0;
    const auto material = store_[f_.material];
    const auto S = store_[f_.deviatoric_stress];
    const auto p = store_[f_.pressure];
    const auto m = store_[f_.mass];
    const auto rho = store_[f_.density];
    return parallel_sum(material.size(), [&](std::size_t i) {
        const std::int32_t mi = material[i];
        if (mi < 0) return 0.0;
        return m[i] / rho[i] *
               elastic_energy_density(p[i], symmetric_part(S[i]), materials_[mi].bulk_modulus,
                                      materials_[mi].shear_modulus);
    });
}

Vec3 Simulation::momentum() const {
    const auto v = store_[f_.velocity];
    const auto m = store_[f_.mass];
    Vec3 total{};
    for (std::size_t i = 0; i < v.size(); ++i) total += m[i] * v[i];
    return total;
}

double Simulation::total_mass() const {
    double total = 0;
    for (double m : store_[f_.mass]) total += m;
    return total;
}

std::size_t Simulation::bytes_per_particle() const {
    // Everything held per particle: the fields, the step's scratch, the pair pass's workspace
    // and the neighbour lists (their capacities, as allocated).
    const std::size_t n = std::max<std::size_t>(store_.size(), 1);
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    std::size_t scratch = bytes(half_position_) + bytes(half_velocity_) + bytes(half_density_) +
                          bytes(half_pressure_) + bytes(position_at_build_) +
                          bytes(stray_at_build_) + bytes(xsph_drift_) + bytes(workspace_.state) +
                          bytes(workspace_.solid) + bytes(half_stress_);
    for (const auto& a : workspace_.sums)
        scratch += bytes(a.sum) + bytes(a.drift) + bytes(a.velocity_gradient);
    return store_.bytes_per_particle() + (scratch + pairs_.bytes() + wall_pairs_.bytes() +
                                          bonds_within_.bytes() + bonds_across_.bytes()) /
                                             n;
}

nlohmann::json Simulation::checkpoint_state() const {
    return {{"time", time_},
            {"dt", dt_},
            {"step", step_},
            {"rebuilds", rebuilds_},
            {"wall_work", wall_work_},
            {"removed_particles", removed_particles_},
            {"artificial_viscosity_heat", artificial_viscosity_heat_}};
}

void Simulation::restore(const nlohmann::json& state) {
    time_ = state.at("time").get<double>();
    dt_ = state.at("dt").get<double>();
    step_ = state.at("step").get<long long>();
    rebuilds_ = state.at("rebuilds").get<std::size_t>();
    if (state.contains("wall_work")) wall_work_ = state.at("wall_work").get<std::vector<double>>();
    if (state.contains("removed_particles"))
        removed_particles_ = state.at("removed_particles").get<std::size_t>();
    if (state.contains("artificial_viscosity_heat"))
        artificial_viscosity_heat_ = state.at("artificial_viscosity_heat").get<double>();
    walls_.move_all_vertices(time_);
    rebuild_requested_ = true;
    if (total_lagrangian())  // the bonds of the reference positions, as at the start
        total_lagrangian_.build_bonds(
            total_lagrangian_view(store_[f_.position], store_[f_.velocity], store_[f_.density],
                                  store_[f_.pressure], store_[f_.deviatoric_stress]),
            total_lagrangian_settings_);
}

TotalLagrangianView Simulation::total_lagrangian_view(std::span<const Vec3> x,
                                                      std::span<const Vec3> v,
                                                      std::span<const double> rho,
                                                      std::span<const double> pressure,
                                                      std::span<const Mat3> stress) const {
    TotalLagrangianView view{x,
                             v,
                             store_[f_.reference_position],
                             rho,
                             pressure,
                             store_[f_.mass],
                             store_[f_.rest_density],
                             store_[f_.damage],
                             stress,
                             store_[f_.material],
                             store_[f_.id],
                             store_[f_.body],
                             {}};
    for (const SolidMaterial& m : materials_)
        view.materials.push_back({m.youngs_modulus(), m.sound_speed()});
    return view;
}

}  // namespace bolus
