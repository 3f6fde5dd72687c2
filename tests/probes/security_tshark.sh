#!/usr/bin/env bash
# security_tshark.sh SIM PROBES_DIR WORK: runs probe.security's two nodes with a capture and has
# tshark decrypt it with the probe's key (C0..CF, key index 1) and node 1's extended address:
# the first frame's payload must come out as the probe sent it ("secured!" 12 34) with its MIC
# accepted, the second (secured under another key) must not decrypt.
set -euo pipefail
sim="$1"; probes="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
"$sim" -n 2 --radio line -d 1 -q -o "$work/run" --pcap "$work/a.pcap" \
  --image "1=$probes/probe-security.elf" --image "2=$probes/probe-security-rx.elf" > "$work/sim.out" 2>&1 \
  || { cat "$work/sim.out" >&2; echo "FAIL: alley-sim" >&2; exit 1; }
tshark -r "$work/a.pcap" -V -x \
  -o 'uat:ieee802154_keys:"C0C1C2C3C4C5C6C7C8C9CACBCCCDCECF","1","No hash"' \
  -o 'uat:802154_addresses:"0x0001","0x2222",A100000000000001' > "$work/tshark.txt" 2> "$work/tshark.err" \
  || { cat "$work/tshark.err" >&2; echo "FAIL: tshark" >&2; exit 1; }
frames=$(grep -c '^Frame [0-9]*:' "$work/tshark.txt" || true)
[[ $frames == 2 ]] || { echo "FAIL: $frames frames in the capture, want 2" >&2; exit 1; }
# Frame 1: the decrypted payload tab holds the plaintext.
plain=$(awk '/^Decrypted IEEE 802.15.4 payload/{getline; print; exit}' "$work/tshark.txt")
[[ $plain == *"73 65 63 75 72 65 64 21 12 34"* ]] || { echo "FAIL: frame 1 not decrypted: $plain" >&2; exit 1; }
# Frame 1's MIC passes: tshark flags a failed check as "can't decrypt".
if awk '/^Frame 1:/{f=1} /^Frame 2:/{f=0} f' "$work/tshark.txt" | grep -q "can't decrypt"; then
  echo "FAIL: frame 1's MIC not accepted" >&2; exit 1
fi
# Frame 2: no key opens it.
awk '/^Frame 2:/{f=1} f' "$work/tshark.txt" | grep -q "can't decrypt" \
  || { echo "FAIL: frame 2 (another key) decrypted" >&2; exit 1; }
echo "tshark: frame 1 decrypted and authenticated, frame 2 refused"
