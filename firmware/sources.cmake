# Firmware source lists, shared by the AVR build and the host build so both
# compile the same files. Paths are relative to firmware/.
set(ALLEY_FW_CORE_SOURCES
  core/node_config.cpp
  core/experiment_config.cpp
  core/journal.cpp
  core/boot_record.cpp
  core/key_store.cpp
)
# The narrow-alley game model (plain C++14, no HAL): the decision the robot makes and
# the world rules the Monte Carlo runner uses.
set(ALLEY_FW_GAME_SOURCES
  game/stage_game.cpp
  game/decision.cpp
  game/world.cpp
  game/world_pair.cpp
)
# 802.15.4 framing, flooding and the network messages: plain logic, no HAL.
set(ALLEY_FW_NET_SOURCES
  net/frame.cpp
  net/messages.cpp
)
