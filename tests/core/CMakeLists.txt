pickline_test(pickline_core_tests
  SOURCES alloc_guard_test.cpp arena_test.cpp camera_model_test.cpp error_test.cpp
          fixed_vector_test.cpp image_view_test.cpp point_cloud_test.cpp random_test.cpp
          rigid_transform_test.cpp sha256_test.cpp
  LIBS pickline::core)
