#pragma once
// A simulation that cannot be set up or run as asked (a bad image, an unknown node, a bad
// option value): what every host-sim library throws, and alley-sim reports.
#include <stdexcept>

namespace sim {

class SimError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace sim
