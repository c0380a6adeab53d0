# Measured-versus-simulated comparison and the diagnosis (docs/diagnosis.md).
file(GLOB TAXI_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(taxi_validation ${TAXI_VALIDATION_SOURCES})
target_include_directories(taxi_validation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(taxi_validation PUBLIC taxi_solvers PRIVATE taxi_warnings)
