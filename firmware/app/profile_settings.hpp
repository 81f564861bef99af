// The configuration sections of the profiles ([litchi_branch], ...), one settings struct per
// profile. The app binds them all before reading the configuration, so every section is checked
// whichever profile runs, and hands them to the profile it makes.
#pragma once

#include <vector>

#include "firmware/app/profiles/bunch_survey_settings.hpp"
#include "firmware/app/profiles/guava_pose_settings.hpp"
#include "firmware/app/profiles/citrus_fruit_settings.hpp"
#include "firmware/app/profiles/litchi_branch_settings.hpp"
#include "firmware/app/profiles/stem_close_settings.hpp"
#include "firmware/app/segmenters/gmm_settings.hpp"
#include "firmware/config/config_schema.hpp"

namespace pickline {

struct ProfileSettings {
    LitchiBranchSettings litchiBranch;
    GuavaPoseSettings guavaPose;
    CitrusFruitSettings citrusFruit;
    BunchSurveySettings bunchSurvey;
    StemCloseSettings stemClose;
    GmmSettings gmm;  // [gmm]: the segmenter's section, bound like a profile's
};

// Start-up only.
std::vector<SectionBinding> bindProfileSections(ProfileSettings& settings);
std::vector<const SectionSpec*> profileSections();

}  // namespace pickline
