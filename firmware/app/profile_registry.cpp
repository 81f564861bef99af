#include "firmware/app/profile_registry.hpp"

namespace pickline {

#define PICKLINE_PROFILE(name, factory, summary) \
    std::unique_ptr<Profile> factory(const ProfileSettings& settings);
#include "firmware/app/profile_list.inc"
#undef PICKLINE_PROFILE

namespace {

#define PICKLINE_PROFILE(name, factory, summary) ProfileEntry{name, summary, &factory},
constexpr ProfileEntry kProfiles[] = {
#include "firmware/app/profile_list.inc"
};
#undef PICKLINE_PROFILE

}  // namespace

std::span<const ProfileEntry> profileRegistry() noexcept { return kProfiles; }

const ProfileEntry* findProfile(std::string_view name) noexcept {
    for (const ProfileEntry& e : kProfiles) {
        if (name == e.name) return &e;
    }
    return nullptr;
}

}  // namespace pickline
