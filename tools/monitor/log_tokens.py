"""The log tokens of our robot images back to their text, from the image's ELF.

On the chip, core::Log sends each log string (HAL_FLASH_STR) as three bytes: ESCAPE, then the
string's offset in the ELF section SECTION (not loaded into flash) in two bytes of 7 bits, top
bit set (firmware/core/log_token.hpp, the one definition; these constants are the same).
Numbers and single characters come as text. Stdlib only: the ELF's section table is read here.
"""
import struct

ESCAPE = 0x1E
SECTION = b".alley_log"
TOKEN_BYTES = 3


class ImageError(Exception):
    pass


def read_section(path, name=SECTION):
    """The bytes of section `name` of the ELF32 little-endian file at `path`, or None without it."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise ImageError("%s: %s" % (path, e.strerror))
    if data[:4] != b"\x7fELF" or data[4] != 1 or data[5] != 1:
        raise ImageError("%s: not a 32-bit little-endian ELF file (an AVR image)" % path)
    try:
        shoff, = struct.unpack_from("<I", data, 0x20)
        shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x2E)
        headers = [struct.unpack_from("<IIIIII", data, shoff + i * shentsize) for i in range(shnum)]
        names_at = headers[shstrndx][4]
        for sh_name, _type, _flags, _addr, offset, size in headers:
            end = data.index(b"\0", names_at + sh_name)
            if data[names_at + sh_name:end] == name:
                if offset + size > len(data):
                    raise ImageError("%s: section %s runs past the end of the file" % (path, name.decode()))
                return data[offset:offset + size]
    except (struct.error, IndexError, ValueError):
        raise ImageError("%s: a truncated or damaged ELF section table" % path)
    return None


class LogText:
    """The strings of one image by offset; expand() turns a line's bytes into its text."""

    def __init__(self, section, image):
        self.image = image
        self.strings = {}
        start = 0
        for i, b in enumerate(section or b""):
            if b == 0:
                self.strings[start] = section[start:i]
                start = i + 1

    @classmethod
    def from_image(cls, path):
        return cls(read_section(path), path)

    def unknown(self, offset):
        return ("<log token 0x%04x unknown to %s: another image?>" % (offset, self.image)).encode()

    def expand(self, raw):
        """A line's bytes with every complete token replaced by its string (bytes)."""
        out, i = bytearray(), 0
        while i < len(raw):
            b = raw[i]
            tail = raw[i + 1:i + TOKEN_BYTES]
            if b == ESCAPE and len(tail) == 2 and all(t & 0x80 for t in tail):
                offset = ((tail[0] & 0x7F) << 7) | (tail[1] & 0x7F)
                text = self.strings.get(offset)
                out += text if text is not None else self.unknown(offset)
                i += TOKEN_BYTES
            else:
                out.append(b)
                i += 1
        return bytes(out)
