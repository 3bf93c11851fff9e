#include "bolus/sim/runner.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bolus/analysis/solid_statistics.hpp"
#include "bolus/core/error.hpp"
#include "bolus/core/file_io.hpp"
#include "bolus/core/parallel.hpp"
#include "bolus/core/stop_signals.hpp"
#include "bolus/output/checkpoint.hpp"
#include "bolus/output/probe_table.hpp"
#include "bolus/output/summary.hpp"
#include "bolus/output/vtk_writer.hpp"
#include "bolus/scene/builtin_scenes.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/simulation.hpp"

namespace bolus {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);  // so a signal handler may set it

extern "C" void on_stop_signal(int) {
    request_stop();
}

// The groups whose solid statistics probes.csv reports: each solid body, then each region.
std::vector<StatGroup> stat_groups(const Simulation& sim) {
    std::vector<StatGroup> groups;
    const auto& bodies = sim.bodies();
    for (std::size_t b = 0; b < bodies.size(); ++b)
        if (bodies[b].solid()) groups.push_back({bodies[b].name, static_cast<std::int32_t>(b)});
    for (const auto& r : sim.scene().probe_regions) {
        StatGroup g{r.name};
        g.has_box = true;
        g.box_min = r.min;
        g.box_max = r.max;
        for (const auto& b : bodies)
            if (!r.around.empty() && b.name == r.around) {
                g.box_min += b.initial_centroid;
                g.box_max += b.initial_centroid;
            }
        groups.push_back(g);
    }
    return groups;
}

std::vector<std::string> probe_columns(const Simulation& sim) {
    std::vector<std::string> c = {"time",           "dt",        "step",
                                  "kinetic_energy", "max_speed", "total_mass"};
    for (std::size_t b = 0; b < sim.walls().bodies().size(); ++b) {
        const std::string& name = sim.walls().bodies()[b].name;
        for (const char* q :
             {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "contact_area", "contact_pressure"})
            c.push_back(name + "_" + q);
        if (sim.scene().walls[b].work_point) c.push_back(name + "_work");
    }
    for (const auto& body : sim.bodies())
        if (!body.solid())
            for (const char* q : {"speed_mean", "speed_max"}) c.push_back(body.name + "_" + q);
    if (!sim.has_solids() && sim.scene().remove_escaped_fluid) c.push_back("removed_particles");
    if (sim.has_solids()) {
        for (const char* q : {"elastic_energy", "artificial_viscosity_heat", "momentum_x",
                              "momentum_y", "momentum_z", "fragments", "largest_fragment_fraction",
                              "dust_volume", "removed_particles"})
            c.push_back(q);
        for (const auto& clamp : sim.clamps())
            for (const char* q : {"Fx", "Fy", "Fz"}) c.push_back(clamp.name + "_" + q);
        for (const StatGroup& g : stat_groups(sim))
            for (const char* q : {"von_mises_mean", "von_mises_max", "plastic_strain_mean",
                                  "plastic_strain_max", "damage_mean", "damage_max"})
                c.push_back(g.name + "_" + q);
    }
    return c;
}

