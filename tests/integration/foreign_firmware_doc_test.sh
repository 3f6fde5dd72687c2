#!/usr/bin/env bash
# foreign_firmware_doc_test.sh SOURCE_DIR BUILD_DIR WORK: every ```sh block of
# docs/foreign-firmware.md runs as written, in order, in a scratch copy of the checkout in WORK
# (tools/check/doc_examples.py --keep), and what they made is what the page says.
set -euo pipefail
src="$1"; bin="$2"; work="$3"
command -v tshark >/dev/null || { echo "FAIL: tshark not installed (./alley setup installs it)" >&2; exit 1; }
# The blocks run as docs.examples runs them (tools/check/doc_examples.py), the scratch copy kept.
python3 "$src/tools/check/doc_examples.py" --root "$src" --build "$bin" --keep "$work" docs/foreign-firmware.md \
  || { echo "FAIL: a command of docs/foreign-firmware.md failed" >&2; exit 1; }
cd "$work"
grep -q "PASS heard-peer-unicast" runs/pair/node-1.log || { echo "FAIL: the pair's node 1 did not hear its peer" >&2; exit 1; }
[[ $(tr -d '\r' < runs/beacon-100.eeprom.hex) == $':07000000640065000F2200FF\n:00000001FF' ]] || { echo "FAIL: beacon-100.eeprom.hex is not as the doc shows" >&2; exit 1; }
echo "docs/foreign-firmware.md: every command ran"
