// The assistance (beacon) node image: defines the time slots for the alley.
#include "board.hpp"

#include "app/node_app.hpp"

int main() {
    static app::NodeApp<board::Robot, app::BeaconImage> node;
    node.boot();
    core::EventLoop<board::Robot>::run_forever(node);
}