// Also fills the derived solid fields (von Mises, principal stresses, fragments) that the
// frame written with this row shows.
std::vector<double> probe_row(Simulation& sim) {
    std::vector<double> row = {
        sim.time(),           sim.time_step(), static_cast<double>(sim.step_count()),
        sim.kinetic_energy(), sim.max_speed(), sim.total_mass()};
    const double dx = sim.scene().spacing;
    for (std::size_t b = 0; b < sim.walls().bodies().size(); ++b) {
        const Vec3 f = sim.wall_force()[b], t = sim.wall_torque()[b];
        // Each touching particle stands for a patch dx^2 of the contact.
        const double area = sim.wall_contacts()[b] * dx * dx;
        const double pressure = area > 0 ? sim.wall_contact_force()[b] / area : 0.0;
        row.insert(row.end(), {f.x, f.y, f.z, t.x, t.y, t.z, area, pressure});
        if (sim.scene().walls[b].work_point) row.push_back(sim.wall_work()[b]);
    }
    {
        const auto& bodies = sim.bodies();
        std::vector<double> sum(bodies.size(), 0), top(bodies.size(), 0), count(bodies.size(), 0);
        const auto v = sim.particles()[sim.fields().velocity];
        const auto body = sim.particles()[sim.fields().body];
        for (std::size_t i = 0; i < v.size(); ++i) {
            const double speed = norm(v[i]);
            sum[body[i]] += speed;
            top[body[i]] = std::max(top[body[i]], speed);
            count[body[i]] += 1;
        }
        for (std::size_t b = 0; b < bodies.size(); ++b)
            if (!bodies[b].solid())
                row.insert(row.end(), {count[b] > 0 ? sum[b] / count[b] : 0.0, top[b]});
    }
    if (!sim.has_solids() && sim.scene().remove_escaped_fluid)
        row.push_back(static_cast<double>(sim.removed_particles()));
    if (sim.has_solids()) {
        const Simulation::FragmentReport fr = sim.update_derived_fields();
        const Vec3 p = sim.momentum();
        row.insert(row.end(), {sim.elastic_energy(), sim.artificial_viscosity_heat(), p.x, p.y, p.z,
                               static_cast<double>(fr.count), fr.largest_fraction, fr.dust_volume,
                               static_cast<double>(sim.removed_particles())});
        for (const auto& c : sim.clamps()) row.insert(row.end(), {c.force.x, c.force.y, c.force.z});
        const ParticleStore& st = sim.particles();
        const ParticleFields& f = sim.fields();
        const std::size_t n = st.size();
        std::vector<std::uint8_t> is_solid(n);
        std::vector<double> volume(n);
        const auto material = st[f.material];
        const auto m = st[f.mass];
        const auto rho = st[f.density];
        for (std::size_t i = 0; i < n; ++i) {
            is_solid[i] = material[i] >= 0;
            volume[i] = m[i] / rho[i];
        }
        const StatInput in{st[f.position],  st[f.body],           is_solid,    volume,
                           st[f.von_mises], st[f.plastic_strain], st[f.damage]};
        for (const StatGroup& g : stat_groups(sim)) {
            const SolidStats s = solid_statistics(in, g);
            row.insert(row.end(), {s.von_mises_mean, s.von_mises_max, s.plastic_strain_mean,
                                   s.plastic_strain_max, s.damage_mean, s.damage_max});
        }
    }
    return row;
}

std::string safe_name(std::string s) {
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    return s;
}

// Everything of a run that is not the simulation: the output folder and its schedule.
class Session {
  public:
    Session(const SceneSource& source, const RunOptions& options, bool resuming)
        : source_(source),
          options_(options),
          scene_(load_scene_text(source.text, source.name, source.base_dir, source.overrides)),
          sim_(scene_),
          dir_(options.out_dir),
          pvd_(dir_ / "run.pvd"),
          probes_(dir_ / "probes.csv", probe_columns(sim_),
                  resuming ? ProbeTable::Existing::append : ProbeTable::Existing::replace) {
        end_time_ = options.end_time ? *options.end_time : scene_.end_time;
        probe_interval_ =
            scene_.probe_interval > 0 ? scene_.probe_interval : scene_.output_interval;
        make_folder(dir_ / "frames");
        make_folder(dir_ / "checkpoints");
        if (!resuming) write_run_file();
    }

    void resume() {
        const fs::path latest = latest_checkpoint();
        const nlohmann::json state = load_checkpoint(latest, sim_.particles());
        sim_.restore(state.at("simulation"));
        next_output_ = state.at("next_output").get<double>();
        next_probe_ =
            state.contains("next_probe") ? state.at("next_probe").get<double>() : next_output_;
        frame_ = state.at("frame").get<int>();
        // Frames and probe rows written after the checkpoint are written again.
        ProbeTable::truncate_after(dir_ / "probes.csv", sim_.time());
        pvd_ = PvdCollection::load(dir_ / "run.pvd");
        pvd_.truncate_after(sim_.time());
        pvd_.write();
        resumed_from_ = latest;
    }

