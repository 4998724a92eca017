hilrig_module(NAME autonomy_planning
  SOURCES
    src/axis_profile.cpp
    src/axis_solver.cpp
    src/brake.cpp
    src/check_profile.cpp
    src/free_plateau_axis.cpp
    src/polynomial_roots.cpp
    src/synchronized_axis.cpp
    src/time_optimal_axis.cpp
    src/trajectory.cpp
    src/mpc.cpp
  DEPENDS firmware_bridge_params)
