pushflow_add_plugin(NAME start_region SOURCES start_region.cpp LIBS Eigen3::Eigen)
