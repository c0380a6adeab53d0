# Measured-versus-simulated comparison and diagnosis arrive with the diagnosis issue.
add_library(taxi_validation INTERFACE)
target_include_directories(taxi_validation INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(taxi_validation INTERFACE taxi_solvers)
