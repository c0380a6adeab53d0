file(GLOB TAXI_GEAR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(taxi_gear ${TAXI_GEAR_SOURCES})
target_include_directories(taxi_gear PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(taxi_gear PRIVATE taxi_warnings)
