#pragma once
// Joins the physical alley to the simulated robots: on every physics tick it
// reads each robot's motor drive from its node (Timer1 fast-PWM duty when the
// output is connected, H-bridge inputs on port C), steps the world, and feeds
// the IR ranger's voltage into ADC0 and the front and rear bumpers onto PD0
// (INT0) and PD1 (INT1), closing to ground. The pin map is the robot board's (firmware/boards/robot/board.hpp).
// Any sim::Node will do: a simavr robot's registers or a native robot's host
// HAL device (sim::Node's robot I/O).
#include <array>
#include <vector>

#include "timeline/node.hpp"
#include "world/alley_world.hpp"

namespace world {

class WorldBinding {
public:
    explicit WorldBinding(AlleyWorld& world) : world_(world) {}
    WorldBinding(const WorldBinding&) = delete;   // its nodes point into it (ran_)
    WorldBinding& operator=(const WorldBinding&) = delete;

    // Robot `robot_index` of the world is driven by `node` (which then reads its ranger from
    // this binding's world, when it can sample on demand: keep both alive while it runs).
    void attach(int robot_index, sim::Node& node);

    // Samples the drives, advances the world by dt seconds, updates the sensors.
    void tick(double dt);
    // The next tick would change nothing (the world at rest, every sensor fed, noise-free) unless
    // a node runs first (flagging its outputs), the world's faults change, or its robots are
    // moved from outside: a caller that knows of these may skip the ticks until then.
    bool quiet() const;

    // The drive the firmware of `node` applies now (exposed for tests).
    static Drive read_drive(const sim::Node& node);
    static Drive decode(const sim::Node::MotorOutputs& m);

private:
    struct Link {
        int robot;
        sim::Node* node;
        int last_mv = -1;
        int last_bumpers = -1;   // bit 0 front, bit 1 rear closed
        bool ir_on_demand = false;   // the node reads ADC0 from the world when it converts
    };
    // Bit k % 64 of word k / 64: link k's node ran since its drive was read (in the binding, in
    // place: the nodes hold pointers to the words).
    static constexpr size_t kWords = 4;   // links: an alley's robots (at most 16 for the game)
    std::array<uint64_t, kWords> ran_{};
    std::array<uint64_t, kWords> unflagged_{};   // the same bits: nodes that cannot flag, read every tick
    size_t words_ = 0;   // words in use
    bool fed_ = false;   // every sensor fed once
    size_t on_demand_ = 0;        // links whose ranger is sampled on demand
    bool bumpers_open_ = false;   // every bumper last fed open
    uint64_t faults_seen_ = 0;    // the world's faults_version() at the last tick
    struct Seen {   // what the rangers' view depends on, per robot of the world
        double x_mm;
        Place place;
        int8_t dir_left, dir_right;
        bool operator==(const Seen& o) const {
            return x_mm == o.x_mm && place == o.place && dir_left == o.dir_left && dir_right == o.dir_right;
        }
    };
    AlleyWorld& world_;
    std::vector<Link> links_;
    std::vector<Seen> seen_;   // at the last tick
};

}  // namespace world
