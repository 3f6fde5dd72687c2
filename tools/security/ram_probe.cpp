// Compiled by tools/security_bench.py for the robot (avr-g++, the firmware's flags), never linked:
// each array's size, read back with avr-nm, is the static RAM one part of the firmware's
// security takes in the robot image.
#include "app/link_security.hpp"
#include "board.hpp"
#include "core/experiment_config.hpp"
#include "drivers/cc2420.hpp"
#include "net/flood.hpp"

extern "C" {
// The key state, the outgoing frame counter and the per-sender replay floors (RadioLink::sec_).
unsigned char ram_link_security[sizeof(app::LinkSecurity<board::Robot>)];
// The clear copy of the frame being sent, kept to encrypt a CSMA retry again (RadioLink::tx_plain_).
unsigned char ram_tx_clear_copy[app::kSecuredHead + net::Flooder<12, 6>::kMaxMessage];
// The receive queue's 4 frames hold 54 bytes instead of 40 (auxiliary header and MIC).
unsigned char ram_rx_queue_growth[4 * (sizeof(cc2420::RxFrame<54>) - sizeof(cc2420::RxFrame<40>))];
// A state message's game id bound to its first origin (RadioLink::state_origin_).
unsigned char ram_state_origins[sizeof(uint16_t) * core::kMaxGameRobots];
}
