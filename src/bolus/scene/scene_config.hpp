// SceneConfig: a scene as typed values, after the scene file has been read and validated.
// Every value here is declared once, with its default, unit, range and a sentence, in
// scene/scene_schema.cpp; docs/scene-reference.md is generated from those declarations.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/triangle_mesh.hpp"
#include "bolus/kernels/kernel.hpp"
#include "bolus/physics/solid/artificial_stress.hpp"
#include "bolus/physics/solid/artificial_viscosity.hpp"
#include "bolus/physics/solid/material.hpp"

namespace bolus {

// A time profile of one scalar (an angle in radians or a displacement in m).
struct ProfileConfig {
    enum class Kind { constant, ramp, sinusoid, keyframes };
    Kind kind = Kind::constant;
    double value = 0;         // constant: the value; ramp: value at start_time
    double rate = 0;          // ramp: d(value)/dt between start_time and end_time
    double start_time = 0;    // ramp
    double end_time = 1e300;  // ramp: holds its last value after end_time
    double amplitude = 0;     // sinusoid: value + amplitude * sin(2 pi (t / period) + phase)
    double period = 1;        // sinusoid, s
    double phase = 0;         // sinusoid, radians
    std::string csv_file;     // keyframes: CSV path (resolved against the scene file's folder)
    std::string csv_column;   // keyframes: the column holding this profile's values
    double csv_scale = 1;     // keyframes: SI value per CSV value (pi/180 for an angle in degrees)
    std::vector<double> key_times, key_values;  // keyframes, loaded from the CSV
};

// Rigid motion in 6 degrees of freedom: x(t) = R(angle(t), axis) (x0 - pivot) + pivot + d(t).
struct MotionConfig {
    Vec3 pivot{0, 0, 0};
    Vec3 axis{0, 0, 1};
    ProfileConfig angle;                       // radians
    std::array<ProfileConfig, 3> translation;  // m, along x, y, z
    bool moving() const;
};

// A deforming wall (a tongue): linear blend skinning to a chain of spherical joints
// (motion/skinning.hpp). Joint k rotates the part of the chain beyond it about its rest
// position by R_k = Rz(angle_z) Ry(angle_y) Rx(angle_x), about the scene's fixed axes.
struct SkinConfig {
    std::vector<Vec3> joints;  // rest positions, root first; bone k runs from joint k to k+1
    Vec3 tip{0, 0, 0};         // where the last bone ends
    std::vector<std::array<ProfileConfig, 3>> angles;  // per joint, about x, y, z (radians)
    double weight_power = 4;  // w_k ~ 1 / distance to bone k ^ power, normalised
    bool enabled() const { return !joints.empty(); }
};

// A closed region: a primitive, or a closed triangle mesh.
struct ShapeConfig {
    enum class Kind { box, sphere, cylinder, ellipsoid, torus, mesh, food };
    Kind kind = Kind::box;
    Vec3 min{0, 0, 0}, max{0, 0, 0};  // box
    Vec3 center{0, 0, 0};             // sphere, cylinder (centre of the axis), ellipsoid, torus
    Vec3 axis{0, 0, 1};               // cylinder, torus
    double radius = 0;                // sphere, cylinder; torus: major radius
    double minor_radius = 0;          // torus: tube radius
    double length = 0;                // cylinder
    double inner_radius = 0;          // cylinder: hollow within this radius (a tube, a ring)
    Vec3 radii{0, 0, 0};              // ellipsoid semi-axes
    // mesh
    std::string mesh_file;  // resolved path
    double mesh_scale = 1;  // metres per mesh unit (1 for "m", 0.001 for "mm")
    Vec3 mesh_translate{0, 0, 0};
    // food: one of the model foods (anatomy/foods.hpp), placed in the mouth at `food_site`
    // ("none": centred at food_offset), turned by food_rotate_deg (about x, then y, then z)
    std::string food, food_site = "none";
    Vec3 food_offset{0, 0, 0};
    Vec3 food_rotate_deg{0, 0, 0};
    double food_volume = 0;      // m^3; 0: the paper's
    double food_clearance = -1;  // m above the tooth; < 0: one spacing
    // A mesh made at run time (a placed food): used instead of mesh_file when set.
    std::shared_ptr<const TriangleMesh> generated_mesh;
};

struct FluidConfig {
    std::string name = "fluid";
    double density = 1000;    // rho0, kg/m^3
    double viscosity = 1e-3;  // mu, Pa s
    double gamma = 7;         // Tait exponent
    ShapeConfig region;       // filled on the lattice at the scene's spacing
    Vec3 initial_velocity{0, 0, 0};
    bool hydrostatic_start = true;  // initial density from p = rho0 g (H - z)
};

// A part of a solid body made of another material (a layer, a core, an inclusion).
struct InclusionConfig {
    std::string material;
    ShapeConfig region;
};

// Particles of a solid held to a constant velocity (0: fixed), as in a grip or a clamp.
struct ClampConfig {
    ShapeConfig region;
    Vec3 velocity{0, 0, 0};
};

// A solid body: a region filled on the lattice, of one material except where an inclusion
// says otherwise; particles inside a clamp region are held fixed or moved at its velocity.
struct SolidConfig {
    std::string name = "solid";
    std::string material;  // a SolidMaterial's name
    ShapeConfig region;
    Vec3 initial_velocity{0, 0, 0};
    // Initial velocity v0 + omega x (x - centre) when angular_velocity is not zero (rad/s).
    Vec3 angular_velocity{0, 0, 0};
    Vec3 rotation_center{0, 0, 0};
    std::uint64_t seed = 1;  // flaw placement of brittle materials
    std::vector<InclusionConfig> inclusions;
    std::vector<ClampConfig> clamps;
};

// An axis-aligned box over which probes.csv reports solid statistics.
struct ProbeRegionConfig {
    std::string name;
    Vec3 min, max;
    std::string around;  // a solid's name: min and max are offsets from its centroid at t = 0
};

// A wall body: a triangle mesh (from a file or a primitive box), sampled at about the particle
// spacing, moving rigidly.
struct WallConfig {
    std::string name = "wall";
    enum class Source { mesh, box, generated };
    Source source = Source::box;
    std::string mesh_file;
    double mesh_scale = 1;  // metres per mesh unit
    Vec3 mesh_translate{0, 0, 0};
    std::shared_ptr<const TriangleMesh> generated_mesh;  // Source::generated (the mouth's parts)
    Vec3 box_min{0, 0, 0}, box_max{0, 0, 0};
    std::vector<std::string> box_open_faces;  // any of "-x","+x","-y","+y","-z","+z"
    bool flip_normals = false;                // the fluid side is where the normals point
    MotionConfig motion;
    SkinConfig skin;             // a deforming wall: skinned to joints (before `motion`)
    Vec3 torque_point{0, 0, 0};  // torque of the reaction is taken about this point
    // The body's point (at rest) whose velocity gives the work the body does, W = int F . v dt
    // (a tooth node central to the contact); none: no work is reported.
    std::optional<Vec3> work_point;
};

// [mouth]: the procedural mouth (anatomy/mouth.hpp), or parts of it replaced by the user's
// meshes, and its motions (motion/mouth_motions.hpp). Expanded into walls when the simulation
// is built (anatomy/mouth_scene.hpp).
struct MouthPartMesh {
    std::string part;  // a part name (anatomy/mouth.hpp)
    std::string mesh_file;
    double mesh_scale = 1;     // metres per mesh unit
    Vec3 rotate_deg{0, 0, 0};  // about x, then y, then z, through the origin, after scaling
    Vec3 translate{0, 0, 0};   // m, last
};

struct MouthConfig {
    bool enabled = false;
    std::vector<std::string> parts;       // the parts that become walls
    std::vector<std::string> parameters;  // "name=value" overrides of MouthParameters
    double gape_deg = 8;                  // the jaw's opening at t = 0 (bite, still)
    enum class Jaw { still, bite, chew, keyframes };
    Jaw jaw = Jaw::still;
    double bite_duration = 0.8;  // s
    // A food placed at a site starts moving with the jaw (its rigid velocity there at t = 0).
    bool food_moves_with_jaw = false;
    double chew_vertical = 4e-3, chew_anteroposterior = 1.5e-3, chew_mediolateral = 0.5e-3;
    double chew_period = 1;    // s
    double chew_stop_gap = 0;  // m, short of occlusion at each closure
    std::string jaw_file;      // keyframes: CSV with time, opening_deg, x_mm, y_mm, z_mm
    std::optional<Vec3> hinge_point, hinge_axis;  // override the procedural jaw joint
    enum class Tongue { still, stir };
    Tongue tongue = Tongue::still;
    double tongue_start = 0, tongue_duration = 1.6;  // s
    std::vector<MouthPartMesh> replacements;
};

// [[variant]]: one run of `bolus sweep`, the scene with these `--set` overrides.
struct VariantConfig {
    std::string name;
    std::vector<std::string> overrides;  // "key=value", as `bolus run --set` takes them
};

struct SceneConfig {
    std::string name;
    std::string description;
    std::string source_file;    // the scene file, or "builtin:<name>"
    std::string resolved_json;  // the validated scene, every default filled in, as JSON

