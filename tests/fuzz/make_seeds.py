#!/usr/bin/env python3
"""Writes the seed inputs of the fuzz harnesses (tests/fuzz/corpus/NAME/seed-*): valid inputs
in each harness's input format, so the fuzzer starts from what the project really reads.
Run it from anywhere: python3 tests/fuzz/make_seeds.py. Crash inputs kept as regressions
(corpus/NAME/crash-*) are not touched."""
import pathlib
import shutil
import struct

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
CORPUS = HERE / "corpus"


def write(name, seeds):
    d = CORPUS / name
    d.mkdir(parents=True, exist_ok=True)
    for old in d.glob("seed-*"):
        old.unlink()
    for label, data in seeds.items():
        (d / f"seed-{label}").write_bytes(data)


# --- frame_rx: 802.15.4 frames carrying the alley's network messages ----------------------
PAN, BROADCAST, BEACON = 0xA11E, 0xFFFF, 254
FCF_ALLEY = 0x0001 | 0x0040 | (2 << 10) | (2 << 14)


def frame(src, seq, payload):
    return struct.pack("<HBHHH", FCF_ALLEY, seq, PAN, BROADCAST, src) + payload


def net_msg(kind, origin, seq, hops, body):
    return struct.pack("<BBHBB", 1, kind, origin, seq, hops) + body


def slot_msg(slot, elapsed_us, seq):
    return frame(BEACON, seq, net_msg(1, BEACON, seq, 32, struct.pack("<HIHH", slot, elapsed_us, 1000, 3000)))


def state_msg(robot, group, vtype, x, t_e, decision, slot, seq):
    body = struct.pack("<HBBbHbH", robot, group, vtype, x, t_e, decision, slot)
    return frame(robot + 1, seq, net_msg(2, robot + 1, seq, 32, body))


def records(*items):
    """items: (at_ms, mpdu): each frame on air at about at_ms after boot (the harness appends the
    FCS); the gaps (8 ms units) account for the time each record takes (1 ms + air time + 2 ms)."""
    out, t = b"", 20.0
    for at_ms, mpdu in items:
        gap = max(0, min(255, round((at_ms - t) / 8)))
        while at_ms - t > 255 * 8 + 8:   # a long wait: a frame nobody reads (a broadcast source)
            filler = struct.pack("<HBHHH", FCF_ALLEY, 0, PAN, BROADCAST, 0xFFFF)
            out += bytes([255, len(filler)]) + filler
            t += 255 * 8 + 3 + (6 + len(filler) + 2) * 0.032
            gap = max(0, min(255, round((at_ms - t) / 8)))
        out += bytes([gap, len(mpdu)]) + mpdu
        t += gap * 8 + 3 + (6 + len(mpdu) + 2) * 0.032
    return out


def frame_rx_seeds():
    state_level, types_level, nocomm_level = 4, 3, 2
    # Slot 1 opens 50 ms before its slot message; the game starts at slot 1 (start_slot).
    # Robots 0, 1 east, 2, 3 west; each states (undecided), then decides.
    a_game = records(
        (100, slot_msg(1, 50000, 0)),
        (150, state_msg(1, 0, 1, -2, 0, 0x7F, 1, 0)),
        (160, state_msg(2, 1, 0, -1, 0, 0x7F, 1, 0)),
        (170, state_msg(3, 1, 1, -2, 0, 0x7F, 1, 0)),
        (300, state_msg(1, 0, 1, -2, 0, 0, 1, 1)),
        (310, state_msg(2, 1, 0, -1, 0, 1, 1, 1)),
        (320, state_msg(3, 1, 1, -2, 0, 1, 1, 1)),
        (4100, slot_msg(2, 50000, 1)),
        (4150, state_msg(2, 1, 0, 0, 1, 0x7F, 2, 2)),
        (4160, state_msg(3, 1, 1, -1, 1, 0x7F, 2, 2)),
        (4300, state_msg(2, 1, 0, 0, 1, 1, 2, 3)),
    )
    return {
        "state-game": bytes([state_level]) + a_game,
        "types-game-west": bytes([types_level | (2 << 3)]) + a_game,
        "nocomm-slots": bytes([nocomm_level]) + records((100, slot_msg(1, 50000, 0)), (4100, slot_msg(2, 50000, 1)),
                                                        (8100, slot_msg(3, 50000, 2))),
        "beacon-forwards": bytes([0x80 | state_level]) + records(
            (100, state_msg(1, 0, 1, -1, 3, 1, 7, 9)),
            (110, frame(3, 4, net_msg(3, 3, 4, 5, b"\x03\x00"))),   # a probe
            (120, state_msg(1, 0, 1, -1, 3, 1, 7, 9))),              # a copy: duplicate
        "rejects": bytes([state_level]) + records(
            (30, frame(2, 1, b"")),                                          # no message
            (40, frame(2, 1, net_msg(9, 2, 1, 3, b""))),                     # unknown type
            (50, struct.pack("<HBHHH", 0x8803, 1, PAN, BROADCAST, 2)),       # not data
            (60, struct.pack("<HBHHH", FCF_ALLEY, 1, PAN, BROADCAST, 0xFFFF))) # broadcast source
            + bytes([0, 0x80 | 11]) + struct.pack("<HBHHH", FCF_ALLEY, 2, PAN, BROADCAST, 2) + b"\x00\x00",  # bad FCS
    }


# --- eeprom_blocks: the node and experiment blocks as alley-eeprom writes them -------------
def crc16_ccitt(data):
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def node_block(node_id, group, role, channel, level, pan=PAN, tx_power=31):
    b = struct.pack("<BBHBBBBHB3x", 0xA1, 1, node_id, group, role, channel, level, pan, tx_power)
    return b + struct.pack("<H", crc16_ccitt(b))


def experiment_block(L=20, D=2, k=10, tau2=120, w2=80, seed=0, n_east=1, n_west=1, index=0, order=0, start=3,
                     hops=32):
    b = struct.pack("<BBBBHHHQBBBBHB", 0xE5, 1, L, D, k, tau2, w2, seed, n_east, n_west, index, order, start, hops)
    return b + struct.pack("<H", crc16_ccitt(b))


def eeprom_seeds():
    return {
        "node-robot": bytes([1]) + node_block(3, 0, 0, 26, 4),
        "node-beacon": bytes([1 | 4]) + node_block(254, 0, 1, 11, 2, pan=0x1234, tx_power=0),
        "node-fix-crc": bytes([1 | 2]) + node_block(7, 1, 0, 20, 3)[:14] + b"\0\0",
        "node-blank": bytes([1]) + b"\xff" * 16,
        "experiment-paper": bytes([0]) + experiment_block(),
        "experiment-3v3": bytes([0]) + experiment_block(n_east=3, n_west=3, index=4, order=1, seed=0x9E3779B97F4A7C15,
                                                        hops=1),
        "experiment-fix-crc": bytes([2]) + experiment_block(L=120, D=120, k=1000, tau2=8000, w2=512)[:25] + b"\0\0",
    }


# --- scenario: the shipped scenarios, and --set overrides ----------------------------------
def scenario_seeds():
    seeds = {p.stem: p.read_bytes() for p in sorted((ROOT / "scenarios").glob("*.toml"))}
    seeds["with-sets"] = (b"#set game.k=5\n#set robot.*.level=STATE\n#set radio.extra_loss=0.25\n"
                          + (ROOT / "scenarios" / "1v1.toml").read_bytes())
    return seeds

if __name__ == "__main__":
    write("frame_rx", frame_rx_seeds())
    write("eeprom_blocks", eeprom_seeds())
    write("scenario", scenario_seeds())
