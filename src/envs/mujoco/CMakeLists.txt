# The MuJoCo tasks, compiled into `thor` itself (not a separate thor_mujoco library): the built-in list in
# src/envs/builtin.cc calls RegisterMujocoEnvs, and the tasks derive from thor's Env, so a separate static
# library would depend on thor and thor on it (a cycle). THOR_WITH_MUJOCO=1 tells dependants they exist.
find_package(mujoco REQUIRED)
# Debian's libmujoco-dev 2.2.2 exports /usr/include/libqhull_r/ as an include directory of mujoco::mujoco
# without depending on libqhull-dev; CMake refuses imported targets with missing include paths, and the
# public MuJoCo headers do not need qhull, so keep only the directories that exist.
get_target_property(thor_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(thor_mujoco_existing_includes "")
foreach(dir IN LISTS thor_mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND thor_mujoco_existing_includes "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${thor_mujoco_existing_includes}")
target_sources(thor PRIVATE
  bare_stepping.cc
  builtin.cc
  hopper.cc
  inverted_double_pendulum.cc
  inverted_pendulum.cc
  mujoco_env.cc
  swimmer.cc
)
target_link_libraries(thor PUBLIC mujoco::mujoco)
target_compile_definitions(thor PUBLIC THOR_WITH_MUJOCO=1)

# Model files: found at run time in <prefix>/share/thor/assets/mujoco next to an installed binary.
include(GNUInstallDirs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/mujoco/ DESTINATION ${CMAKE_INSTALL_DATADIR}/thor/assets/mujoco
        FILES_MATCHING PATTERN "*.xml")
