# The fuzz targets: fuzz/<name>.cc each, with seeds in fuzz/corpus/<name>/ and the inputs of
# past findings in fuzz/regressions/<name>/. Shared by fuzz/CMakeLists.txt (libFuzzer
# binaries) and fuzz/replay.cmake (replay tests of the normal build).
set(KYTOON_FUZZ_TARGETS namelist_deck dynalist_deck scenario_file mode_cards csv_file sweep_mode study_file)
