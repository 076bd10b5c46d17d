// dbm — library version.
#pragma once

#define DBM_VERSION_MAJOR 0
#define DBM_VERSION_MINOR 1
#define DBM_VERSION_PATCH 0

namespace dbm {
inline constexpr const char* version = "0.1.0";
}
