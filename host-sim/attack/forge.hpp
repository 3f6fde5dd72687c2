#pragma once
// The frames an attacker sends: alley messages (net/messages.hpp) in the alley's 802.15.4
// data frame (net/frame.hpp), unsecured, with a valid FCS; what it learnt of each origin from
// the plain frames it heard (the flood header and the last body of each type), which a forger
// copies (the sequence number a step ahead, the same epoch). Modified copies of heard frames
// get their FCS recomputed.
#include <cstdint>
#include <map>
#include <vector>

#include "net/messages.hpp"
#include "scenario/attacker_table.hpp"

namespace sim::attack {

// One origin as last heard (plain frames only: a secured frame's message is encrypted).
struct HeardOrigin {
    net::NetHeader header{};
    bool has_slot = false, has_state = false;
    net::SlotMsg slot{};
    net::StateMsg state{};
};

// A heard MPDU (FCS included) as an alley message: false if it is not a plain alley data frame.
bool parse_heard(const std::vector<uint8_t>& mpdu, net::NetHeader& h, const uint8_t*& body, uint8_t& body_len);
// The message type of a heard frame: "slot", "state", "probe", or "" (not a plain alley frame).
const char* heard_type(const std::vector<uint8_t>& mpdu);
// The MAC source short address of a data frame with short addresses (-1: none).
int mac_source(const std::vector<uint8_t>& mpdu);

void remember(std::map<uint16_t, HeardOrigin>& heard, const std::vector<uint8_t>& mpdu);

// The forged frame (MPDU with FCS) the spec describes, from what was heard of its origin.
std::vector<uint8_t> forge_frame(const ScenarioAttacker& a, uint16_t origin, uint16_t pan_id, uint8_t dsn,
                                 const std::map<uint16_t, HeardOrigin>& heard);

// A copy of `mpdu` with byte a.offset changed (xor or value) and its FCS recomputed; empty if
// the frame is too short for the offset (the FCS itself is never the byte changed).
std::vector<uint8_t> modified_copy(const ScenarioAttacker& a, const std::vector<uint8_t>& mpdu);

}  // namespace sim::attack
