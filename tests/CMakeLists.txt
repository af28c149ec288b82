find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per area keeps rebuilds small; every test gets the paths it reads.
add_library(sbcorla_test_support STATIC support/paths.cpp support/random_problem.cpp support/brute_force.cpp support/fixtures.cpp
            support/store_locations.cpp support/child_process.cpp)
target_link_libraries(sbcorla_test_support PUBLIC sbcorla GTest::gtest fmt::fmt)
target_include_directories(sbcorla_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(SBCORLA_WITH_POSTGRESQL)
  target_sources(sbcorla_test_support PRIVATE support/pg_scratch.cpp)
  target_link_libraries(sbcorla_test_support PUBLIC PkgConfig::PQXX)
  target_compile_definitions(sbcorla_test_support PUBLIC SBCORLA_WITH_POSTGRESQL=1)
endif()
target_compile_definitions(sbcorla_test_support PUBLIC
  SBCORLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SBCORLA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  SBCORLA_CLI="$<TARGET_FILE:sbcorla_cli>")

function(sbcorla_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sbcorla_test_support GTest::gtest_main GTest::gmock fmt::fmt)
  add_dependencies(${name} sbcorla_cli)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# The PostgreSQL server of the tests (support/pg_server.sh): started once by the fixture
# pg_server before the tests that need it (ctest -R selects it too), on a free port of
# 127.0.0.1 in a temporary directory, and stopped after them, also when they fail. Without
# a server binary it starts none and the tests skip, printing why.
set(SBCORLA_PG_STATE ${CMAKE_BINARY_DIR}/test-pg)
if(SBCORLA_WITH_POSTGRESQL)
  add_test(NAME pg_server.start COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/pg_server.sh start ${SBCORLA_PG_STATE})
  add_test(NAME pg_server.stop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/pg_server.sh stop ${SBCORLA_PG_STATE})
  set_tests_properties(pg_server.start PROPERTIES FIXTURES_SETUP pg_server TIMEOUT 120)
  set_tests_properties(pg_server.stop PROPERTIES FIXTURES_CLEANUP pg_server TIMEOUT 120)
endif()

# A test executable some of whose tests use the tests' PostgreSQL server.
function(sbcorla_pg_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sbcorla_test_support GTest::gtest_main GTest::gmock fmt::fmt)
  add_dependencies(${name} sbcorla_cli)
  if(SBCORLA_WITH_POSTGRESQL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED pg_server
                         ENVIRONMENT "SBCORLA_TEST_PG_STATE=${SBCORLA_PG_STATE}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

sbcorla_test(test_model test_model.cpp)
sbcorla_test(test_termination test_termination.cpp)
sbcorla_test(test_param_table test_param_table.cpp)
sbcorla_test(test_registry test_registry.cpp)
target_link_libraries(test_registry PRIVATE sbcorla_cli_lib)  # the toy solver runs through the command in-process
sbcorla_test(test_service test_service.cpp)
sbcorla_test(test_conformance test_conformance.cpp)
sbcorla_test(test_problem_reader test_problem_reader.cpp)
sbcorla_test(test_validator test_validator.cpp)
sbcorla_test(test_solution_file test_solution_file.cpp)
sbcorla_test(test_validator_properties test_validator_properties.cpp)
sbcorla_test(test_applications test_applications.cpp)
sbcorla_test(test_cli test_cli.cpp)
sbcorla_test(test_cli_files test_cli_files.cpp test_interrupted_writes.cpp)
sbcorla_test(test_cli_messages test_cli_messages.cpp)
sbcorla_test(test_examples test_examples.cpp)
sbcorla_test(test_brute_force test_brute_force.cpp)
sbcorla_test(test_search test_search.cpp)
sbcorla_test(test_search_optimality test_search_optimality.cpp)
sbcorla_test(test_team_assembler test_team_assembler.cpp)
sbcorla_test(test_el_params test_el_params.cpp)
sbcorla_test(test_chunks test_chunks.cpp)
sbcorla_test(test_repository test_repository.cpp)
sbcorla_pg_test(test_store_contract test_store_contract.cpp test_store_import.cpp test_store_factory.cpp)
# PostgreSQL repositories beyond the contract: errors, schema versions, locks (also in the
# sanitizer trees), and many learner processes, one killed, the server restarted (the
# normal build only: processes and a server of their own take time under the sanitizers).
if(SBCORLA_WITH_POSTGRESQL)
  sbcorla_pg_test(test_pg_store test_pg_store.cpp)
  if(NOT SBCORLA_SANITIZE)
    add_executable(pg_learner pg_learner.cpp)
    target_link_libraries(pg_learner PRIVATE sbcorla)
    target_include_directories(pg_learner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    sbcorla_pg_test(test_pg_learners test_pg_learners.cpp)
    sbcorla_pg_test(test_pg_cli test_pg_cli.cpp)
    add_dependencies(test_pg_learners pg_learner)
    target_compile_definitions(test_pg_learners PRIVATE SBCORLA_PG_LEARNER="$<TARGET_FILE:pg_learner>")
  endif()
endif()
sbcorla_test(test_repository_index test_repository_index.cpp test_repository_prune.cpp)
# Read-only and locked repositories, rows of foreign writers (issue 36); SqliteStore itself to
# force an immutable open.
sbcorla_test(test_repository_access test_repository_access.cpp test_stored_rows.cpp)
target_include_directories(test_repository_access PRIVATE ${PROJECT_SOURCE_DIR}/src/chunks)
sbcorla_test(test_evolve_operators test_evolve_operators.cpp)
sbcorla_test(test_el test_el.cpp)
sbcorla_test(test_el_islands test_el_islands.cpp support/el_one_population.cpp)
target_include_directories(test_el_islands PRIVATE ${PROJECT_SOURCE_DIR}/src/evolve)
sbcorla_test(test_el_equivalence test_el_equivalence.cpp)
target_include_directories(test_el_equivalence PRIVATE ${PROJECT_SOURCE_DIR}/src/evolve)
sbcorla_test(test_eca test_eca.cpp)
sbcorla_test(test_capability test_capability.cpp)
sbcorla_test(test_coalitions test_coalitions.cpp)
sbcorla_test(test_coalition_parts test_coalition_parts.cpp)
target_include_directories(test_coalition_parts PRIVATE ${PROJECT_SOURCE_DIR}/src/chunks)
sbcorla_test(test_hybrid test_hybrid.cpp)
sbcorla_test(test_scale_budget test_scale_budget.cpp)
sbcorla_test(test_exact test_exact.cpp)
sbcorla_test(test_min_success test_min_success.cpp)
sbcorla_test(test_lagrangian test_lagrangian.cpp)
target_include_directories(test_lagrangian PRIVATE ${PROJECT_SOURCE_DIR}/src/exact)
sbcorla_test(test_restricted_flows test_restricted_flows.cpp)
target_include_directories(test_restricted_flows PRIVATE ${PROJECT_SOURCE_DIR}/src/exact)
sbcorla_test(test_charged_bound test_charged_bound.cpp)
target_include_directories(test_charged_bound PRIVATE ${PROJECT_SOURCE_DIR}/src/exact)
sbcorla_test(test_eca_v2 test_eca_v2.cpp)
sbcorla_test(test_sensor_search test_sensor_search.cpp)
sbcorla_test(test_experiment test_experiment.cpp)
sbcorla_test(test_tune test_tune.cpp)
sbcorla_test(test_online test_online.cpp test_online_cli.cpp)
sbcorla_test(test_simulate test_simulate.cpp)
sbcorla_test(test_chunk_evidence test_chunk_evidence.cpp)
# The planning server, started in-process on a free loopback port and called over HTTP.
sbcorla_test(test_server server/server_fixture.cpp server/test_server_safety.cpp server/test_server_jobs.cpp
             server/test_server_sessions.cpp server/test_server_openapi.cpp)
target_link_libraries(test_server PRIVATE sbcorla_server PkgConfig::HTTPLIB yaml-cpp)

# The layers are enforced by the build (src/CMakeLists.txt): a higher layer's headers are
# not on a lower layer's include path. Two probes compile a file with the search layer's
# include tree: one includes a lower layer's header and must build, one includes the exact
# layer's and must not.
foreach(probe search_includes_model search_includes_exact)
  add_library(layer_probe_${probe} OBJECT EXCLUDE_FROM_ALL layers/${probe}.cpp)
  target_link_libraries(layer_probe_${probe} PRIVATE sbcorla_search)
  add_test(NAME Layers.${probe} COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layer_probe_${probe})
  set_tests_properties(Layers.${probe} PROPERTIES RESOURCE_LOCK layer_probes)
endforeach()
set_tests_properties(Layers.search_includes_exact PROPERTIES WILL_FAIL TRUE)

# EL's islands over MPI ranks: `mpirun -np 2|3 sbcorla solve/learn --islands 4` against one
# process (skipped without mpirun or in a build without MPI).
if(EXISTS /usr/bin/python3)
  add_test(NAME cluster.mpi_islands COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cluster/mpi_islands_test.py
           $<TARGET_FILE:sbcorla_cli> "${SBCORLA_WITH_MPI}")
  set_tests_properties(cluster.mpi_islands PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 RESOURCE_LOCK mpirun)
endif()

# The experiment plots (Debian's python3 with python3-matplotlib; skipped without matplotlib).
if(EXISTS /usr/bin/python3)
  add_test(NAME plot_experiments COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_experiments_test.py
           ${PROJECT_SOURCE_DIR})
  set_tests_properties(plot_experiments PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The Python module's pytest suite (tests/python), one test per file, against the module in
# the build tree and the command beside it (tests compare with it). Nothing is written to
# the source tree (no .pytest_cache, no __pycache__).
if(SBCORLA_PYTHON_MODULE)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(no_pytest)
    message(STATUS "sbcorla: the Python tests need pytest for ${Python3_EXECUTABLE} (Debian: python3-pytest)")
  else()
    file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
    foreach(file IN LISTS python_tests)
      get_filename_component(name ${file} NAME_WE)
      add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
               WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
      set_tests_properties(python.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
        "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SBCORLA_CLI=$<TARGET_FILE:sbcorla_cli>;PYTHONDONTWRITEBYTECODE=1")
      if(name STREQUAL "test_postgres" AND SBCORLA_WITH_POSTGRESQL)
        set_tests_properties(python.${name} PROPERTIES FIXTURES_REQUIRED pg_server)
        set_property(TEST python.${name} APPEND PROPERTY ENVIRONMENT "SBCORLA_TEST_PG_STATE=${SBCORLA_PG_STATE}")
      endif()
    endforeach()
  endif()
endif()

# `sbcorla serve` as a process (tests/server/test_serve_process.py: signals, options, slow
# clients) and a short round of the load test (bench/server_load.py), with Debian's python3.
if(EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import pytest" RESULT_VARIABLE no_system_pytest OUTPUT_QUIET ERROR_QUIET)
  if(no_system_pytest)
    message(STATUS "sbcorla: the server's process tests need pytest for /usr/bin/python3 (Debian: python3-pytest)")
  else()
    add_test(NAME server.process COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
             ${CMAKE_CURRENT_SOURCE_DIR}/server/test_serve_process.py)
    set_tests_properties(server.process PROPERTIES TIMEOUT 300 ENVIRONMENT
      "SBCORLA_CLI=$<TARGET_FILE:sbcorla_cli>;PYTHONDONTWRITEBYTECODE=1")
  endif()
  # Under AddressSanitizer resident memory is mostly its quarantine of freed blocks: not compared.
  set(load_memory_tolerance 0.5)
  if(SBCORLA_SANITIZE)
    set(load_memory_tolerance 100)
  endif()
  add_test(NAME server.load_quick COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/server_load.py
           --cli $<TARGET_FILE:sbcorla_cli> --jobs 12 --clients 4 --limit 0.3 --bad 100 --drop 6 --rounds 2
           --memory-tolerance ${load_memory_tolerance})
  set_tests_properties(server.load_quick PROPERTIES TIMEOUT 300)
endif()

# Studies over MPI ranks (tests/cluster): mpirun against one process, with Debian's python3;
# in a build without MPI, the refusal to run as one of several ranks.
if(EXISTS /usr/bin/python3 AND NOT no_system_pytest)
  set(with_mpi 0)
  if(SBCORLA_WITH_MPI)
    set(with_mpi 1)
  endif()
  add_test(NAME cluster.mpi_study COMMAND /usr/bin/python3 -m pytest -q -rs -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_mpi_study.py)
  set_tests_properties(cluster.mpi_study PROPERTIES TIMEOUT 300 RESOURCE_LOCK mpirun ENVIRONMENT
    "SBCORLA_CLI=$<TARGET_FILE:sbcorla_cli>;SBCORLA_WITH_MPI=${with_mpi};PYTHONDONTWRITEBYTECODE=1")
endif()

# The web page's browser tests (tests/browser, web/README.md), one test per file: node's test
# runner drives Debian's Chromium, headless, through playwright-core (web/node_modules), each
# file against a server of its own. The normal build only (not the sanitizer trees); skipped
# without node, `npm ci` in web/, or /usr/bin/chromium.
if(NOT SBCORLA_SANITIZE)
  find_program(SBCORLA_NODE NAMES node nodejs)
  set(browser_missing "")
  if(NOT SBCORLA_NODE)
    string(APPEND browser_missing " node")
  endif()
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules/playwright-core)
    string(APPEND browser_missing " web/node_modules (npm ci in web/)")
  endif()
  if(NOT EXISTS /usr/bin/chromium)
    string(APPEND browser_missing " /usr/bin/chromium (Debian: chromium)")
  endif()
  if(browser_missing)
    message(STATUS "sbcorla: the browser tests are skipped: missing${browser_missing}")
    add_test(NAME browser COMMAND sh -c "echo 'browser tests skipped: missing${browser_missing}'; exit 77")
    set_tests_properties(browser PROPERTIES SKIP_RETURN_CODE 77)
  else()
    file(GLOB browser_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/browser/*.test.mjs)
    foreach(file IN LISTS browser_tests)
      get_filename_component(name ${file} NAME)
      string(REGEX REPLACE "\\.test\\.mjs$" "" name ${name})
      add_test(NAME browser_${name} COMMAND ${SBCORLA_NODE} --test ${file}
               WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/browser)
      set_tests_properties(browser_${name} PROPERTIES TIMEOUT 180 RESOURCE_LOCK browser ENVIRONMENT
        "SBCORLA_CLI=$<TARGET_FILE:sbcorla_cli>;SBCORLA_WEB_ROOT=${CMAKE_BINARY_DIR}/web;SBCORLA_ARTIFACTS=${CMAKE_BINARY_DIR}/test-artifacts/browser")
    endforeach()
  endif()
endif()
