# Tests mirror the source tree. Each directory registers its tests with one line each:
#   rotorstudy_test(<name> SOURCES <files...> LIBS <targets...> LABELS fast|slow)
include(GoogleTest)
# The PostgreSQL server programs the cluster tests start (tests/support/postgres_cluster.h).
set(ROTORSTUDY_PG_BINDIR "/usr/lib/postgresql/15/bin" CACHE PATH "PostgreSQL server programs")
function(rotorstudy_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main rotorstudy_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    ROTORSTUDY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROTORSTUDY_BINARY="$<TARGET_FILE:rotorstudy>")
  add_test(NAME ${name} COMMAND ${name})
  if(NOT ARG_LABELS)
    message(FATAL_ERROR "test ${name} needs LABELS fast or slow")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  if(ARG_TIMEOUT)
    set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  endif()
endfunction()

# Layering: nothing under engine/ includes the store, the CLI or SQLite.
add_test(NAME layering COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS fast)

file(GLOB_RECURSE test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
