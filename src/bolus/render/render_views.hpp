// Pictures of a scene or of one frame of a run: front, side and top views (render/rasterizer.hpp
// for the axes) of the walls and of the particles coloured by a field, with a colour bar, a
// title line (scene, time) and a caption saying which way the view looks.
//
// Walls are drawn first, then particles over them: the food is always in sight, even inside a
// closed tank or behind the platen (RenderOptions::walls_hide_particles puts the walls' depth
// back in play). Walls are drawn cut away: the faces whose outer side faces the viewer are
// skipped, so one looks into a closed wall, a tank or a curved shell from its open side (the
// outer side is told by the volume the wall encloses about its centroid; a flat sheet has
// none and is drawn from both sides). Colours by field: a scalar as it is, a vector or tensor by
// its magnitude, `speed` = |velocity|, `NAME.x` (.y, .z; .xx ... .zz for a tensor) one component.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/box.hpp"
#include "bolus/render/colour_map.hpp"
#include "bolus/render/image.hpp"
#include "bolus/render/rasterizer.hpp"
#include "bolus/render/vtk_reader.hpp"

namespace bolus {

class Simulation;

struct RenderMesh {
    std::string name;
    std::vector<Vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

struct RenderInput {
    std::string title;  // the first line of every picture, e.g. "gummy-squeeze  t = 0.002 s"
    std::vector<RenderMesh> meshes;
    std::vector<Vec3> positions;
    std::vector<double> values;  // one per position (or empty: no colour bar)
    std::string field;           // what `values` are, for the colour bar
    double particle_radius = 0;  // m, half the particle spacing
    double time = 0;             // s
    int frame = -1;              // the frame's number in its run; -1 for a live scene
};

// Only what lies in min <= coordinate[axis] <= max is drawn (a section): particles whose
// centre is inside, triangles that reach into the slab.
struct Slab {
    int axis = 1;  // 0 x, 1 y, 2 z
    double min = 0, max = 0;
};

struct RenderOptions {
    std::vector<View> views = {View::front, View::side, View::top};
    int width = 800, height = 600;  // pixels
    ColourMap colour_map = ColourMap::viridis;
    std::optional<ValueRange> range;  // none: the values' own (finite) minimum and maximum
    std::optional<Box> framing;       // none: fitted to what is drawn; give one box to every
                                      // frame of a run to keep its framing
    std::optional<Slab> cut;
    bool walls_hide_particles = false;
};

// The bounding box of the positions and every mesh vertex (after the cut, if any); a zero
// box at the origin when there is nothing.
Box render_bounds(const RenderInput& input, const std::optional<Slab>& cut = std::nullopt);

// The smallest and largest finite value ({0, 1} when there is none).
ValueRange finite_range(std::span<const double> values);

// One view as a picture.
Image render_view(const RenderInput& input, const RenderOptions& options, View view);

// Writes `<stem>_<view>.png` into out_dir (created if needed) for every view of `options`;
// returns the paths written, in the order of options.views.
std::vector<std::filesystem::path> render_views(const RenderInput& input,
                                                const RenderOptions& options,
                                                const std::filesystem::path& out_dir,
                                                const std::string& stem);

// The values of `field` per particle from named point arrays (a frame's or a live store's):
// a scalar as is; a 3- or 9-component array by its magnitude (Euclidean, Frobenius);
// `speed` = |velocity|; `NAME.x`, `.y`, `.z` (vectors) or `.xx` ... `.zz` (tensors, row-major)
// one component. An empty `field` takes the default: von_mises where present, else speed.
// `resolved` receives the field's name. Throws InputError naming `where` and listing the
// available fields for an unknown one.
std::vector<double> field_values(const std::vector<VtkArray>& arrays, const std::string& field,
                                 const std::string& where, std::string* resolved = nullptr);

// The names field_values accepts for these arrays (components not listed), sorted.
std::vector<std::string> available_fields(const std::vector<VtkArray>& arrays);

// One frame of the run in `run_dir` (its run.pvd): the frame nearest `time` (the last one when
// none), its particles coloured by `field` and every wall at that time. The particle radius is
// half the spacing, cbrt(mass / density) of the median particle. Throws InputError for a
// folder without run.pvd, a collection without frames, an unreadable frame or an unknown field.
RenderInput load_run_frame(const std::filesystem::path& run_dir, std::optional<double> time,
                           const std::string& field);

// The same from a live simulation: its particles (every output field of the store), its walls
// at their current vertices, radius half the scene's spacing. Derived solid fields (von_mises,
// principal_stress, fragment) are as last computed: call sim.update_derived_fields() first.
RenderInput scene_render_input(const Simulation& sim, const std::string& field);

}  // namespace bolus
