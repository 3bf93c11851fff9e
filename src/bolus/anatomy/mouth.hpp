// The procedural adult-male mouth: two dental arches of closed crown meshes, gums, hard palate,
// cheeks, floor of the mouth and tongue, with the jaw joint (issue 4, part 1).
//
// Frame (the project's): metres; +x the subject's right, +y anterior, +z superior; origin at the
// upper incisal point (mesial contact of 11 and 21 at their incisal edges). The occlusal plane is
// z = 0 (flat: no curve of Spee or Wilson). Every part is built in the closed position: the
// upper crowns lie in z >= 0 with their incisal edges and cusp tips on z = 0, the lower crowns in
// z <= -occlusal_gap with theirs on that plane; the whole mandible (lower teeth, gum, floor and
// tongue) then moves back by the overjet, each lower incisor and canine rises on its own up to the
// overbite, behind the upper incisors (they close like scissor blades, not edge to edge), and each
// lower premolar and molar rises until it is occlusal_gap from the upper teeth (its cusps into the
// upper fossae). No rise makes two crowns interpenetrate.
// The upper jaw is fixed; the mandible (lower teeth, lower gum, floor and tongue: the floor of
// the mouth hangs from the mandible and the tongue rests on it) rotates about the hinge axis
// through the two condyles (jaw_pose).
//
// The models, each in its own file with its sources:
//   dental_arch.cpp      arch curve fitted to the arch widths, teeth placed by their widths
//   teeth.cpp            crowns as signed-distance solids (incisor wedge, canine cusp,
//                        two-cusp premolar, four-cusp molar)
//   soft_tissue.cpp      gums, palate, cheeks, floor, tongue
//   mouth_parameters.cpp defaults with their sources, validation, --set
//   mouth.cpp            build_mouth, parts, jaw joint (Bonwill triangle, Balkwill angle)
//   mesh_distance.cpp    min_distance, meshes_intersect
//   food_placement.cpp   place_food
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/triangle_mesh.hpp"
#include "bolus/motion/rigid_motion.hpp"

