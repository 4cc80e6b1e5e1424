if(NOT HDF5_FOUND)
  message(FATAL_ERROR "HDF5 (C) not found: install libhdf5-dev (./setup.sh does)")
endif()
target_sources(thor PRIVATE
  demonstrations.cc
  minari.cc
)
target_include_directories(thor PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(thor PRIVATE ${HDF5_C_LIBRARIES})
