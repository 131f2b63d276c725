# tools/upgrade_records.py (docs/records.md, "Layout versions"): converts layout-1 records of each
# kind without changing a value, and the committed reference records are layout 2.
add_test(NAME tools.upgrade_records
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_upgrade_records.py
                 --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(tools.upgrade_records PROPERTIES TIMEOUT 60)
