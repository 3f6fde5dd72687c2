#pragma once
// --version of every alley program: "PROGRAM 0.1.0 (git 1fab740)" on stdout, exit 0, nothing run.
// alley_version.hpp is generated at build time (cmake/version.cmake, CMake target alley-version).
#include <CLI/CLI.hpp>

#include <string>

#include "alley_version.hpp"

namespace cli {

inline void add_version_flag(CLI::App& app) {
    app.set_version_flag("--version", app.get_name() + ALLEY_VERSION_LINE(""),
                         "print the version and git revision, and exit");
}

}  // namespace cli
