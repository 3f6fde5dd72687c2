#include "core/key_store.hpp"

#include "core/crc16.hpp"

namespace core {

namespace {

void clear(KeyStore& ks) {
    ks.key_index = 0;
    ks.level = 0;
    for (uint8_t& b : ks.key) b = 0;
}

}  // namespace

bool key_store_fields_valid(const KeyStore& ks) { return ks.key_index != 0 && key_level_valid(ks.level); }

void encode_key_store(const KeyStore& ks, uint8_t (&out)[kKeyStoreSize]) {
    out[0] = kKeyStoreMagic;
    out[1] = kKeyStoreVersion;
    out[2] = ks.key_index;
    out[3] = ks.level;
    for (uint8_t i = 0; i < kKeyLength; ++i) out[4 + i] = ks.key[i];
    out[20] = out[21] = 0;
    const uint16_t crc = crc16_ccitt(out, 22);
    out[22] = uint8_t(crc);
    out[23] = uint8_t(crc >> 8);
}

KeyStatus decode_key_store(const uint8_t (&in)[kKeyStoreSize], KeyStore& out) {
    clear(out);
    bool blank = true;
    for (uint8_t b : in) blank = blank && b == 0xFF;
    if (blank) return KeyStatus::Blank;
    if (in[0] != kKeyStoreMagic) return KeyStatus::BadMagic;
    if (in[1] != kKeyStoreVersion) return KeyStatus::BadVersion;
    const uint16_t crc = crc16_ccitt(in, 22);
    if (in[22] != uint8_t(crc) || in[23] != uint8_t(crc >> 8)) return KeyStatus::BadCrc;
    KeyStore ks;
    ks.key_index = in[2];
    ks.level = in[3];
    for (uint8_t i = 0; i < kKeyLength; ++i) ks.key[i] = in[4 + i];
    if (!key_store_fields_valid(ks)) {
        clear(ks);
        return KeyStatus::BadField;
    }
    out = ks;
    clear(ks);
    return KeyStatus::Ok;
}

hal::FlashStr key_status_name(KeyStatus s) {
    switch (s) {
        case KeyStatus::Ok: return HAL_FLASH_STR("ok");
        case KeyStatus::Blank: return HAL_FLASH_STR("blank");
        case KeyStatus::BadMagic: return HAL_FLASH_STR("bad-magic");
        case KeyStatus::BadVersion: return HAL_FLASH_STR("bad-version");
        case KeyStatus::BadCrc: return HAL_FLASH_STR("bad-crc");
        case KeyStatus::BadField: return HAL_FLASH_STR("bad-field");
    }
    return HAL_FLASH_STR("?");
}

}  // namespace core
