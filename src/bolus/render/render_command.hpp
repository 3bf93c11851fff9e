// `bolus render`: PNG pictures of a run's frame or of a scene at t = 0.
//
//   bolus render RUN_DIR [--time T] [--field NAME] [--views front,side,top] [--out DIR]
//                [--size WxH] [--range MIN,MAX] [--map viridis|coolwarm] [--box ...] [--cut ...]
//   bolus render SCENE   (a scene file or built-in name, as `bolus run` takes it)
//
// A run folder is one with run.pvd; anything else is read as a scene, built as `bolus run`
// would build it and drawn before its first step. Writes `<stem>_<view>.png`, where the stem
// is `frame<NNNNNN>_<field>` for a run and `<scene>_t0_<field>` for a scene, and prints each
// path written.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bolus/render/render_views.hpp"

namespace bolus {

struct RenderCommandArgs {
    std::string target;          // a run folder (with run.pvd), a scene file or a built-in name
    std::optional<double> time;  // s; a run's frame nearest it (default: the last frame)
    std::string field;           // default: von_mises where present, else speed
    std::string views = "front,side,top";
    std::filesystem::path out;  // default: RUN_DIR/images, or out/<scene>/images
    std::string size = "800x600";
    std::string range;  // "MIN,MAX"; default: the field's own minimum and maximum
    std::string map = "viridis";
    std::string box;  // "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX", m: fixed framing
    std::string cut;  // "AXIS=MIN,MAX", e.g. "y=-0.001,0.001": a section
    bool walls_hide_particles = false;
    std::vector<std::string> overrides;  // a scene's --set key=value
};

// The options the arguments ask for. Throws InputError naming the argument that is wrong.
RenderOptions parse_render_options(const RenderCommandArgs& args);

// Runs the command; returns the exit code (0). Throws InputError for bad arguments, a missing
// run folder or scene, or an unknown field (the message lists the available ones).
int run_render_command(const RenderCommandArgs& args);

}  // namespace bolus
