illum_test(scene_test SOURCES primitives_test.cpp camera_test.cpp normals_test.cpp subdivision_test.cpp texture_test.cpp
  memory_test.cpp
  LIBS illum_scene)
