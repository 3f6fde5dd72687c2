#!/usr/bin/env bash
# tshark (Debian's Wireshark 4.0) decrypts secured alley frames with the profile that
# `alley wireshark-keys` writes from the fleet key file (docs/security.md, "Reading a secured
# capture in Wireshark"):
#  1. a synthetic capture (tests/integration/secured_pcap.py: OpenSSL's AES-CCM, checked there
#     against IEEE 802.15.4-2006 Annex C): every secured frame of every level decrypts with its
#     MIC verified and shows the message bytes; a frame with a flipped MIC bit, and every frame
#     under a wrong key, does not; the Annex C frames decrypt with the Annex C key;
#  2. the key table is mode 0600 and the tool never prints the key;
#  3. a secured test-bed run (alley-sim --keys, 30 simulated seconds): every secured frame of
#     its capture decrypts with its MIC verified (skipped, exit 77, if alley-sim has no --keys).
# usage: tshark_decrypt_test.sh ALLEY_SIM CHECKOUT WORK_DIR
set -euo pipefail
sim="$1"; root="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v tshark >/dev/null || { echo "tshark not installed (./alley setup)"; exit 77; }
py=/usr/bin/python3   # Debian's python3 and python3-cryptography (tools/deps.txt)
export WIRESHARK_CONFIG_DIR="$work/wireshark"   # never the user's own profiles
keys="$root/scenarios/keys/demo.toml"
if [[ ! -f "$keys" ]]; then   # a key of this test's own until the demo key file exists
  keys="$work/test-key.toml"
  printf '[fleet]\nkey = "%s"\nkey_index = 1\nlevel = 5\n' "$(od -An -N16 -tx1 /dev/urandom | tr -d ' \n')" > "$keys"
fi
key_hex=$("$py" -c 'import sys, tomllib; print(tomllib.load(open(sys.argv[1], "rb"))["fleet"]["key"].lower())' "$keys")
# Alley payloads are no 6LoWPAN, LwMesh or ZigBee: their heuristic dissectors would claim some.
no_heur=(--disable-heuristic 6lowpan_wlan --disable-heuristic lwm_wlan
         --disable-heuristic zbee_nwk_gp_wlan --disable-heuristic zbee_nwk_wpan)
fields=(-T fields -e frame.number -e wpan.src16 -e wpan.aux_sec.sec_level -e wpan.key_number -e data.data
        -e _ws.expert.message)
ts() { tshark -C alley "${no_heur[@]}" "$@" 2>/dev/null; }

# The profile: written, key table 0600, the key on no output of the tool.
"$py" "$root/tools/wireshark/alley_wireshark_keys.py" --keys "$keys" --scenario "$root/scenarios/testbed-3.toml" \
  --alleys 2 >"$work/tool.out" 2>"$work/tool.err" || fail "alley wireshark-keys failed: $(cat "$work/tool.err")"
profile="$WIRESHARK_CONFIG_DIR/profiles/alley"
[[ "$(stat -c %a "$profile/ieee802154_keys")" == 600 ]] || fail "key table mode $(stat -c %a "$profile/ieee802154_keys")"
grep -qi "$key_hex" "$profile/ieee802154_keys" || fail "the key is not in the key table"
! grep -qi "$key_hex" "$work/tool.out" "$work/tool.err" || fail "alley wireshark-keys printed the key"
[[ ! -s "$work/tool.out" ]] || fail "alley wireshark-keys wrote on stdout: $(cat "$work/tool.out")"

# 1. The synthetic capture: frame number, level, source, counter, plaintext of each alley frame.
"$py" "$root/tests/integration/secured_pcap.py" --keys "$keys" --out "$work/synthetic.pcap" > "$work/plain.txt"
n_alley=$(wc -l < "$work/plain.txt")
(( n_alley == 10 )) || fail "$n_alley alley frames made, 10 expected"
ts -r "$work/synthetic.pcap" "${fields[@]}" > "$work/decoded.txt"
while read -r no level src counter plain; do
  # tab-separated fields, some empty: awk, not read, keeps them apart
  verdict=$(awk -F'\t' -v n="$no" -v l="$level" -v s="$src" -v p="$plain" '$1 == n {
      if ($4 == "" || $6 != "") print "not decrypted: " ($6 == "" ? "no key verifies the MIC" : $6)
      else if ($5 != p) print "payload " $5 ", sent " p
      else if ($2 + 0 != s + 0 || $3 + 0 != l) print "source " $2 " level " $3 ", sent " s " " l
      else print "ok"; found = 1 } END { if (!found) print "missing" }' "$work/decoded.txt")
  [[ "$verdict" == ok ]] || fail "frame $no (level $level from $src, counter $counter): $verdict"
done < "$work/plain.txt"
echo "synthetic capture: $n_alley secured frames (levels 1, 2, 3, 5, 6, 7) decrypted, MIC ok, payload as sent"