    RunResult run() {
        const auto start = Clock::now();
        last_checkpoint_wall_ = start;
        const long long first_step = sim_.step_count();
        if (sim_.step_count() == 0 && sim_.time() == 0) write_output();
        RunResult result;
        result.particles = sim_.particles().size();
        const StopSignals signals(on_stop_signal);  // SIGINT, SIGTERM: request_stop
        try {
            while (sim_.time() < end_time_ - 1e-12 * end_time_) {
                if (options_.stop_after_steps >= 0 &&
                    sim_.step_count() - first_step >= options_.stop_after_steps)
                    break;
                if (sim_.step_count() > first_step && stop_requested.exchange(false)) {
                    result.interrupted = true;
                    break;
                }
                sim_.step();
                if (sim_.time() >= next_output_ - 1e-12)
                    write_output();
                else if (sim_.time() >= next_probe_ - 1e-12)
                    write_probe_row();
                if (checkpoint_due()) write_checkpoint();
                progress(start, false);
            }
        } catch (const NumericalError& e) {
            finish(start, first_step, result, e.what());
            throw;
        }
        result.finished = sim_.time() >= end_time_ - 1e-12 * end_time_;
        // An end time between two output times: the last state is a frame too.
        if (result.finished && sim_.step_count() > first_step &&
            last_frame_step_ != sim_.step_count())
            write_output();
        if (result.finished || result.interrupted) write_checkpoint();
        // A request that came while the run finished has nothing left to stop: it must not stop
        // the next run in this process.
        stop_requested.store(false);
        progress(start, true);
        finish(start, first_step, result, "");
        return result;
    }

  private:
    void write_run_file() const {
        const nlohmann::json run = {{"scene_text", source_.text},
                                    {"scene_name", source_.name},
                                    {"base_dir", source_.base_dir.string()},
                                    {"overrides", source_.overrides},
                                    {"end_time", end_time_}};
        write_file_atomically(dir_ / "run.json", run.dump(2));
    }

    // A probe row between frames (simulation.probe_interval).
    void write_probe_row() {
        probes_.append(probe_row(sim_));
        advance_probe_time();
    }

    void advance_probe_time() {
        while (next_probe_ <= sim_.time() + 1e-12) next_probe_ += probe_interval_;
    }

    void write_output() {
        const std::string tag = fmt::format("{:06d}", frame_);
        const std::vector<double> row = probe_row(sim_);  // first: it fills derived fields
        if (options_.write_frames) {
            const std::string particles = "frames/particles_" + tag + ".vtu";
            write_vtu(dir_ / particles, sim_.particles(), sim_.fields().position,
                      sim_.particles().size());
            pvd_.add(sim_.time(), particles, 0, "particles");
            int part = 1;
            sim_.sync_walls();
            for (const auto& w : sim_.walls().bodies()) {
                // A fixed wall is written once and shown at every frame.
                const std::string file =
                    w.moving() ? "frames/wall_" + safe_name(w.name) + "_" + tag + ".vtp"
                               : "frames/wall_" + safe_name(w.name) + ".vtp";
                if (w.moving() || frame_ == 0 || !fs::exists(dir_ / file))
                    write_vtp(dir_ / file, w.vertices, w.rest_mesh.triangles,
                              {{"velocity", w.vertex_velocity}});
                pvd_.add(sim_.time(), file, part++, w.name);
            }
            pvd_.write();
        }
        probes_.append(row);
        ++frame_;
        last_frame_step_ = sim_.step_count();
        while (next_output_ <= sim_.time() + 1e-12) next_output_ += scene_.output_interval;
        advance_probe_time();
    }

    bool checkpoint_due() const {
        const SceneConfig& s = scene_;
        if (s.checkpoint_every_steps > 0 && sim_.step_count() % s.checkpoint_every_steps == 0)
            return true;
        if (s.checkpoint_every_minutes > 0) {
            const double minutes =
                std::chrono::duration<double>(Clock::now() - last_checkpoint_wall_).count() / 60;
            if (minutes >= s.checkpoint_every_minutes) return true;
        }
        return false;
    }

