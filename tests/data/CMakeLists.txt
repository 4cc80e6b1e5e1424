thor_add_test(data_test SOURCES demonstrations_test.cc minari_test.cc LABELS unit)
# the test writes malformed files with the HDF5 C API
target_include_directories(data_test PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(data_test PRIVATE ${HDF5_C_LIBRARIES})
