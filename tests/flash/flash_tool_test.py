#!/usr/bin/env python3
"""alley_flash.py without avrdude: its reading of avrdude 7.1's messages (texts
captured from real runs against alley-programmer and without hardware). The
roster is alley-eeprom's (tests/flash/fleet_test.py)."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "flash"))
import alley_flash as af  # noqa: E402


def explain(text):
    return af.explain_avrdude_failure(text, "usb", "avrispmkII")


class AvrdudeMessages(unittest.TestCase):
    def test_no_usb_programmer(self):
        m = explain("avrdude error: unable to open programmer avrispmkII on port usb\n\navrdude done.  Thank you.\n")
        self.assertIn("no programmer 'avrispmkII' answering on usb", m)

    def test_no_serial_port(self):
        m = explain("avrdude OS error: cannot open port /dev/ttyUSB0: No such file or directory\n"
                    "avrdude error: unable to open programmer stk500v1 on port /dev/ttyUSB0\n")
        self.assertIn("no programmer", m)

    def test_wrong_signature(self):
        m = explain("avrdude: device signature = 0x1e9602 (probably m64)\n"
                    "avrdude error: expected signature for ATmega128 is 1E 97 02\n")
        self.assertIn("wrong part: signature 0x1e9602", m)

    def test_dead_target_signature(self):
        m = explain("avrdude: device signature = 0x000000\navrdude error: Yikes!  Invalid device signature.\n")
        self.assertIn("no answer from the ATmega128", m)

    def test_verify_mismatch_names_memory_and_byte(self):
        m = explain("avrdude: verifying flash memory against fw.hex\navrdude warning: verification mismatch\n"
                    "        device 0x72 != input 0x73 at addr 0x0123 (error)\navrdude error: verification mismatch\n")
        self.assertEqual(m.split(" (")[0], "verify failed: flash byte 0x0123 reads back 0x72 but the image has 0x73")

    def test_unknown_failure_quotes_avrdude(self):
        self.assertEqual(explain("avrdude error: something new\n"), "avrdude failed: avrdude error: something new")


if __name__ == "__main__":
    unittest.main()
