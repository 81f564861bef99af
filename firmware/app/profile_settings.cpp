#include "firmware/app/profile_settings.hpp"

namespace pickline {

std::vector<SectionBinding> bindProfileSections(ProfileSettings& settings) {
    return {bindSection(litchiBranchSection(), settings.litchiBranch),
            bindSection(guavaPoseSection(), settings.guavaPose)};
}

std::vector<const SectionSpec*> profileSections() { return {&litchiBranchSection(), &guavaPoseSection()}; }

}  // namespace pickline
