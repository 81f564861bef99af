# pickline::skeleton: thinning of twig masks to one-pixel skeletons, burr removal and pruning at
# branch points (litchi paper Sec. II-B-2).
add_library(pickline_skeleton STATIC
  branch_pruning.cpp
  burr_removal.cpp
  padded_mask.cpp
  zhang_suen.cpp
  zhang_suen_bitplane.cpp)
add_library(pickline::skeleton ALIAS pickline_skeleton)
pickline_target_defaults(pickline_skeleton)
target_link_libraries(pickline_skeleton PUBLIC pickline::core)
