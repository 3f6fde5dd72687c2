/* The robot images' log text (HAL_FLASH_STR in hal/include/hal/flash_string.hpp) in a
   section of its own that is not loaded into flash (INFO), at address 0: a string's address
   is its offset there, the token core::Log sends (firmware/core/log_token.hpp). Added to
   avr-gcc's default script: placed before .text, this rule takes those sections first. */
SECTIONS
{
  .alley_log 0 (INFO) : { *(.progmem.data.*alley_log_text_*) }
}
INSERT BEFORE .text;
