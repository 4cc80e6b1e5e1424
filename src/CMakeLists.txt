# Each module adds its sources to the `thor` library.
add_subdirectory(core)
add_subdirectory(data)
add_subdirectory(envs)
add_subdirectory(nn)
add_subdirectory(algos)
add_subdirectory(exp)
add_subdirectory(report)
add_subdirectory(tabular)
