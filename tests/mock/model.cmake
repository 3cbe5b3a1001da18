twmock_test(test_mock_model
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_model_fields.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_model_sampling.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_model_analytic_maps.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_response_model.cpp
  LIBS mock_model mock_response)
