#!/usr/bin/env python3
"""Writes a pcap (LINKTYPE 195, FCS included) of secured alley frames, made here with OpenSSL's
AES-CCM (python3-cryptography), to check that Wireshark decrypts the frame format of
docs/security.md: 802.15.4-2006 frames, key id mode 1, CCM* nonce = the sender's EUI-64
A1:00:00:00:00:00:HH:LL, frame counter, level (both MSB first).

The CCM* here is first checked against IEEE 802.15.4-2006 Annex C.2.1 (beacon, MIC-64) and
C.2.3 (MAC command, ENC-MIC-64); those two frames are written too (key id mode 0, extended
source). Prints one line per frame on stdout: `FRAME_NO LEVEL SRC COUNTER PLAINTEXT_HEX`.

usage: secured_pcap.py --keys FLEET_KEY_FILE --out FILE [--tamper N]
(--tamper N flips a MIC bit of the N-th alley frame, 1-based: that frame must fail its check).
"""
import argparse
import struct
import sys
import tomllib

from cryptography.hazmat.primitives.ciphers.aead import AESCCM

MIC_LEN = {0: 0, 1: 4, 2: 8, 3: 16, 4: 0, 5: 4, 6: 8, 7: 16}
ALLEY_PAN = 0xA11E
FCF_SECURED = 0x0001 | 0x0008 | 0x0040 | (2 << 10) | (1 << 12) | (2 << 14)   # 0x9849


def crc16_802154(data):
    """The 802.15.4 FCS: CRC-16/ITU-T (x^16 + x^12 + x^5 + 1), reflected, initial value 0."""
    crc = 0
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0x8408 if crc & 1 else crc >> 1
    return struct.pack("<H", crc)


def ccm_star(key, nonce, level, a_data, m_data):
    """CCM* of 802.15.4-2006 7.6.3: returns the secured part after a_data (m or c, then the MIC)."""
    mic = MIC_LEN[level]
    if mic == 0:   # ENC only: CTR mode, which is CCM's keystream; the MIC of a 4-byte run is dropped
        return AESCCM(key, tag_length=4).encrypt(nonce, m_data, b"")[:len(m_data)]
    if level < 4:  # MIC only: everything authenticated, nothing encrypted
        return m_data + AESCCM(key, tag_length=mic).encrypt(nonce, b"", a_data + m_data)
    return AESCCM(key, tag_length=mic).encrypt(nonce, m_data, a_data)


def nonce_of(eui64, counter, level):
    return eui64 + struct.pack(">IB", counter, level)


def annex_c_frames():
    """Annex C.2.1 and C.2.3 of IEEE 802.15.4-2006: (frame without FCS) each, checked here."""
    key = bytes(range(0xC0, 0xD0))
    eui = bytes.fromhex("ACDE480000000001")
    beacon_hdr = bytes.fromhex("08D0842143010000000048DEAC020500000055CF000051525354")
    beacon = beacon_hdr + ccm_star(key, nonce_of(eui, 5, 2), 2, beacon_hdr, b"")
    assert beacon[len(beacon_hdr):].hex() == "223bc1ec841ab553", "CCM* fails Annex C.2.1"
    cmd_hdr = bytes.fromhex("2BDC842143020000000048DEACFFFF010000000048DEAC0605000000")
    cmd = cmd_hdr + b"\x01" + ccm_star(key, nonce_of(eui, 5, 6), 6, cmd_hdr + b"\x01", b"\xCE")
    assert cmd[len(cmd_hdr):].hex() == "01d84fde529061f9c6f1", "CCM* fails Annex C.2.3"
    return [beacon, cmd]


def alley_frame(key, key_index, level, seq, src, counter, message):
    """One secured alley broadcast (docs/security.md): MAC header, aux header, message, MIC."""
    mhr = struct.pack("<HBHHH", FCF_SECURED, seq, ALLEY_PAN, 0xFFFF, src)
    aux = struct.pack("<BIB", 0x08 | level, counter, key_index)
    eui = bytes([0xA1, 0, 0, 0, 0, 0, src >> 8, src & 0xFF])
    return mhr + aux + ccm_star(key, nonce_of(eui, counter, level), level, mhr + aux, message)


def write_pcap(path, frames):
    with open(path, "wb") as f:
        f.write(struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, 256, 195))
        for i, fr in enumerate(frames):
            data = fr + crc16_802154(fr)
            f.write(struct.pack("<IIII", 1 + i // 10, (i % 10) * 100000, len(data), len(data)) + data)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--keys", required=True, help="fleet key file: [fleet] key, key_index")
    ap.add_argument("--out", required=True)
    ap.add_argument("--tamper", type=int, default=0)
    a = ap.parse_args()
    with open(a.keys, "rb") as f:
        fleet = tomllib.load(f)["fleet"]
    key, key_index = bytes.fromhex(fleet["key"]), fleet["key_index"]
    frames = annex_c_frames()
    # Flood-message-like payloads (origin, epoch, seq, hops, type, body) from the robots and the
    # assistance node (1254: the assistance node of a second alley, alley-sim --alleys 2), at the
    # two levels the firmware offers (5 = ENC-MIC-32, 1 = MIC-32), then the other MIC lengths.
    plan = [(5, 1, 7), (5, 2, 8), (1, 3, 9), (5, 254, 300), (1, 254, 301), (5, 1254, 0xFFFFFFFE),
            (2, 1, 10), (3, 2, 11), (6, 3, 12), (7, 254, 302)]
    for n, (level, src, counter) in enumerate(plan, start=1):
        message = bytes([src & 0xFF, 1, n, 3, 0x20 + n]) + bytes(range(n, n + 6 + 2 * n))
        fr = bytearray(alley_frame(key, key_index, level, n, src, counter, message))
        if n == a.tamper:
            fr[-1] ^= 0x01
        frames.append(bytes(fr))
        print(len(frames), level, src, counter, message.hex())
    write_pcap(a.out, frames)
    return 0


if __name__ == "__main__":
    sys.exit(main())
