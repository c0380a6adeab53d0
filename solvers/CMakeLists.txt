file(GLOB TAXI_SOLVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(taxi_solvers ${TAXI_SOLVERS_SOURCES})
target_include_directories(taxi_solvers PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(taxi_solvers SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(taxi_solvers
  PUBLIC taxi_cases taxi_modal taxi_gear taxi_runway
  PRIVATE SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::cvodes_shared ${HDF5_C_LIBRARIES} taxi_warnings)
target_compile_definitions(taxi_solvers PRIVATE ${HDF5_DEFINITIONS})
