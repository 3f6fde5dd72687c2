"""A scenario's fleet for alley flash: the plan (alley-eeprom fleet: every node's EEPROM from
the scenario, checked against the roster), the images checked before anything is written,
their hashes, the emitted directory alley-sim boots, and the manifest of what went where."""
import hashlib
import json
import os
import shutil
import subprocess
import tempfile
import time

from avrdude_run import FlashError

FLASH_BYTES = 128 * 1024   # the ATmega128's flash
EEPROM_BYTES = 4096


def read_hex(path, limit, what):
    """An Intel HEX file as {address: byte}; every broken record is an error naming the line."""
    mem, base = {}, 0
    try:
        with open(path) as f:
            lines = f.read(8 * limit).splitlines()
    except OSError as e:
        raise FlashError("%s '%s': %s" % (what, path, e.strerror), 2)
    except UnicodeDecodeError:
        raise FlashError("%s '%s' is not an Intel HEX file" % (what, path), 2)
    for n, line in enumerate(lines, 1):
        line = line.strip()
        if not line:
            continue
        try:
            if line[0] != ":":
                raise ValueError("no ':' at the start")
            rec = bytes.fromhex(line[1:])
            if len(rec) < 5 or len(rec) != rec[0] + 5 or sum(rec) & 0xFF:
                raise ValueError("bad length or checksum")
        except ValueError as e:
            raise FlashError("%s '%s' line %d: not an Intel HEX record (%s)" % (what, path, n, e), 2)
        kind, addr, data = rec[3], (rec[1] << 8) | rec[2], rec[4:-1]
        if kind == 0:
            for i, b in enumerate(data):
                a = base + addr + i
                if a >= limit:
                    raise FlashError("%s '%s' line %d: data at 0x%X, beyond the ATmega128's %d KiB" %
                                     (what, path, n, a, limit // 1024), 2)
                mem[a] = b
        elif kind == 1:
            break
        elif kind in (2, 4):
            base = int.from_bytes(data, "big") << (4 if kind == 2 else 16)
    if not mem:
        raise FlashError("%s '%s' holds no data" % (what, path), 2)
    return mem


def memory_hash(mem):
    """sha256 of the memory from address 0 to the last byte that is not erased (0xFF), gaps
    erased: the same for an image and for what avrdude reads back from the part."""
    data = [b for a, b in mem.items() if b != 0xFF]
    if not data:
        return hashlib.sha256(b"").hexdigest()
    top = max(a for a, b in mem.items() if b != 0xFF)
    buf = bytearray(b"\xff" * (top + 1))
    for a, b in mem.items():
        if a <= top:
            buf[a] = b
    return hashlib.sha256(bytes(buf)).hexdigest()


def file_hash(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


COUNTER_EPOCH = 1767225600   # 2026-01-01 00:00 UTC
COUNTER_RATE = 16            # counters a second: 7 times the busiest node's frames (testbed-3-flooding)


def counter_start(now=None):
    """Where a flashed node's frame counter starts: 16 a second since 2026, so that a node
    flashed again (avrdude erases the EEPROM) starts above every counter it sent before, and its
    peers' replay guards take its frames at once. 2^32 lasts to 2034."""
    t = int(time.time() if now is None else now)
    return max(0, min(COUNTER_RATE * (t - COUNTER_EPOCH), 0xFFFF0000))


def make_plan(args, workdir):
    """Runs alley-eeprom fleet into workdir/plan; returns fleet.json with each node's image,
    EEPROM image and hashes filled in. Nothing reaches a robot before this has passed."""
    plan_dir = os.path.join(workdir, "plan")
    cmd = [args.eeprom_tool, "fleet", "--scenario", args.scenario, "-o", plan_dir, "--run", str(args.run)]
    if args.roster:
        cmd += ["--roster", args.roster]
    if args.level:
        cmd += ["--level", args.level]
    if getattr(args, "keys", None):
        cmd += ["--keys", args.keys, "--counter-start", str(counter_start())]
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    except FileNotFoundError:
        raise FlashError("EEPROM tool '%s' not found: run ./alley build" % args.eeprom_tool, 4)
    if p.returncode != 0:
        raise FlashError(p.stderr.strip().replace("alley-eeprom: ", ""), 2)
    with open(os.path.join(plan_dir, "fleet.json")) as f:
        plan = json.load(f)
    for node in plan["nodes"]:
        image = args.firmware if (args.firmware and node["role"] == "robot") else \
            os.path.join(args.firmware_dir, "alley-%s.hex" % node["image"])
        if not os.path.isfile(image):
            raise FlashError("firmware image '%s' not found: run ./alley build" % image, 4)
        node["image_path"] = image
        node["image_sha256"] = memory_hash(read_hex(image, FLASH_BYTES, "firmware image"))
        node["eeprom_path"] = os.path.join(plan_dir, node["eeprom"])
        node["eeprom_sha256"] = memory_hash(read_hex(node["eeprom_path"], EEPROM_BYTES, "EEPROM image"))
        node["port"] = node.get("port") or args.port
    if args.robot is not None:
        plan["nodes"] = [n for n in plan["nodes"] if str(n["id"]) == str(args.robot)]
        if not plan["nodes"]:
            raise FlashError("--robot %s is not a node of the scenario" % args.robot, 2)
    plan["scenario"]["sha256"] = file_hash(args.scenario)
    return plan


def node_name(node):
    label = " [%s]" % node["label"] if node.get("label") else ""
    if node["role"] == "robot":
        return "robot %s%s (group %s, order %s, %s)" % (node["id"], label, node["group"], node["order"], node["level"])
    return "assistance node %s%s" % (node["id"], label)


def emit(plan, out_dir):
    """out_dir/node-ID/flash.hex, flash.elf (its ELF, if beside it) and eeprom.hex for every node,
    fleet.json, and alley-sim.args:
    the options that make alley-sim boot exactly these images. All or nothing."""
    parent = os.path.dirname(os.path.abspath(out_dir))
    os.makedirs(parent, exist_ok=True)
    if os.path.exists(out_dir) and os.listdir(out_dir) and not os.path.exists(os.path.join(out_dir, "fleet.json")):
        raise FlashError("--emit %s: the directory is not empty and holds no fleet.json: refusing to replace it" % out_dir, 2)
    tmp = tempfile.mkdtemp(prefix=".emit-", dir=parent)
    sim_args = []
    for node in plan["nodes"]:
        d = os.path.join(tmp, "node-%s" % node["id"])
        os.makedirs(d)
        shutil.copyfile(node["image_path"], os.path.join(d, "flash.hex"))
        elf = os.path.splitext(node["image_path"])[0] + ".elf"
        if os.path.isfile(elf):   # its log text, for alley-sim and alley monitor (docs/debugging.md)
            shutil.copyfile(elf, os.path.join(d, "flash.elf"))
        shutil.copyfile(node["eeprom_path"], os.path.join(d, "eeprom.hex"))
        final = os.path.join(os.path.abspath(out_dir), "node-%s" % node["id"])
        sim_args += ["--image=%s=%s/flash.hex" % (node["id"], final), "--eeprom=%s=%s/eeprom.hex" % (node["id"], final)]
    public = {k: v for k, v in plan.items()}
    public["nodes"] = [{k: v for k, v in n.items() if not k.endswith("_path")} for n in plan["nodes"]]
    with open(os.path.join(tmp, "fleet.json"), "w") as f:
        json.dump(public, f, indent=2)
    with open(os.path.join(tmp, "alley-sim.args"), "w") as f:
        f.write("\n".join(sim_args) + "\n")
    if os.path.exists(out_dir):
        shutil.rmtree(out_dir)
    os.rename(tmp, out_dir)


class Manifest:
    """What was written where, rewritten (atomically) after every node, so --resume finds it
    even when a batch is cut short."""

    def __init__(self, path, plan, args):
        self.path = path
        self.data = {"scenario": plan["scenario"], "run": args.run, "roster": args.roster,
                     "programmer": args.programmer, "nodes": {}}

    @staticmethod
    def load(path):
        try:
            with open(path) as f:
                return json.load(f)
        except OSError:
            raise FlashError("--resume: no manifest at %s (flash the fleet once without --resume first)" % path, 2)
        except ValueError:
            raise FlashError("--resume: the manifest %s is not JSON" % path, 2)

    def record(self, node, result, reason=""):
        self.data["nodes"][str(node["id"])] = {
            "id": node["id"], "label": node.get("label", ""), "port": node["port"], "role": node["role"],
            "image": os.path.basename(node["image_path"]), "image_sha256": node["image_sha256"],
            "eeprom_sha256": node["eeprom_sha256"], "result": result, "reason": reason,
            "time": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
        self.save()

    def save(self):
        os.makedirs(os.path.dirname(os.path.abspath(self.path)), exist_ok=True)
        tmp = self.path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(self.data, f, indent=2)
        os.replace(tmp, self.path)
