// `bolus anatomy`: build the procedural mouth and write every part for viewing and for scenes.
//
// DIR/teeth/tooth_NN.{stl,obj}   each tooth (FDI name), closed
// DIR/PART.{stl,obj}             the merged parts (upper_teeth, lower_teeth, upper_gum,
//                                lower_gum, palate, cheeks, floor, tongue), plus cheek_right/left
// DIR/anatomy.json               parameters, tooth landmarks, hinge axis, condyles, tongue joints,
//                                parts and their triangle counts; metres, the project's frame
// DIR/dimensions.txt             the table anatomy_table prints
// Everything is in the closed position; the lower parts (moves_with_jaw) open by jaw_pose.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bolus/anatomy/mouth.hpp"

namespace bolus {

void write_anatomy(const Mouth& mouth, const std::filesystem::path& dir);

// A plain-text table of the dimensions: arch widths and depth measured on the built teeth, crown
// sizes, jaw joint, incisal opening at the gape, triangle counts.
std::string anatomy_table(const Mouth& mouth);

// The command: parameters from the defaults and `overrides` (name=value, see
// set_mouth_parameter), build, write into `dir`, print the table unless quiet.
void run_anatomy_command(const std::filesystem::path& dir,
                         const std::vector<std::string>& overrides, bool quiet);

}  // namespace bolus
