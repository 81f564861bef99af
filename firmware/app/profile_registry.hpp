// Profiles by name. The table is generated from profile_list.inc, one line per profile.
#pragma once

#include <memory>
#include <span>
#include <string_view>

#include "firmware/app/profile.hpp"
#include "firmware/app/profile_settings.hpp"

namespace pickline {

struct ProfileEntry {
    const char* name;
    const char* summary;                 // one line for --help
    // Start-up only: allocates the profile object, with its configuration section.
    std::unique_ptr<Profile> (*make)(const ProfileSettings& settings);
};

std::span<const ProfileEntry> profileRegistry() noexcept;
// Null when no profile has that name.
const ProfileEntry* findProfile(std::string_view name) noexcept;

}  // namespace pickline
