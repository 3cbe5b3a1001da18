twmock_bench(bench_particle_resampling SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_particle_resampling.cpp
             LIBS pipelines_campaign)
