#include "firmware/app/profile_settings.hpp"

namespace pickline {

std::vector<SectionBinding> bindProfileSections(ProfileSettings& settings) {
    return {bindSection(litchiBranchSection(), settings.litchiBranch),
            bindSection(guavaPoseSection(), settings.guavaPose),
            bindSection(citrusFruitSection(), settings.citrusFruit),
            bindSection(bunchSurveySection(), settings.bunchSurvey),
            bindSection(stemCloseSection(), settings.stemClose),
            bindSection(gmmSection(), settings.gmm)};
}

std::vector<const SectionSpec*> profileSections() {
    return {&litchiBranchSection(), &guavaPoseSection(), &citrusFruitSection(), &bunchSurveySection(), &stemCloseSection(), &gmmSection()};
}

}  // namespace pickline
