# pickline::fitting: PCA picking lines (litchi paper Sec. II-B-4) with a deterministic 3x3 eigen-solve.
add_library(pickline_fitting STATIC
  jacobi_eigen.cpp
  pca_line.cpp)
add_library(pickline::fitting ALIAS pickline_fitting)
pickline_target_defaults(pickline_fitting)
target_link_libraries(pickline_fitting PUBLIC pickline::core)
