# pickline::fitting: PCA picking lines (litchi paper Sec. II-B-4) with a deterministic 3x3 eigen-solve;
# sphere fits and RANSAC 3D line segments (guava paper Sec. 2.2.2-2.2.3).
add_library(pickline_fitting STATIC
  jacobi_eigen.cpp
  pca_line.cpp
  ransac_segments.cpp
  sphere_fit.cpp)
add_library(pickline::fitting ALIAS pickline_fitting)
pickline_target_defaults(pickline_fitting)
target_link_libraries(pickline_fitting PUBLIC pickline::core)