    void write_checkpoint() {
        const nlohmann::json state = {{"simulation", sim_.checkpoint_state()},
                                      {"next_output", next_output_},
                                      {"next_probe", next_probe_},
                                      {"frame", frame_}};
        const fs::path file =
            dir_ / "checkpoints" / fmt::format("step_{:012d}.bin", sim_.step_count());
        save_checkpoint(file, sim_.particles(), state);
        sim_.request_rebuild();  // the resumed run starts with a rebuild: so does this one
        last_checkpoint_wall_ = Clock::now();
        // Keep the two newest.
        std::vector<fs::path> all;
        for (const auto& e : fs::directory_iterator(dir_ / "checkpoints"))
            if (e.path().extension() == ".bin") all.push_back(e.path());
        std::sort(all.begin(), all.end());
        for (std::size_t k = 0; k + 2 < all.size(); ++k) fs::remove(all[k]);
    }

    fs::path latest_checkpoint() const {
        std::vector<fs::path> all;
        if (fs::exists(dir_ / "checkpoints"))
            for (const auto& e : fs::directory_iterator(dir_ / "checkpoints"))
                if (e.path().extension() == ".bin") all.push_back(e.path());
        if (all.empty())
            throw InputError(fmt::format("{}: no checkpoint to resume from (checkpoints/ is empty)",
                                         dir_.string()));
        std::sort(all.begin(), all.end());
        return all.back();
    }

    void progress(Clock::time_point start, bool final) {
        if (options_.quiet) return;
        const auto now = Clock::now();
        if (!final && now - last_progress_ < std::chrono::seconds(1)) return;
        last_progress_ = now;
        const double wall = std::chrono::duration<double>(now - start).count();
        const double steps = static_cast<double>(sim_.step_count() - progress_first_step_);
        const double rate = wall > 0 ? steps / wall : 0;
        const double fraction = end_time_ > 0 ? sim_.time() / end_time_ : 1;
        const double sim_rate = wall > 0 ? (sim_.time() - progress_first_time_) / wall : 0;
        const double eta = sim_rate > 0 ? std::max(0.0, end_time_ - sim_.time()) / sim_rate : 0;
        fmt::print(stderr,
                   "{}t = {:.4f} s of {:.4g} ({:5.1f} %)  {:.0f} steps/s  {:.3g} particle-steps/s  "
                   "ETA {:.0f} s{}",
                   isatty(2) ? "\r" : "", sim_.time(), end_time_, 100 * fraction, rate,
                   rate * static_cast<double>(sim_.particles().size()), eta,
                   isatty(2) && !final ? "   " : "\n");
        std::fflush(stderr);
    }

