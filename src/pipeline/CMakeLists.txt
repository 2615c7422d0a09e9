# frlio_pipeline (placeholder until its sources land)
add_library(frlio_pipeline INTERFACE)
target_include_directories(frlio_pipeline INTERFACE ${PROJECT_SOURCE_DIR}/src)
