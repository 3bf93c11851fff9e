// `bolus report DIR`: plots, tables and snapshots of a run or a sweep, as one HTML page in
// DIR/report/ (index.html and PNGs, images by relative path), after the paper's figures of
// force, work, stress, strain and damage against time and its Tables 1-5.
//
// A run folder (runner.hpp: probes.csv, summary.json, run.json, run.pvd and frames/) gets:
//   - plots against time: the occlusal force on the moving teeth (lower_teeth: Fz and |F|;
//     without lower_teeth every moving wall: summary.json's `moving`, else a wall whose force is
//     not all zero), the torque magnitude (about the jaw joint for lower_teeth), the cumulative
//     work (mJ), contact area (mm^2) and mean contact pressure (kPa), von Mises stress (kPa),
//     plastic strain and damage (mean and max, per solid body and probe region, e.g. `section`),
//     fragment count and largest fragment fraction, fluid speed (mean and max). Only the plots
//     whose columns exist.
//   - a table of key measures: peak vertical force (the Fz of largest magnitude, sign as in
//     probes.csv) and its time, peak |F| and its time, work at the end, maximum contact area; per
//     statistics group and snapshot time the mean / max von Mises stress, plastic strain and
//     damage, and the fragment count (from the probe row nearest the snapshot's frame); the
//     particles, steps, wall time and throughput of summary.json.
//   - snapshots (ReportOptions::images): side and front views of the frames nearest the
//     snapshot times, coloured by each snapshot field over one colour range per field (the
//     range of all chosen frames), framed alike at every time around the particles.
// A sweep folder (app/sweep.hpp: sweep.json, one run folder per variant) gets one table row per
// variant (its overrides, status and the key measures; a failed variant with its error from
// sweep.json), the statistics per variant at the snapshot times, and the force-time and
// work-time plots with every variant overlaid.
//
// Units: the probes are SI; the plots and tables give force in N, work in mJ, stress and
// pressure in kPa, area in mm^2, torque and speed with an SI prefix chosen for their size.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace bolus {

struct ReportOptions {
    // s; empty: four evenly spaced times over the run, the last at its last frame (or probe
    // row); each is taken to the frame (or, without frames, the probe row) nearest it.
    std::vector<double> snapshot_times;
    // empty: von_mises, plastic_strain and damage where the frames have them (solids), speed
    // where the run has a fluid (or nothing else applies). Any name `bolus render --field` takes.
    std::vector<std::string> snapshot_fields;
    bool images = true;  // render snapshots (run folders with frames only)
};

// Writes DIR/report/index.html and its PNGs (replacing the PNGs of an earlier report) for the
// run or sweep folder DIR; returns the path of index.html. Throws InputError for a folder that
// is neither (no probes.csv, no sweep.json), a malformed probes.csv (naming the file and line),
// a malformed summary.json or sweep.json, or an unknown snapshot field; std::runtime_error when
// a file cannot be written.
std::filesystem::path write_report(const std::filesystem::path& dir,
                                   const ReportOptions& options = {});

// A probes.csv read as numbers: a header of column names, then one number per column and row.
// A last line without its newline (a run killed while writing it) is dropped when it is short.
struct ProbeData {
    std::filesystem::path file;
    std::vector<std::string> columns;
    std::vector<std::vector<double>> values;  // values[column][row]

    std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
    // The column called `name`, or nullptr.
    const std::vector<double>* find(std::string_view name) const;
};

// Throws InputError naming the file for a missing or empty file, and naming the file and line
// for a row of the wrong width or a cell that is not a number.
ProbeData read_probe_data(const std::filesystem::path& csv);

}  // namespace bolus
