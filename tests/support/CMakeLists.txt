rotorstudy_test(support_postgres_cluster_test SOURCES postgres_cluster_test.cc LABELS "cluster;fast")
target_compile_definitions(support_postgres_cluster_test PRIVATE
  ROTORSTUDY_PG_BINDIR="${ROTORSTUDY_PG_BINDIR}")
