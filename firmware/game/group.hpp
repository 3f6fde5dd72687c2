#pragma once
// The alley's two groups: the game model's vocabulary, and what a node's configuration block
// stores (core/node_config.hpp: 0 E, 1 W). One type for both.
#include <stdint.h>

namespace game {

enum class Group : uint8_t { kEast = 0, kWest = 1 };
inline Group opposite(Group g) { return g == Group::kEast ? Group::kWest : Group::kEast; }
inline char group_letter(Group g) { return g == Group::kEast ? 'E' : 'W'; }

}  // namespace game