    // [simulation]
    double end_time = 1;            // s
    double output_interval = 0.05;  // s between VTU frames (each with a probe row)
    double probe_interval = 0;      // s between probe rows; 0: output_interval
    double spacing = 0.01;          // dx, m: the lattice spacing of the fill
    double h_over_dx = 1.3;         // smoothing length ratio
    KernelKind kernel = KernelKind::cubic_spline;
    Vec3 gravity{0, 0, -9.81};
    double max_speed = 1;               // V_max, m/s: c = 10 V_max (eq. 4)
    std::optional<double> sound_speed;  // overrides 10 V_max
    double courant = 0.5;               // eq. 5's factor
    // eq. 2's xi; unset: exact for a shear flow of the fill (physics/viscous_normalisation.hpp)
    std::optional<double> cleary_xi;
    bool wall_half_space_viscosity = true;  // wall samples' viscous weight by normal distance
    // The neighbour-list skin, a fraction of the support; unset: 0.05 for solids alone, 0.1
    // with fluid (Simulation::Simulation).
    std::optional<double> skin;
    Vec3 domain_min{-1, -1, -1}, domain_max{1, 1, 1};   // a particle outside is a failure
    std::array<bool, 3> periodic{false, false, false};  // periodic along x, y, z (domain box)
    Vec3 body_force{0, 0, 0};      // extra acceleration on every particle (e.g. Poiseuille drive)
    double min_time_step = 1e-12;  // a smaller step is a collapse and stops the run
    // options beyond the paper, all off by default
    double density_diffusion = 0;  // delta-SPH coefficient (Molteni & Colagrossi 2009); 0 off
    double xsph = 0;               // XSPH epsilon (Monaghan 1989); 0 off
    double fluid_artificial_viscosity = 0;  // Monaghan alpha for fluid pairs (1992); 0 off
    double settle_time = 0;                 // s: velocities relax to rest before this time; 0 off
    bool remove_escaped_fluid = false;      // fluid leaving the domain: removed (true) or a failure

