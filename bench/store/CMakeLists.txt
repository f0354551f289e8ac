rotorstudy_bench(store_bench SOURCES store_bench.cc LIBS rotorstudy_app rotorstudy_store rotorstudy_engine SQLite::SQLite3)
add_dependencies(store_bench rotorstudy)
