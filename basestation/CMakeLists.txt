# The base station: field frame and GNSS correction broadcast. Each subfolder is
# one library (or program) target; see cmake/HilrigTargets.cmake.
hilrig_add_module_folders()