    // [walls.penalty] (Monaghan 1994): a(d) = D/d [(r0/d)^p1 - (r0/d)^p2] n
    double penalty_strength = 0.02;  // D as a fraction of c^2 (see physics/wall_penalty.hpp)
    double penalty_range = 0.5;      // r0 as a fraction of dx: the lattice sits dx/2 from walls
    int penalty_p1 = 12, penalty_p2 = 4;

    // [solid_numerics]
    ArtificialViscosity artificial_viscosity{};
    ArtificialStress artificial_stress{};
    double solid_courant = 0.5;            // eq. 13's factor
    bool gradient_correction = true;       // the velocity gradient made exact for linear fields
    bool tension_free_separation = false;  // opening gaps relieve, never pull (rates.hpp)
    bool shepard_stress = false;           // bonded pairs' stress over Shepard sums (rates.hpp)
    bool torque_free_stress = false;       // no net torque from a stress (torque_free_stress.hpp)
    double solid_xsph = 0;                 // XSPH epsilon over bonded solid pairs; 0 off
    bool total_lagrangian = false;       // bonded pairs over the t = 0 bonds (total_lagrangian.hpp)
    double hourglass = 0.1;              // Ganzenmueller's alpha, with total_lagrangian
    bool wall_viscosity = true;          // solid-wall pairs in the artificial viscosity (paper)
    bool wall_viscosity_normal = false;  // ... on the samples' normals alone (beyond the paper)
    double solid_min_density_ratio = 0.5;  // solid densities kept above this times rho0; 0 off
    int fragment_min_particles = 5;

    // [output]
    int checkpoint_every_steps = 0;        // 0: not by step count
    double checkpoint_every_minutes = 10;  // 0: not by wall time

    std::vector<FluidConfig> fluids;
    std::vector<SolidMaterial> materials;
    std::vector<SolidConfig> solids;
    std::vector<ProbeRegionConfig> probe_regions;
    std::vector<WallConfig> walls;
    MouthConfig mouth;
    std::vector<VariantConfig> variants;
};

}  // namespace bolus
