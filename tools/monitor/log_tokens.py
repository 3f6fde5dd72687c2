"""The log tokens of our robot images back to their text, from the image's ELF.

On the chip, core::Log sends each log string (HAL_FLASH_STR) as three bytes: ESCAPE, then the
string's offset in the ELF section SECTION (not loaded into flash) in two bytes of 7 bits, top
bit set (firmware/core/log_token.hpp, the one definition; these constants are the same).
Numbers and single characters come as text, but for a format line (core::Log::line): its
string holds "{}" where each number goes, and each comes as a number token, NUMBER + n
(NEGATIVE + n: minus its magnitude), then the magnitude in n bytes of 7 bits, most significant
first, top bit set. Stdlib only: the ELF's section table is read here.
"""
import struct

ESCAPE = 0x1E
SECTION = b".alley_log"
TOKEN_BYTES = 3
NUMBER, NEGATIVE, MAX_NUMBER_BYTES = 0x10, 0x18, 5
PLACEHOLDER = b"{}"


def number_token(raw, i):
    """(text, length) of the number token at raw[i], or None if none starts there."""
    b, n = raw[i], raw[i] & 7
    if (b & 0xF0) != 0x10 or not 1 <= n <= MAX_NUMBER_BYTES:
        return None
    groups = raw[i + 1:i + 1 + n]
    if len(groups) != n or not all(g & 0x80 for g in groups):
        return None
    magnitude = 0
    for g in groups:
        magnitude = (magnitude << 7) | (g & 0x7F)
    return (b"-" if b & 0x08 else b"") + str(magnitude).encode(), 1 + n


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
        """A line's bytes with every complete token replaced by its string (bytes), and the
        numbers of a format line written in its "{}" (one without its number keeps its "{}")."""
        out, i, rest = bytearray(), 0, None   # rest: of a format, after the "{}" to fill next

        def write_format(text):
            at = text.find(PLACEHOLDER)
            if at < 0:
                out.extend(text)
                return None
            out.extend(text[:at])
            return text[at + len(PLACEHOLDER):]

        while i < len(raw):
            b = raw[i]
            tail = raw[i + 1:i + TOKEN_BYTES]
            number = number_token(raw, i)
            if b == ESCAPE and len(tail) == 2 and all(t & 0x80 for t in tail):
                if rest is not None:
                    out += PLACEHOLDER + rest
                offset = ((tail[0] & 0x7F) << 7) | (tail[1] & 0x7F)
                text = self.strings.get(offset)
                if text is None:
                    out += self.unknown(offset)
                    rest = None
                else:
                    rest = write_format(text)
                i += TOKEN_BYTES
            elif number is not None:
                out += number[0]
                if rest is not None:
                    rest = write_format(rest)
                i += number[1]
            else:
                if rest is not None:
                    out += PLACEHOLDER + rest
                    rest = None
                out.append(b)
                i += 1
        if rest is not None:
            out += PLACEHOLDER + rest
        return bytes(out)
