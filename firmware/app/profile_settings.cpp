#include "firmware/app/profile_settings.hpp"

namespace pickline {

std::vector<SectionBinding> bindProfileSections(ProfileSettings& settings) {
    return {bindSection(litchiBranchSection(), settings.litchiBranch)};
}

std::vector<const SectionSpec*> profileSections() { return {&litchiBranchSection()}; }

}  // namespace pickline
