#pragma once
// Joins the physical alley to the simulated robots: on every physics tick it
// reads each robot's motor drive from its AVR (Timer1 fast-PWM duty when the
// output is connected, H-bridge inputs on port C), steps the world, and feeds
// the IR ranger's voltage into ADC0 and the bumper onto PD0 (INT0, closes to
// ground). The pin map is the robot board's (firmware/boards/robot/board.hpp).
#include <vector>

#include "avr_node.hpp"
#include "world/alley_world.hpp"

namespace world {

class WorldBinding {
public:
    explicit WorldBinding(AlleyWorld& world) : world_(world) {}

    // Robot `robot_index` of the world is driven by `node`.
    void attach(int robot_index, sim::AvrNode& node);

    // Samples the drives, advances the world by dt seconds, updates the sensors.
    void tick(double dt);

    // The drive the firmware of `node` applies now (exposed for tests).
    static Drive read_drive(sim::AvrNode& node);

private:
    struct Link {
        int robot;
        sim::AvrNode* node;
        int last_mv = -1;
        int last_bumper = -1;
    };
    AlleyWorld& world_;
    std::vector<Link> links_;
    std::vector<double> gaps_;   // per world robot, this tick
};

}  // namespace world
