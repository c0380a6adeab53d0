file(GLOB TAXI_MODAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(taxi_modal ${TAXI_MODAL_SOURCES})
target_include_directories(taxi_modal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(taxi_modal PUBLIC Eigen3::Eigen PRIVATE taxi_warnings)
