hilrig_test(NAME rig_vehicle_test
  SOURCES rotor_mixer_test.cpp battery_test.cpp flight_controller_test.cpp matrice100_test.cpp
          platform_ride_test.cpp determinism_test.cpp
  DEPENDS rig_vehicle rig_world test_support
  LABELS unit)
hilrig_benchmark(NAME bench_world
  SOURCES bench_world.cpp
  DEPENDS rig_vehicle rig_world rig_clock)
if(TARGET bench_world)
  target_compile_definitions(bench_world PRIVATE HILRIG_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