# A flipped MIC bit: that frame fails its check (no key verifies it), its neighbours do not.
"$py" "$root/tests/integration/secured_pcap.py" --keys "$keys" --out "$work/tampered.pcap" --tamper 2 >/dev/null
ts -r "$work/tampered.pcap" "${fields[@]}" > "$work/tampered.txt"
awk -F'\t' '$1 == 4 && $4 == "" {bad = 1} $1 == 3 && $4 != "" {ok = 1} END {exit !(bad && ok)}' "$work/tampered.txt" ||
  fail "the tampered frame 4 decrypted, or frame 3 did not: $(sed -n 3,4p "$work/tampered.txt")"
# A wrong key (the fleet key with its last bit flipped) decrypts nothing.
wrong=$(printf '%s%x' "${key_hex:0:31}" $(( 0x${key_hex:31:1} ^ 1 )))
WIRESHARK_CONFIG_DIR="$work/empty" tshark "${no_heur[@]}" -r "$work/synthetic.pcap" "${fields[@]}" \
  -o "uat:ieee802154_keys:\"$wrong\",\"1\",\"No hash\"" \
  -o 'uat:802154_addresses:"0x0001","0xa11e",a100000000000001' 2>/dev/null > "$work/wrong.txt"
[[ $(awk -F'\t' '$4 != ""' "$work/wrong.txt" | wc -l) == 0 ]] || fail "frames decrypted under a wrong key"
# Annex C.2.1 (beacon, MIC-64) and C.2.3 (command, ENC-MIC-64): tshark agrees with the standard.
ts -r "$work/synthetic.pcap" "${fields[@]}" -o 'uat:ieee802154_keys:"c0c1c2c3c4c5c6c7c8c9cacbcccdcecf","0","No hash"' \
  -c 2 > "$work/annex_c.txt"
[[ $(awk -F'\t' '$4 != "" && $6 == ""' "$work/annex_c.txt" | wc -l) == 2 ]] || fail "Annex C frames: $(cat "$work/annex_c.txt")"
echo "tampered MIC and wrong key: not decrypted; Annex C.2.1 and C.2.3: decrypted"
# --tshark-options: the same tables as options, with no profile at all.
opts=$("$py" "$root/tools/wireshark/alley_wireshark_keys.py" --keys "$keys" --scenario "$root/scenarios/testbed-3.toml" \
       --alleys 2 --tshark-options)
WIRESHARK_CONFIG_DIR="$work/empty" eval "tshark $opts -r '$work/synthetic.pcap' ${fields[*]}" 2>/dev/null > "$work/options.txt"
[[ $(awk -F'\t' '$2 != "" && $4 != "" && $6 == ""' "$work/options.txt" | wc -l) == "$n_alley" ]] ||
  fail "with --tshark-options: $(cat "$work/options.txt")"

# 3. A secured test-bed run of the firmware.
[[ "$("$sim" --help 2>&1)" == *--keys* ]] || { echo "SKIP: alley-sim has no --keys yet (secured firmware)"; exit 77; }
"$sim" --scenario "$root/scenarios/testbed-3.toml" --keys "$keys" --set time_limit_s=30 -q -o "$work/run" \
  >"$work/run.out" 2>"$work/run.err" || [[ $? == 3 ]] || fail "alley-sim: $(cat "$work/run.err")"
cp "$work/run/radio.pcap" "$work/run.pcap"
ts -r "$work/run.pcap" -Y wpan.security "${fields[@]}" > "$work/run.txt"
secured=$(wc -l < "$work/run.txt")
(( secured > 20 )) || fail "only $secured secured frames in the run's capture"
failed=$(awk -F'\t' '$4 == "" || $6 != ""' "$work/run.txt" | wc -l)
(( failed == 0 )) || fail "$failed of $secured secured frames not decrypted: $(awk -F'\t' '$4 == "" || $6 != ""' "$work/run.txt" | head -3)"
# Each payload in the clear is an alley message (firmware/net/messages.hpp): format version 2,
# type slot (1) or state (2) (bit 7: leaving), an origin of the test-bed (1, 2, 3, 254).
not_alley=$("$py" -c '
import sys
bad = 0
for line in open(sys.argv[1]):
    m = bytes.fromhex(line.rstrip("\n").split("\t")[4])
    bad += len(m) < 7 or m[0] != 2 or m[1] & 0x7F not in (1, 2) or int.from_bytes(m[2:4], "little") not in (1, 2, 3, 254)
print(bad)' "$work/run.txt")
(( not_alley == 0 )) || fail "$not_alley decrypted payloads are no alley message: $(awk -F'\t' '{print $5}' "$work/run.txt" | head -3)"
plain_frames=$(ts -r "$work/run.pcap" -Y '!wpan.security && wpan.frame_type == 1' | wc -l)
(( plain_frames == 0 )) || fail "$plain_frames unsecured data frames in a secured run"
echo "secured test-bed run: $secured secured frames, all decrypted with MIC ok, each an alley message"
