// From a scene's [mouth] and food regions to walls and meshes a simulation can run.
//
// expand_mouth builds the procedural mouth (mouth.hpp) with the scene's parameter overrides,
// replaces the parts the scene brings its own meshes for, and appends one wall per part: the
// upper parts fixed, the parts that move with the mandible carried by the jaw's motion (a bite
// about the hinge axis, a chewing cycle or keyframes; motion/mouth_motions.hpp), their torque
// taken about the jaw joint (the hinge axis' midpoint), the tongue skinned to its four joints
// when it stirs. Food regions (`shape = "food"`) get their mesh (foods.hpp), turned, and placed
// at their site with the jaw as it is at t = 0. A scene without [mouth] passes through
// unchanged, except that food regions at site "none" get their meshes.
#pragma once

#include "bolus/scene/scene_config.hpp"

namespace bolus {

// Throws InputError naming the scene file and the key for a food site without a mouth, an
// unknown part or food, a bad parameter override, or a replacement mesh that cannot be read.
SceneConfig expand_mouth(SceneConfig scene);

}  // namespace bolus