namespace bolus {

// Crown dimensions of one tooth type, metres.
struct CrownSize {
    double mesiodistal = 0;   // width along the arch at the contact areas
    double buccolingual = 0;  // labio-/bucco-lingual diameter
    double height = 0;        // crown length, cervical line to incisal edge or cusp tip
};

// Tooth types from the midline back: central incisor, lateral incisor, canine, first and second
// premolar, first, second and third molar (index 0..7; FDI tooth number = index + 1).
inline constexpr int kToothTypes = 8;
inline constexpr std::array<const char*, kToothTypes> kToothTypeNames{
    "central", "lateral", "canine", "pm1", "pm2", "m1", "m2", "m3"};

// Every length in metres, every angle in degrees. Defaults: an average adult male; the sources
// are in mouth_parameters.cpp. The widths are those of the arch curve, which runs through the
// incisal edges, the canine cusp tips and the central fossae of the posterior teeth.
struct MouthParameters {
    double upper_canine_width = 35.0e-3;  // between the cusp tips of 13 and 23
    double upper_molar_width = 47.0e-3;   // between the central fossae of 16 and 26
    double lower_canine_width = 26.5e-3;  // between the cusp tips of 33 and 43
    double lower_molar_width = 42.0e-3;   // between the central fossae of 36 and 46
    int teeth_per_arch = 14;              // 14 (no third molars) or 16
    std::array<CrownSize, kToothTypes> upper_crowns{{{8.5e-3, 7.0e-3, 10.5e-3},
                                                     {6.5e-3, 6.0e-3, 9.0e-3},
                                                     {7.5e-3, 8.0e-3, 10.0e-3},
                                                     {7.0e-3, 9.0e-3, 8.5e-3},
                                                     {6.5e-3, 9.0e-3, 8.5e-3},
                                                     {10.0e-3, 11.0e-3, 7.5e-3},
                                                     {9.0e-3, 11.0e-3, 7.0e-3},
                                                     {8.5e-3, 10.0e-3, 6.5e-3}}};
    std::array<CrownSize, kToothTypes> lower_crowns{{{5.0e-3, 6.0e-3, 9.0e-3},
                                                     {5.5e-3, 6.5e-3, 9.5e-3},
                                                     {7.0e-3, 7.5e-3, 11.0e-3},
                                                     {7.0e-3, 7.5e-3, 8.5e-3},
                                                     {7.0e-3, 8.0e-3, 8.0e-3},
                                                     {11.0e-3, 10.5e-3, 7.5e-3},
                                                     {10.5e-3, 10.0e-3, 7.0e-3},
                                                     {10.0e-3, 9.5e-3, 7.0e-3}}};
    double root_stump = 3.0e-3;         // crown continued past the cervical line into the gum
    double interproximal_gap = 0.1e-3;  // between neighbouring crowns at their contacts
    double occlusal_gap = 0.15e-3;      // between upper and lower occlusal planes, closed
    double overjet = 3.5e-3;   // lower incisal edges behind the upper ones, closed (horizontal)
    double overbite = 2.5e-3;  // and above them (vertical), at most: the rise stops
                               // incisal_clearance from the upper teeth
    double incisal_clearance = 1.0e-3;  // closed, lower incisors and canines to the upper crowns
    double gum_height = 12.0e-3;        // gum margin to the base of the gum solid
    double gum_cover = 1.0e-3;          // how much of each crown's cervical end the gum covers
    double gum_thickness = 1.5e-3;      // gum beyond the crowns' buccal and lingual faces
    double papilla_gap = 0.3e-3;        // interdental papilla's tip to the end of the contact area
    double palate_height = 19.0e-3;     // palatal vault above the occlusal plane, midline
    double cheek_spacing = 3.0e-3;      // cheek wall to the most buccal tooth or gum point
    double cheek_thickness = 5.0e-3;
    double floor_depth = 16.0e-3;  // top of the floor of the mouth below the lower plane
    double floor_thickness = 4.0e-3;
    double tongue_depth = 2.0e-3;      // tongue dorsum below the lower occlusal plane (< 0: above)
    double tongue_length = 46.0e-3;    // tip to the back of the modelled tongue body
    double tongue_clearance = 1.0e-3;  // tongue to the lower teeth, gum and floor at rest
    double part_gap = 0.3e-3;          // the palate-gum seam (the floor reaches under the gum)
    double bonwill_side = 100.0e-3;    // condyle to condyle and condyle to lower incisal point
    double balkwill_angle_deg = 18.0;  // Bonwill triangle to the occlusal plane
    double mesh_cell = 0.35e-3;        // marching-tetrahedra cell of the teeth
    double soft_mesh_cell = 0.7e-3;    // and of the gums, palate, floor and tongue
    double coarsen = 1.0;   // then edges shorter than coarsen x cell collapse (0: raw meshes)
    double gape_deg = 8.0;  // jaw opening of the rest pose
};

// Throws InputError naming the first parameter out of range and its valid range.
void validate(const MouthParameters& params);

// One `name=value` override (SI units: metres, degrees); the names are those of the fields,
// crowns as upper_<type>_<mesiodistal|buccolingual|height>, e.g. upper_m1_mesiodistal=0.0105.
// Throws InputError for an unknown name (listing the valid ones) or an unreadable value.
void set_mouth_parameter(MouthParameters& params, std::string_view assignment);

// Every scalar parameter as (name, value, unit) in declaration order, for output.
struct ParameterValue {
    std::string name;
    double value;
    std::string unit;
};
std::vector<ParameterValue> parameter_values(const MouthParameters& params);

struct Tooth {
    std::string name;  // FDI: 11..18 upper right, 21..28 upper left, 31..38 lower left, 41..48
    bool upper = true;
    TriangleMesh mesh;
    Vec3 occlusal_centre;      // centre of the crown on its occlusal plane
    Vec3 incisal_or_cusp_tip;  // incisal edge midpoint, canine cusp, (mesio)buccal cusp tip
    Vec3 mesiodistal_axis;     // unit, horizontal, from mesial to distal
};

struct Mouth {
    std::vector<Tooth> teeth;  // upper right, upper left, lower left, lower right; mesial first
    TriangleMesh upper_gum, lower_gum, palate, cheek_right, cheek_left, floor, tongue;
    std::array<Vec3, 4> tongue_joints;  // midline skeleton, back to tip
    Vec3 condyle_right, condyle_left;
    Vec3 lower_incisal_point;  // midline, on the lower central incisors' edges, closed
    MouthParameters params;

    Vec3 hinge_axis_point() const { return 0.5 * (condyle_right + condyle_left); }
    Vec3 hinge_axis() const { return normalized(condyle_right - condyle_left); }  // +x
    // The tooth with this FDI name; throws InputError when there is none.
    const Tooth& tooth(std::string_view name) const;
};

Mouth build_mouth(const MouthParameters& params);

enum class Part { upper_teeth, lower_teeth, upper_gum, lower_gum, palate, cheeks, floor, tongue };
inline constexpr std::array<Part, 8> kAllParts{
    Part::upper_teeth, Part::lower_teeth, Part::upper_gum, Part::lower_gum,
    Part::palate,      Part::cheeks,      Part::floor,     Part::tongue};
std::string part_name(Part part);        // "upper_teeth", ...
Part parse_part(std::string_view name);  // InputError listing the names; - for _ is fine
// Does the part move with the mandible? Lower teeth, lower gum, floor and tongue do.
bool moves_with_jaw(Part part);

// The part's meshes appended into one (the teeth and the two cheeks stay separate closed shells).
TriangleMesh merged(const Mouth& mouth, Part part);

// The pose of the mandible opened by `opening_deg` about the hinge axis (positive: the incisors
// go down and back). Apply it to the parts for which moves_with_jaw is true.
Pose jaw_pose(const Mouth& mouth, double opening_deg);

// `mesh` with every vertex moved by `pose`.
TriangleMesh posed(const TriangleMesh& mesh, const Pose& pose);

}  // namespace bolus
