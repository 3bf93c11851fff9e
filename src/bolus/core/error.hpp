// The two ways a run can fail, each with its own exit code (see app/main.cpp):
// InputError (exit 1): a scene, mesh or command line that cannot be used, with a message that
// names the file, line and key or the mesh and what is wrong.
// NumericalError (exit 2): the simulation itself broke down (NaN, a particle leaving the domain,
// a collapsing time step), with the particle, its body, the time and the likely cause.
#pragma once

#include <stdexcept>
#include <string>

namespace bolus {

struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct NumericalError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace bolus