    void finish(Clock::time_point start, long long first_step, RunResult& r,
                const std::string& failure) {
        r.steps = sim_.step_count() - first_step;
        r.simulated_time = sim_.time();
        r.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
        r.particle_steps_per_second =
            r.wall_seconds > 0 ? r.steps * static_cast<double>(r.particles) / r.wall_seconds : 0;
        nlohmann::json walls = nlohmann::json::array();
        for (const auto& w : sim_.walls().bodies())
            walls.push_back({{"name", w.name},
                             {"triangles", w.rest_mesh.triangles.size()},
                             {"moving", w.moving()}});
        nlohmann::json bodies = nlohmann::json::array();
        for (const auto& b : sim_.bodies()) bodies.push_back(b.name);
        // Removed particles are chips and drops; most of the run's particles gone is a
        // blow-up spread over several steps (each below the one-step limit), or the food thrown
        // out of the mouth: the run finishes, but its results after that are not the scene's.
        nlohmann::json warnings = nlohmann::json::array();
        const std::size_t removed = sim_.removed_particles();
        const std::size_t had = sim_.particles().size() + removed;
        if (removed > 0 && 2 * removed > had) {
            warnings.push_back(fmt::format(
                "{} of {} particles ({:.0f} %) left the domain and were removed "
                "(removed_particles in probes.csv shows when): a blow-up or the food thrown out "
                "of the domain; the results after that are not the scene's",
                removed, had, 100.0 * removed / had));
        }
        for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w.get<std::string>());
        const nlohmann::json summary = {
            {"bolus_version", BOLUS_VERSION},
            {"status", !failure.empty() ? "failed"
                       : r.finished     ? "finished"
                       : r.interrupted  ? "interrupted"
                                        : "stopped"},
            {"failure", failure},
            {"warnings", warnings},
            {"scene",
             {{"name", scene_.name},
              {"source", source_.name},
              {"overrides", source_.overrides},
              {"text", source_.text},
              {"resolved", scene_.resolved_json.empty()
                               ? nlohmann::json()
                               : nlohmann::json::parse(scene_.resolved_json)}}},
            {"resumed_from", resumed_from_.string()},
            {"particles", r.particles},
            {"particle_bodies", bodies},
            {"wall_bodies", walls},
            {"wall_samples", sim_.walls().size()},
            {"threads", thread_count()},
            {"smoothing_length", sim_.smoothing_length()},
            {"sound_speed", sim_.sound_speed()},
            {"cleary_xi", sim_.cleary_xi()},
            {"steps", r.steps},
            {"total_steps", sim_.step_count()},
            {"simulated_time", r.simulated_time},
            {"wall_seconds", r.wall_seconds},
            {"particle_steps_per_second", r.particle_steps_per_second},
            {"neighbour_rebuilds", sim_.neighbour_rebuilds()},
            {"list_skin", sim_.list_skin()},  // m: the scene's, or its phase's default
            {"bytes_per_particle", sim_.bytes_per_particle()},
        };
        write_summary_json(dir_ / "summary.json", summary);
    }

    SceneSource source_;
    RunOptions options_;
    SceneConfig scene_;
    Simulation sim_;
    fs::path dir_;
    PvdCollection pvd_;
    ProbeTable probes_;
    double end_time_ = 0;
    double next_output_ = 0;
    long long last_frame_step_ = -1;  // the step of the last frame this process wrote
    double next_probe_ = 0;
    double probe_interval_ = 1e300;  // set from the scene in the constructor
    int frame_ = 0;
    Clock::time_point last_checkpoint_wall_{}, last_progress_{};
    long long progress_first_step_ = 0;
    double progress_first_time_ = 0;
    fs::path resumed_from_;

    friend RunResult bolus::resume_run(const fs::path&, RunOptions);
};

}  // namespace

void request_stop() noexcept {
    stop_requested.store(true);
}

RunResult run_scene(const SceneSource& source, const RunOptions& options) {
    Session session(source, options, false);
    return session.run();
}

RunResult resume_run(const fs::path& dir, RunOptions options) {
    std::ifstream in(dir / "run.json");
    if (!in)
        throw InputError(fmt::format("{}: not a bolus run folder (no run.json)", dir.string()));
    // A missing key or a value of the wrong type is a damaged file too, named as such.
    SceneSource source;
    double end_time = 0;
    try {
        const nlohmann::json run = nlohmann::json::parse(in);
        source = {run.at("scene_text"), run.at("scene_name"), run.at("base_dir").get<std::string>(),
                  run.at("overrides").get<std::vector<std::string>>()};
        end_time = run.at("end_time").get<double>();
    } catch (const nlohmann::json::exception& e) {
        throw InputError(fmt::format("{} is damaged: {}", (dir / "run.json").string(), e.what()));
    }
    options.out_dir = dir;
    if (!options.end_time) options.end_time = end_time;
    Session session(source, options, true);
    session.resume();
    session.progress_first_step_ = session.sim_.step_count();
    session.progress_first_time_ = session.sim_.time();
    return session.run();
}

SceneSource read_scene_source(const std::string& file_or_builtin,
                              std::vector<std::string> overrides) {
    SceneSource s;
    s.overrides = std::move(overrides);
    if (fs::exists(file_or_builtin)) {
        std::ifstream in(file_or_builtin, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        s.text = text.str();
        s.name = file_or_builtin;
        s.base_dir = fs::absolute(file_or_builtin).parent_path();
        return s;
    }
    if (auto text = builtin_scene_text(file_or_builtin)) {
        s.text = std::string(*text);
        s.name = "builtin:" + file_or_builtin;
        s.base_dir = fs::current_path();
        return s;
    }
    std::string names;
    for (const auto& n : builtin_scene_names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(fmt::format("{}: no such scene file, and not a built-in scene (built-in: {})",
                                 file_or_builtin, names));
}

}  // namespace bolus
