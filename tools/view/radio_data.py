"""The radio side of a run for alley-view: radio.pcap's frames decoded (802.15.4 MAC header, the
alley's network header and its slot and state bodies, firmware/net/messages.hpp) and joined with
radio.csv's events (who sent each frame, who received it, CCA busy, RF on)."""
import csv
import struct

from run_data import RunDirError

TYPES = {1: "slot", 2: "state", 3: "probe"}
FRAME_TYPES = {0: "beacon", 1: "data", 2: "ack", 3: "command"}
RX_CODES = {"rx_ok": 0, "rx_bad": 1, "rx_collision": 2, "rx_lost": 3}


def read_pcap(path):
    """[(t_s, bytes)] of a LINKTYPE 195 capture."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise RunDirError(f"{path}: cannot read: {e.strerror}")
    if len(data) < 24:
        raise RunDirError(f"{path}: not a pcap file (too short)")
    magic = struct.unpack("<I", data[:4])[0]
    if magic not in (0xA1B2C3D4, 0xA1B23C4D):
        raise RunDirError(f"{path}: not a pcap file (magic {magic:#x})")
    scale = 1e-6 if magic == 0xA1B2C3D4 else 1e-9
    out, at = [], 24
    while at + 16 <= len(data):
        sec, frac, caplen, _ = struct.unpack("<IIII", data[at:at + 16])
        at += 16
        if at + caplen > len(data):
            raise RunDirError(f"{path}: frame {len(out) + 1} is cut short")
        out.append((sec + frac * scale, data[at:at + caplen]))
        at += caplen
    return out


def _body_fields(kind, body):
    if kind == 1 and len(body) >= 11:
        slot, elapsed, comm, move, flags = struct.unpack("<HIHHB", body[:11])
        return [["slot", slot], ["elapsed us", elapsed], ["comm ms", comm], ["move ms", move],
                ["stand-in", "yes" if flags & 1 else "no"]]
    if kind == 2 and len(body) >= 10:
        rid, group, vtype, x, t_e, decision, slot = struct.unpack("<HBBbHbH", body[:10])
        dec = {0x7F: "undecided", 0x7E: "move failed", 1: "+1", 0: "0", -1: "-1"}.get(decision, str(decision))
        return [["robot index", rid], ["group", "EW"[group] if group < 2 else group], ["type", ["UR", "SR"][vtype & 1]],
                ["x", x], ["t_e", t_e], ["decision", dec], ["for slot", slot]]
    return [["body", body.hex(" ")]]


def decode_frame(b):
    """(kind, [[field, value], ...]) of one MPDU with its FCS."""
    if len(b) < 5:
        return "short frame", [["bytes", b.hex(" ")]]
    fcf, seq = struct.unpack("<HB", b[:3])
    ftype = fcf & 7
    fields = [["802.15.4", FRAME_TYPES.get(ftype, f"type {ftype}")], ["mac seq", seq]]
    if ftype == 2:
        return f"ack {seq}", fields
    if fcf & 0x08:
        return "secured", fields + [["security", "on (payload encrypted)"], ["bytes", len(b)]]
    if (fcf >> 10) & 3 != 2 or (fcf >> 14) & 3 != 2 or len(b) < 11:
        return FRAME_TYPES.get(ftype, "frame"), fields + [["bytes", b.hex(" ")]]
    pan, dst, src = struct.unpack("<HHH", b[3:9])
    fields += [["pan", f"{pan:#06x}"], ["mac dst", "broadcast" if dst == 0xFFFF else dst], ["mac src", src]]
    p = b[9:-2]
    if len(p) < 7:
        return "data", fields + [["payload", p.hex(" ")]]
    version, mtype, origin, oseq, hops, epoch = struct.unpack("<BBHBBB", p[:7])
    kind = mtype & 0x7F
    name = TYPES.get(kind, f"type {kind}")
    fields += [["message", name + (" (leaving)" if mtype & 0x80 else "")], ["version", version],
               ["origin", origin], ["seq", oseq], ["hops left", hops], ["epoch", epoch]]
    return name, fields + _body_fields(kind, p[7:])


def read_radio_csv(path):
    """The rows of radio.csv, sorted by time (the simulator writes them in the order it learns of them)."""
    rows = []
    try:
        with open(path, newline="") as f:
            r = csv.reader(f)
            if next(r, None) != ["t_s", "node", "event", "frame", "peer", "value"]:
                raise RunDirError(f"{path}:1: header: expected t_s,node,event,frame,peer,value")
            for n, row in enumerate(r, start=2):
                if len(row) != 6:
                    raise RunDirError(f"{path}:{n}: {len(row)} fields, expected 6")
                try:
                    rows.append((float(row[0]), row[1], row[2], int(row[3]) if row[3] else 0, row[4],
                                 float(row[5]) if row[5] else 0.0))
                except ValueError:
                    raise RunDirError(f"{path}:{n}: t_s, frame or value: not a number")
    except OSError as e:
        raise RunDirError(f"{path}: cannot read: {e.strerror}")
    rows.sort(key=lambda x: (x[0], x[3]))
    return rows


def _intervals(events, on_kind, off_kind, t_end, merge_gap):
    """Per node: [start, end, start, end, ...] in 0.1 ms units, gaps under merge_gap joined."""
    out, since = {}, {}
    for t, node, kind in events:
        if kind == on_kind:
            since.setdefault(node, t)
        elif kind == off_kind and node in since:
            _add(out.setdefault(node, []), since.pop(node), t, merge_gap)
    for node, t in since.items():
        _add(out.setdefault(node, []), t, t_end, merge_gap)
    return out


def _add(iv, a, b, merge_gap):
    a, b = int(round(a * 1e4)), max(int(round(b * 1e4)), int(round(a * 1e4)) + 1)
    if iv and a - iv[-1] <= merge_gap:
        iv[-1] = max(iv[-1], b)
    else:
        iv += [a, b]


def _deltas(iv):
    """[a0, b0, a1, b1, ...] as [a0, b0 - a0, a1 - b0, ...]: short numbers in the page."""
    return [v - (iv[k - 1] if k else 0) for k, v in enumerate(iv)]


def radio_view(run_dir, node_index, t_end):
    """The frames (decoded, with their sender and receivers) and the per-node RF-on, CCA-busy and
    TX intervals, for the page; node_index maps a node id (string) to its row (nodes it lacks are
    added, and listed as extra_nodes)."""
    rows = read_radio_csv(f"{run_dir}/radio.csv")
    extra = []   # nodes only the radio knows (an attacker's antenna: a0, a1, ...): rows after the others
    for r in rows:
        if r[1] not in node_index:
            node_index[r[1]] = len(node_index)
            extra.append(r[1])
    pcap = read_pcap(f"{run_dir}/radio.pcap")
    txs = [r for r in rows if r[2] == "tx"]
    if len(txs) != len(pcap):
        raise RunDirError(f"{run_dir}/radio.csv: {len(txs)} tx lines for {len(pcap)} frames in radio.pcap")
    by_id, frames, keys = {}, [], {}
    for (t, node, _, fid, _, _), (pt, b) in zip(txs, pcap):
        if abs(t - pt) > 2e-6:
            raise RunDirError(f"{run_dir}/radio.pcap: frame {len(frames) + 1} at {pt:.6f} s, radio.csv's at {t:.6f} s")
        summary, fields = decode_frame(b)
        end = t + (6 + len(b)) * 32e-6
        by_id[fid] = len(frames)
        names = "|".join(k for k, _ in fields)
        key = keys.setdefault(names, len(keys))
        # [start us, duration us, sender row, kind, field-name list, field values, received-ok bit mask (hex),
        #  their RSSI in bit order, [[row, code, dBm] of the others]]
        frames.append([round(t * 1e6), round((end - t) * 1e6), node_index.get(node, -1), summary, key, [v for _, v in fields],
                       0, [], []])
    for t, node, kind, fid, _, value in rows:
        if kind in RX_CODES and fid in by_id:
            f, row = frames[by_id[fid]], node_index.get(node, -1)
            if kind == "rx_ok" and row >= 0:
                f[6] |= 1 << row
                f[7].append((row, round(value)))
            else:
                f[8].append([row, RX_CODES[kind], round(value)])
    state = [(t, node_index.get(node, -1), kind) for t, node, kind, _, _, _ in rows]
    on = _intervals(state, "radio_on", "radio_off", t_end, 0)
    cca = _intervals(state, "cca_busy", "cca_clear", t_end, 20)
    tx = {}
    for f in frames:
        f[6] = format(f[6], "x")   # hex: any number of rows (a JS number holds 53 bits)
        f[7] = [v for _, v in sorted(f[7])]
        _add(tx.setdefault(f[2], []), f[0] * 1e-6, (f[0] + f[1]) * 1e-6, 0)
    field_names = [k.split("|") for k in sorted(keys, key=keys.get)]
    return {"frames": frames, "field_names": field_names, "extra_nodes": extra,
            "on": {k: _deltas(v) for k, v in on.items()}, "cca": {k: _deltas(v) for k, v in cca.items()},
            "tx": {k: _deltas(v) for k, v in tx.items()}}
