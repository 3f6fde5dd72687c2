-- Wireshark dissector for the alley robots' network messages (docs/radio.md,
-- "The network header"): the payload of an 802.15.4 data frame, a flooding
-- header (version 2, type, origin, sequence, hops left, epoch) and a body of
-- fixed length per type: slot (the slot clock), state (a robot's game state),
-- probe (test traffic). Layouts: firmware/net/messages.hpp.
--
-- Registration: by PAN ID in the table "wpan.panid" (the fleet's PAN, 0xa11e
-- unless the preference says otherwise), which the 802.15.4 dissector tries
-- before its heuristic dissectors, so LwMesh, 6LoWPAN or ZigBee never take an
-- alley frame; and as a heuristic on "wpan" for alley frames on another PAN.
-- Secured frames: the payload Wireshark decrypted (docs/security.md) goes the
-- same way; a payload that is still ciphertext is left to Wireshark.
--
-- Use: tshark -X lua_script:tools/wireshark/alley.lua -r radio.pcap
-- or `./alley setup --wireshark`, which copies this file into Wireshark's
-- personal plugin folder.

-- Loaded twice (installed, and again with -X lua_script): the first one decodes.
if Dissector.get("alley") then return end

local alley = Proto("alley", "Alley robots' network message")

local kVersion = 2
local kHeaderSize = 7
local kSlot, kState, kProbe = 1, 2, 3
local kBodySize = { [kSlot] = 11, [kState] = 10 }
local kProbeMaxBody = 16
local kLeaving = 0x80
local kUndecided = 0x7F
local kMoveFailed = 0x7E

local type_names = { [kSlot] = "slot", [kState] = "state", [kProbe] = "probe" }
local group_names = { [0] = "E (eastbound)", [1] = "W (westbound)" }
local vehicle_names = { [0] = "UR (unselfish region)", [1] = "SR (selfish region)" }
local decision_names = { [-1] = "back", [0] = "wait", [1] = "forward", [kUndecided] = "not decided yet",
                          [kMoveFailed] = "move failed (movement phase)" }

local f = alley.fields
f.version = ProtoField.uint8("alley.version", "Format version", base.DEC)
f.type = ProtoField.uint8("alley.type", "Message type", base.DEC, type_names, 0x7F)
f.leaving = ProtoField.bool("alley.leaving", "Leaving (the origin's radio goes off after this window)", 8, nil,
                            kLeaving)
f.origin = ProtoField.uint16("alley.origin", "Origin", base.DEC)
f.seq = ProtoField.uint8("alley.seq", "Origin sequence number", base.DEC)
f.hops_left = ProtoField.uint8("alley.hops_left", "Hops left", base.DEC)
f.epoch = ProtoField.uint8("alley.epoch", "Origin epoch (low byte of its boot count)", base.DEC)

f.slot = ProtoField.uint16("alley.slot.number", "Slot", base.DEC)
f.slot_elapsed = ProtoField.uint32("alley.slot.elapsed_us", "Elapsed in the slot (us)", base.DEC)
f.slot_comm = ProtoField.uint16("alley.slot.comm_ms", "Communication window (ms)", base.DEC)
f.slot_move = ProtoField.uint16("alley.slot.move_ms", "Movement phase (ms)", base.DEC)
f.slot_flags = ProtoField.uint8("alley.slot.flags", "Flags", base.HEX)
f.slot_stand_in = ProtoField.bool("alley.slot.stand_in", "Stand-in (a robot leads the clock)", 8, nil, 0x01)

f.state_id = ProtoField.uint16("alley.state.id", "Robot id", base.DEC)
f.state_group = ProtoField.uint8("alley.state.group", "Group", base.DEC, group_names)
f.state_vehicle = ProtoField.uint8("alley.state.vehicle", "Vehicle type", base.DEC, vehicle_names)
f.state_x = ProtoField.int8("alley.state.x", "x (cells passed; -(q+1) while queued)", base.DEC)
f.state_te = ProtoField.uint16("alley.state.t_e", "Elapsed time (slots)", base.DEC)
f.state_decision = ProtoField.int8("alley.state.decision", "Decision", base.DEC, decision_names)
f.state_slot = ProtoField.uint16("alley.state.slot", "Decision's slot", base.DEC)

f.probe_body = ProtoField.bytes("alley.probe.body", "Probe body")

local e_length = ProtoExpert.new("alley.bad_length", "Body length wrong for the message type",
                                 expert.group.MALFORMED, expert.severity.ERROR)
alley.experts = { e_length }

alley.prefs.pan_id = Pref.uint("PAN ID", 0xA11E, "The fleet's PAN ID: its data frames are alley messages")

-- Is this payload an alley message? Version and type; the length is checked when dissecting.
local function looks_like_alley(tvb)
    if tvb:len() < kHeaderSize or tvb(0, 1):uint() ~= kVersion then return false end
    return type_names[bit.band(tvb(1, 1):uint(), 0x7F)] ~= nil
end

local function body_length_ok(msg_type, n)
    if msg_type == kProbe then return n <= kProbeMaxBody end
    return n == kBodySize[msg_type]
end

local function dissect_slot(body, t)
    t:add_le(f.slot, body(0, 2))
    t:add_le(f.slot_elapsed, body(2, 4))
    t:add_le(f.slot_comm, body(6, 2))
    t:add_le(f.slot_move, body(8, 2))
    local flags = t:add(f.slot_flags, body(10, 1))
    flags:add(f.slot_stand_in, body(10, 1))
    local stand_in = bit.band(body(10, 1):uint(), 0x01) ~= 0 and " (stand-in)" or ""
    return string.format("Slot %d%s", body(0, 2):le_uint(), stand_in)
end

local function dissect_state(body, t)
    t:add_le(f.state_id, body(0, 2))
    t:add(f.state_group, body(2, 1))
    t:add(f.state_vehicle, body(3, 1))
    t:add(f.state_x, body(4, 1))
    t:add_le(f.state_te, body(5, 2))
    t:add(f.state_decision, body(7, 1))
    t:add_le(f.state_slot, body(8, 2))
    local decision = decision_names[body(7, 1):int()] or tostring(body(7, 1):int())
    return string.format("State of robot %d slot %d: x=%d %s", body(0, 2):le_uint(), body(8, 2):le_uint(),
                         body(4, 1):int(), decision)
end

local function dissect_header(tvb, t)
    t:add(f.version, tvb(0, 1))
    t:add(f.type, tvb(1, 1))
    t:add(f.leaving, tvb(1, 1))
    t:add_le(f.origin, tvb(2, 2))
    t:add(f.seq, tvb(4, 1))
    t:add(f.hops_left, tvb(5, 1))
    t:add(f.epoch, tvb(6, 1))
end

local function dissect(tvb, pinfo, tree)
    if not looks_like_alley(tvb) then return 0 end
    local msg_type = bit.band(tvb(1, 1):uint(), 0x7F)
    local leaving = bit.band(tvb(1, 1):uint(), kLeaving) ~= 0
    local t = tree:add(alley, tvb(), "Alley " .. type_names[msg_type] .. " message")
    dissect_header(tvb, t)
    pinfo.cols.protocol = "Alley"
    local head = string.format("from %d seq %d hops left %d epoch %d%s", tvb(2, 2):le_uint(), tvb(4, 1):uint(),
                               tvb(5, 1):uint(), tvb(6, 1):uint(), leaving and " leaving" or "")
    local n = tvb:len() - kHeaderSize
    if not body_length_ok(msg_type, n) then
        t:add_proto_expert_info(e_length, string.format("%s body of %d bytes", type_names[msg_type], n))
        pinfo.cols.info = string.format("Malformed %s message %s", type_names[msg_type], head)
        return tvb:len()
    end
    local what
    if msg_type == kSlot then what = dissect_slot(tvb(kHeaderSize, n), t)
    elseif msg_type == kState then what = dissect_state(tvb(kHeaderSize, n), t)
    else
        if n > 0 then t:add(f.probe_body, tvb(kHeaderSize, n)) end
        what = string.format("Probe (%d bytes)", n)
    end
    pinfo.cols.info = what .. " " .. head
    return tvb:len()
end
alley.dissector = dissect

-- The PAN ID table: tried before every heuristic dissector on "wpan".
local panid_table = DissectorTable.get("wpan.panid")
local registered_pan = nil
local function register_pan()
    if registered_pan ~= nil then panid_table:remove(registered_pan, alley) end
    registered_pan = alley.prefs.pan_id
    panid_table:add(registered_pan, alley)
end
register_pan()
function alley.prefs_changed() register_pan() end

-- Alley frames on another PAN: the heuristic (tried after the PAN table, among the others).
local function heuristic(tvb, pinfo, tree)
    if not looks_like_alley(tvb) then return false end
    local n = tvb:len() - kHeaderSize
    if not body_length_ok(bit.band(tvb(1, 1):uint(), 0x7F), n) then return false end
    dissect(tvb, pinfo, tree)   -- the function: alley.dissector reads back as a handle (a layer more)
    return true
end
alley:register_heuristic("wpan", heuristic)
