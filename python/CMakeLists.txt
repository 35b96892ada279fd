# The `vfit` Python module: build/python/vfit.*.so (import with PYTHONPATH=build/python).
set(PYBIND11_FINDPYTHON ON)
pybind11_add_module(vfit_python vfit_module.cpp)
set_target_properties(vfit_python PROPERTIES OUTPUT_NAME vfit LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(vfit_python PRIVATE vfit::pipeline vfit::fit vfit::sim vfit::refine vfit::learn vfit::body)
