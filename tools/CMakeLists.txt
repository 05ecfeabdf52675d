# tools/: the pipeline as a library (calib), the bench loops (bench), and the
# handeye executable (cli).
add_subdirectory(calib)
add_subdirectory(bench)
add_subdirectory(cli)
