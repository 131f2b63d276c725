# The Python tools beside `clastic` (each runs with /usr/bin/python3 and Debian's h5py, numpy,
# matplotlib): clastic-plot (tools/plot, docs/plotting.md) and clastic-upgrade-records
# (tools/upgrade_records.py, docs/records.md "Layout versions"). Installed in PREFIX/bin; in the
# build tree linked into app/, so that they sit beside `clastic` there as they do installed.
add_subdirectory(plot)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/app)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/upgrade_records.py
     ${PROJECT_BINARY_DIR}/app/clastic-upgrade-records SYMBOLIC)
install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/upgrade_records.py DESTINATION ${CMAKE_INSTALL_BINDIR}
        RENAME clastic-upgrade-records)
