target_sources(thor PRIVATE
  check.cc
  comm.cc
  config_fields.cc
  data_files.cc
  dir_lock.cc
  file_io.cc
  format.cc
  json_config.cc
  logger.cc
  memory.cc
  number_text.cc
  product_blocking.cc
  progress.cc
  rng.cc
  run_dir.cc
  stats.cc
  thread_pool.cc
)
# the MPI communicator only when the build has MPI; nothing above core/comm.cc sees mpi.h
# (MPI's headers on comm_mpi.cc alone, so that the rest compiles as in a build without MPI)
if(THOR_HAVE_MPI)
  target_sources(thor PRIVATE comm_mpi.cc)
  set_source_files_properties(comm_mpi.cc TARGET_DIRECTORY thor PROPERTIES
                              INCLUDE_DIRECTORIES "${MPI_C_INCLUDE_DIRS}" COMPILE_OPTIONS "${MPI_C_COMPILE_OPTIONS}")
  target_link_libraries(thor PRIVATE ${MPI_C_LIBRARIES})
  set_source_files_properties(comm.cc TARGET_DIRECTORY thor PROPERTIES COMPILE_DEFINITIONS THOR_HAVE_MPI=1)
else()
  set_source_files_properties(comm.cc TARGET_DIRECTORY thor PROPERTIES COMPILE_DEFINITIONS THOR_HAVE_MPI=0)
endif()
