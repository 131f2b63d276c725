# Per-call micro-benchmark of the MCC step (docs/constitutive.md quotes its figures).
add_executable(bench_mcc bench_mcc.cpp)
target_link_libraries(bench_mcc PRIVATE clastic::constitutive benchmark::benchmark)
clastic_warnings(bench_mcc)
