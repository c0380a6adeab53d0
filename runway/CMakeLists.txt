# Runway profiles arrive with the time-domain issue; the target exists so the layering is fixed.
add_library(taxi_runway INTERFACE)
target_include_directories(taxi_runway INTERFACE ${PROJECT_SOURCE_DIR})
