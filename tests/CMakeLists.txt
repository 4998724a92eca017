# One subfolder per module under test, mirroring the source tree.
find_package(GTest REQUIRED)
include(GoogleTest)
hilrig_add_module_folders()
hilrig_add_label_targets()
hilrig_write_fuzzer_list()
