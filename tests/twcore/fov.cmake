twmock_test(test_twcore_fov
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_field_of_view.cpp
  LIBS twcore_base twcore_tw)
