// Files for tests: a fresh temporary folder per test, reading a file whole, and scene texts
// more than one test file uses.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace bolus::test_files {

// An empty folder under the system's temporary folder, unique to `name`.
inline std::filesystem::path fresh_dir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / ("bolus_test_" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline std::string read_file(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Two gel balls, one flying out of the domain at 1 m/s (body 0, 136 particles), one staying
// (body 1); no walls, no gravity. [simulation] ends with domain_max, so a test can append keys.
inline constexpr const char* escape_scene = R"(
[scene]
name = "escape"
[[material]]
name = "gel"
bulk_modulus = 1e5
shear_modulus = 1e4
[[solid]]
name = "flying"
material = "gel"
initial_velocity = [1, 0, 0]
region = { shape = "sphere", center = [0.0, 0, 0], radius = 0.003 }
[[solid]]
name = "staying"
material = "gel"
region = { shape = "sphere", center = [-0.006, 0, 0], radius = 0.002 }
[simulation]
spacing = 0.001
gravity = [0, 0, 0]
domain_min = [-0.01, -0.01, -0.01]
domain_max = [0.01, 0.01, 0.01]
)";

}  // namespace bolus::test_files
