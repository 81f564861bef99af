// The built-in profiles: PICKLINE_PROFILE(name, factory, summary). One line per profile; the
// factory is defined in the profile's own file under firmware/app/profiles/.
PICKLINE_PROFILE("inspect", makeInspectProfile,
                 "valid depth, depth min/median/max in the working range, label histogram")
PICKLINE_PROFILE("litchi_branch", makeLitchiBranchProfile,
                 "litchi fruit-bearing branches: one 3D picking line per branch (litchi paper)")
PICKLINE_PROFILE("guava_pose", makeGuavaPoseProfile,
                 "guava fruits: centre, radius and approach pose to the mother branch (guava paper)")
PICKLINE_PROFILE("citrus_fruit", makeCitrusFruitProfile,
                 "citrus fruits: centre and diameter per fruit (citrus paper)")
PICKLINE_PROFILE("bunch_survey", makeBunchSurveyProfile,
                 "litchi far survey: fruit detector, bunches, picking order, close-range viewpoints (long/close paper)")
PICKLINE_PROFILE("stem_close", makeStemCloseProfile,
                 "litchi close shot: point + line on the fruit-bearing stem, picking point at its top (long/close paper)")
