// Binary checkpoints of a ParticleStore plus the simulation state, for bitwise-exact resume.
//
// Layout (all integers little-endian):
//   8 bytes   magic "BOLUSCKP"
//   uint32    format version (checkpoint_version)
//   uint64    length of the JSON header in bytes
//   JSON      {"version", "count", "state", "fields": [{"name", "type", "count", "bytes"}]}
//             type is "float64", "vec3", "int32" or "mat3"; count is the particle count
//   columns   the raw bytes of each listed field, in the listed order, nothing after
// Every field with info.checkpoint == true is saved; derived fields (checkpoint == false) are
// neither saved nor touched on load. Columns are the in-memory bytes, so a load restores every
// value, NaN payloads included, bit for bit. `state` (time, step, rng state...) goes through
// JSON: integers are exact and nlohmann writes doubles in round-trip form, but non-finite
// doubles become null, so keep the state finite (or store bit patterns as integers).
#pragma once

#include <cstdint>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "bolus/particles/particle_store.hpp"

namespace bolus {

inline constexpr std::uint32_t checkpoint_version = 1;

// Writes `store` and `state` to `path` atomically.
void save_checkpoint(const std::filesystem::path& path, const ParticleStore& store,
                     const nlohmann::json& state);

// Restores the checkpointed fields of `store` from `path` and returns the saved state.
// `store` must already have the scene's fields declared and at most the checkpoint's particle
// count: it grows (ParticleStore::append, new particles at their initial values) to that count,
// and a store with more particles is refused (there is no shrinking). Each field saved must
// exist in `store` as a checkpointed field of the same type, and each checkpointed field of
// `store` must be in the file. Everything, the file's length included, is checked before the
// store is changed, so on any error but an I/O failure mid-read the store is as it was. Errors
// (missing file, bad magic or version, bad header, missing or extra field, type or size mismatch,
// truncated or over-long file) throw InputError naming the file and what is wrong.
nlohmann::json load_checkpoint(const std::filesystem::path& path, ParticleStore& store);

}  // namespace bolus
