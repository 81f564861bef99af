// Profiles by name. The table is generated from profile_list.inc, one line per profile.
#pragma once

#include <memory>
#include <span>
#include <string_view>

#include "firmware/app/profile.hpp"

namespace pickline {

struct ProfileEntry {
    const char* name;
    const char* summary;                 // one line for --help
    std::unique_ptr<Profile> (*make)();  // start-up only: allocates the profile object
};

std::span<const ProfileEntry> profileRegistry() noexcept;
// Null when no profile has that name.
const ProfileEntry* findProfile(std::string_view name) noexcept;

}  // namespace pickline
