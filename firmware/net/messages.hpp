#pragma once
// The alley's network messages, carried in the payload of an 802.15.4 data
// frame (net/frame.hpp). Every message starts with the flooding header:
//   0 format version (kNetVersion)   1 message type; bit 7 (kLeaving): the origin's radio
//     goes off for good at the end of this window (an escaped robot's last report)
//   2 origin short address (u16 LE)  4 origin sequence number   5 hops left
//   6 origin epoch: the low byte of the origin's boot count (core/boot_record.hpp)
// then a body whose length is fixed by the type. A node rejects (and counts)
// a version it does not know, an unknown type and a body of the wrong length:
// a newer sender never gets misread by an older receiver (version 1, without the
// epoch, is rejected). Little endian.
// Plain logic, no HAL.
#include <stdint.h>

namespace net {

constexpr uint8_t kNetVersion = 2;
constexpr uint8_t kNetHeaderSize = 7;
constexpr uint8_t kHopsOffset = 5;    // NetHeader.hops_left in the encoded header
constexpr uint8_t kEpochOffset = 6;
constexpr uint8_t kTypeOffset = 1;
constexpr uint8_t kLeaving = 0x80;     // in the type byte

enum MsgType : uint8_t {
    kMsgSlot = 1,    // the assistance node's slot clock
    kMsgState = 2,   // a robot's state for the slot (TYPES/STATE information levels)
    kMsgProbe = 3,   // test traffic: an opaque body of 0..16 bytes
};

struct NetHeader {
    uint8_t type;
    uint16_t origin;
    uint8_t seq;
    uint8_t hops_left;
    uint8_t epoch;   // a copy from a newer epoch is from a rebooted origin
    bool leaving;    // the origin's last message: its radio goes off for good after this window
};

// Slot message: slot number and where in it the sender was when it queued the
// frame, plus the phase lengths, so a robot can align and check its timing, and
// whether the sender stands in for the assistance node.
struct SlotMsg {
    uint16_t slot;
    uint32_t elapsed_us;   // since the start of the slot's communication window
    uint16_t comm_ms;      // communication window length
    uint16_t move_ms;      // movement phase length
    uint8_t flags;         // kSlotStandIn; other bits 0
};
constexpr uint8_t kSlotBodySize = 11;
// Sent by a node standing in for the assistance node (a robot that took the clock over):
// an assistance node's slot message (flag clear) outranks it (docs/radio.md, "Slot clock").
constexpr uint8_t kSlotStandIn = 0x01;

// Robot state message: what the game contract's TYPES and STATE levels need.
enum class VehicleType : uint8_t { UR = 0, SR = 1 };
struct StateMsg {
    uint16_t id;
    uint8_t group;         // game::Group: 0 E, 1 W
    VehicleType type;
    int8_t x;              // passed distance in cells; -(q+1) while queued
    uint16_t t_e;          // elapsed time in slots
    int8_t decision;       // the slot's action: +1, 0, -1; kUndecided before the robot decided;
                           // kMoveFailed in the movement phase: its move failed, it drives back
    uint16_t slot;         // the slot the decision belongs to
};
constexpr uint8_t kStateBodySize = 10;
constexpr int8_t kUndecided = 0x7F;   // "not decided yet" (TYPES/STATE first message of a slot)
constexpr int8_t kMoveFailed = 0x7E;  // "my move of this slot failed": sent once, in the movement phase
constexpr uint8_t kProbeMaxBody = 16;

enum class MsgError : uint8_t { Ok = 0, TooShort, BadVersion, BadType, BadLength, BadField, kCount };

// Splits a frame payload into header and body; checks version, type and the
// body length for the type.
MsgError decode_message(const uint8_t* p, uint8_t len, NetHeader& h, const uint8_t*& body, uint8_t& body_len);
// Writes the header; returns kNetHeaderSize, or 0 if cap is too small.
uint8_t encode_header(const NetHeader& h, uint8_t* out, uint8_t cap);

uint8_t encode_slot(const SlotMsg& m, uint8_t* out, uint8_t cap);   // body only
MsgError decode_slot(const uint8_t* body, uint8_t len, SlotMsg& m);
uint8_t encode_state(const StateMsg& m, uint8_t* out, uint8_t cap);
MsgError decode_state(const uint8_t* body, uint8_t len, StateMsg& m);

}  // namespace net
