# One library per crop pipeline, each assembled from the reusable stages.
add_library(pickline_litchi_branch STATIC litchi_branch/litchi_branch_pipeline.cpp
  litchi_branch/line_acceptance.cpp)
add_library(pickline::litchi_branch ALIAS pickline_litchi_branch)
pickline_target_defaults(pickline_litchi_branch)
target_link_libraries(pickline_litchi_branch PUBLIC pickline::registration pickline::morphology
                      pickline::skeleton pickline::clustering pickline::fitting pickline::core)

add_library(pickline_guava_pose STATIC guava_pose/guava_pose_pipeline.cpp)
add_library(pickline::guava_pose ALIAS pickline_guava_pose)
pickline_target_defaults(pickline_guava_pose)
target_link_libraries(pickline_guava_pose PUBLIC pickline::registration pickline::skeleton
                      pickline::clustering pickline::fitting pickline::core)
add_library(pickline_citrus_fruit STATIC
  citrus_fruit/citrus_fruit_pipeline.cpp
  citrus_fruit/hog_descriptor.cpp
  citrus_fruit/rbf_svm.cpp
  citrus_fruit/sphere_fit.cpp
  citrus_fruit/viewpoint_histograms.cpp)
add_library(pickline::citrus_fruit ALIAS pickline_citrus_fruit)
pickline_target_defaults(pickline_citrus_fruit)
target_link_libraries(pickline_citrus_fruit PUBLIC pickline::registration pickline::clustering pickline::core)

add_library(pickline_bunch_survey STATIC
  bunch_survey/bunch_boxes.cpp
  bunch_survey/bunch_survey_pipeline.cpp
  bunch_survey/close_viewpoint.cpp)
add_library(pickline::bunch_survey ALIAS pickline_bunch_survey)
pickline_target_defaults(pickline_bunch_survey)
target_link_libraries(pickline_bunch_survey PUBLIC pickline::detection pickline::registration pickline::clustering
                      pickline::fitting pickline::core)

add_library(pickline_stem_close STATIC
  stem_close/main_fork.cpp
  stem_close/stem_close_pipeline.cpp
  stem_close/stem_line.cpp
  stem_close/stem_mask.cpp)
add_library(pickline::stem_close ALIAS pickline_stem_close)
pickline_target_defaults(pickline_stem_close)
target_link_libraries(pickline_stem_close PUBLIC pickline::instances pickline::detection pickline::registration
                      pickline::morphology pickline::skeleton pickline::fitting pickline::core)
