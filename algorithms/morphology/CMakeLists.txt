# pickline::morphology: label-map stages before thinning (litchi paper Sec. II-B-2): hole filling
# and removal of fruitless twigs.
add_library(pickline_morphology STATIC
  fruitless_twig_filter.cpp
  hole_fill.cpp
  thick_branch_removal.cpp
  connected_components.cpp)
add_library(pickline::morphology ALIAS pickline_morphology)
pickline_target_defaults(pickline_morphology)
target_link_libraries(pickline_morphology PUBLIC pickline::core)
