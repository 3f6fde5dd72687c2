#pragma once
// A simulation that cannot be set up or run as asked (a bad image, an unknown node, a bad
// option value): what every host-sim library throws, and alley-sim reports.
#include <stdexcept>

namespace sim {

class SimError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// An output that cannot be written (a capture, a trace, a log): a runtime failure of a
// well-formed request (alley-sim exits 1), not a bad option value (exit 2).
class OutputError : public SimError {
public:
    using SimError::SimError;
};

}  // namespace sim
