# pickline::clustering: grid index, DBSCAN and the litchi paper's adaptive DBSCAN (Sec. II-B-3),
# Euclidean clustering (guava paper Sec. 2.2.2) and density peaks (citrus paper Sec. 2.2.3).
add_library(pickline_clustering STATIC
  adaptive_dbscan.cpp
  dbscan.cpp
  density_peaks.cpp
  euclidean_clustering.cpp
  grid_index.cpp)
add_library(pickline::clustering ALIAS pickline_clustering)
pickline_target_defaults(pickline_clustering)
target_link_libraries(pickline_clustering PUBLIC pickline::core)
