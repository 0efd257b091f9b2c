add_executable(detfrac detfrac_main.cpp)
target_link_libraries(detfrac PRIVATE detfrac_lib CLI11::CLI11 detfrac_warnings)
