# The object model: a triangle mesh in metres in the object frame O, read from PLY (ASCII or binary), by path or by
# the name of a shared asset (plugins/assets), with its bounding box. The vision stages, the
# controller's box footprint, the metrics and the code building all read the object through it.
add_library(pushflow_object_model STATIC ply_reader.cpp object_model.cpp triangle_mesh.cpp mesh_ray_caster.cpp)
add_library(pushflow::object_model ALIAS pushflow_object_model)
target_include_directories(pushflow_object_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_object_model PUBLIC pushflow::sdk Eigen3::Eigen PRIVATE pushflow_warnings)

pushflow_add_test(NAME object_model_test SOURCES test/ply_reader_test.cpp LIBS pushflow_object_model)
