# The library is a stack of layers, lowest first. Each layer is a static library that links
# only the layers it names, and compiles against an include tree (in the build directory)
# that holds only its own public headers and those of the layers below it: an include of a
# higher layer's header does not compile, and a call into one does not link.
#
#   util       atomic files, SQLite wrapper, random streams
#   model      team, task, solution graph, validator
#   io         YAML problem files, solution files, DOT drawings
#   generators the four applications of chapter 5
#   search     the solver interface, termination, incumbent bookkeeping, CA, RA, sensor search
#   evolve     EL (Algorithm 3)
#   chunks     harvesting, the learned store and its SQLite and PostgreSQL backends, ECA/ERA, ECA v.2, ECA3
#   exact      the flow model and CBC
#   portfolio  the registry of solvers, the hybrid portfolio, the exact solver's warm starts
#   online     a team that changes while it works: repair, accommodation, the session
#   experiment studies of chapter 5
#   service    what every front end does around the library: solve requests, the online driver,
#              the chunk exchange format
#   cluster    the processes of one mpirun: a study's runs and EL's islands spread over ranks
#   server     the planning server (`sbcorla serve`): jobs, sessions and the HTTP routes on cpp-httplib
function(sbcorla_layer name)
  cmake_parse_arguments(LAYER "" "" "SOURCES;DEPENDS;PRIVATE_LIBS" ${ARGN})
  set(tree ${CMAKE_BINARY_DIR}/layers/${name})
  file(REMOVE_RECURSE ${tree})
  file(MAKE_DIRECTORY ${tree}/sbcorla)
  set(visible ${name})
  set(deps)
  foreach(dep IN LISTS LAYER_DEPENDS)
    get_property(below GLOBAL PROPERTY SBCORLA_LAYER_VISIBLE_${dep})
    if(NOT below)
      message(FATAL_ERROR "layer ${name} depends on ${dep}, which is not defined below it")
    endif()
    list(APPEND visible ${below})
    list(APPEND deps sbcorla_${dep})
  endforeach()
  list(REMOVE_DUPLICATES visible)
  set_property(GLOBAL PROPERTY SBCORLA_LAYER_VISIBLE_${name} ${visible})
  foreach(v IN LISTS visible)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/sbcorla/${v} ${tree}/sbcorla/${v} SYMBOLIC)
  endforeach()
  add_library(sbcorla_${name} STATIC ${LAYER_SOURCES})
  target_include_directories(sbcorla_${name} PUBLIC $<BUILD_INTERFACE:${tree}>
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  target_link_libraries(sbcorla_${name} PUBLIC sbcorla_build_flags nlohmann_json::nlohmann_json ${deps}
                        PRIVATE fmt::fmt ${LAYER_PRIVATE_LIBS})
endfunction()

sbcorla_layer(util
  SOURCES util/random.cpp util/sqlite.cpp util/atomic_file.cpp util/memory.cpp
  PRIVATE_LIBS SQLite::SQLite3)
sbcorla_layer(model
  SOURCES model/team.cpp model/success_estimates.cpp model/team_solution.cpp model/solution_figures.cpp model/validator.cpp
  DEPENDS util)
sbcorla_layer(io
  SOURCES io/input_error.cpp io/yaml_fields.cpp io/json_text.cpp io/problem_reader.cpp io/problem_writer.cpp io/solution_file.cpp
          io/dot_export.cpp
  DEPENDS model util
  PRIVATE_LIBS yaml-cpp)
sbcorla_layer(generators
  SOURCES generators/application.cpp generators/app_transport.cpp generators/app_box_pushing.cpp
          generators/app_formation.cpp generators/app_limited_resource.cpp
  DEPENDS model util)
sbcorla_layer(search
  SOURCES search/termination.cpp search/solver.cpp search/incumbent.cpp search/potential_solution.cpp
          search/team_assembler.cpp search/helper_sends.cpp search/role_binding.cpp search/asymtre.cpp search/sensor_search.cpp search/sensor_moves.cpp
  DEPENDS io model util)
sbcorla_layer(evolve
  SOURCES evolve/el_params.cpp evolve/el_estimate.cpp evolve/genome_space.cpp evolve/genome.cpp evolve/fitness.cpp evolve/pruning_tables.cpp evolve/link_senders.cpp evolve/pruning.cpp
          evolve/selection.cpp evolve/duplicate_genomes.cpp evolve/island.cpp evolve/island_ring.cpp evolve/island_codec.cpp
          evolve/el_solver.cpp evolve/el_trace.cpp
  DEPENDS search
  PRIVATE_LIBS Threads::Threads)
sbcorla_layer(chunks
  SOURCES chunks/harvest.cpp chunks/chunk_check.cpp chunks/chunk_json.cpp chunks/chunk_text.cpp
          chunks/learned_store.cpp chunks/store_factory.cpp chunks/chunk_use.cpp
          chunks/sqlite/sqlite_store.cpp chunks/sqlite/chunk_tables.cpp chunks/sqlite/chunk_schema.cpp
          chunks/sqlite/chunk_relevant.cpp chunks/sqlite/chunk_prune.cpp chunks/sqlite/coalition_tables.cpp
          chunks/sqlite/evidence_table.cpp chunks/store_rows.cpp chunks/store_prune.cpp
          chunks/capability.cpp chunks/coalition.cpp chunks/coalition_parts.cpp chunks/coalition_text.cpp chunks/coalition_roles.cpp
          chunks/coalition_search.cpp chunks/chunk_library.cpp chunks/chunk_assembler.cpp chunks/eca.cpp
          chunks/eca_v2.cpp chunks/learning.cpp
  DEPENDS search)
# The PostgreSQL backend (SBCORLA_WITH_POSTGRESQL, CMakeLists.txt), registered by the factory
# when built; without it a postgresql:// location is refused with a message saying so.
if(SBCORLA_WITH_POSTGRESQL)
  target_sources(sbcorla_chunks PRIVATE chunks/postgres/pg_store.cpp chunks/postgres/pg_location.cpp
                 chunks/postgres/pg_session.cpp chunks/postgres/pg_schema.cpp chunks/postgres/pg_chunks.cpp
                 chunks/postgres/pg_coalitions.cpp)
  target_compile_definitions(sbcorla_chunks PRIVATE SBCORLA_WITH_POSTGRESQL=1)
  target_link_libraries(sbcorla_chunks PRIVATE PkgConfig::PQXX)
endif()
sbcorla_layer(exact
  SOURCES exact/flow_enumeration.cpp exact/exact_solver.cpp exact/flow_model.cpp exact/solution_flows.cpp
          exact/milp.cpp exact/lagrangian_bound.cpp exact/flow_rounding.cpp exact/restricted_flows.cpp
          exact/cost_unit.cpp exact/charged_bound.cpp exact/charge_candidates.cpp exact/charged_robot_model.cpp
          exact/team_orbits.cpp
  DEPENDS search
  PRIVATE_LIBS PkgConfig::CBC)
sbcorla_layer(portfolio
  SOURCES portfolio/registry.cpp portfolio/hybrid.cpp portfolio/warm_started_exact.cpp
  DEPENDS search evolve chunks exact
  PRIVATE_LIBS Threads::Threads)
sbcorla_layer(online
  SOURCES online/team_state.cpp online/plan_repair.cpp online/plan_change.cpp online/accommodation.cpp
          online/online_event.cpp online/online_session.cpp online/evidence_store.cpp online/scenario.cpp
          online/simulate.cpp
  DEPENDS portfolio generators io
  PRIVATE_LIBS yaml-cpp)
sbcorla_layer(experiment
  SOURCES experiment/run_spec.cpp experiment/study.cpp experiment/csv_log.cpp experiment/run_record.cpp
          experiment/execute_run.cpp experiment/runner.cpp experiment/yaml_json.cpp
          experiment/tune_spec.cpp experiment/tune_plan.cpp experiment/tune_score.cpp experiment/tune.cpp
          experiment/tune_report.cpp
  DEPENDS portfolio generators
  PRIVATE_LIBS yaml-cpp Threads::Threads)

sbcorla_layer(service
  SOURCES service/online_driver.cpp service/solve_request.cpp service/chunk_exchange.cpp service/learn_request.cpp
  DEPENDS online experiment io
  PRIVATE_LIBS Threads::Threads)

sbcorla_layer(cluster
  SOURCES cluster/mpi_world.cpp cluster/distributed_study.cpp cluster/mpi_island_exchange.cpp
  DEPENDS experiment evolve
  PRIVATE_LIBS $<$<BOOL:${SBCORLA_WITH_MPI}>:MPI::MPI_CXX>)
if(SBCORLA_WITH_MPI)
  target_compile_definitions(sbcorla_cluster PRIVATE SBCORLA_WITH_MPI)
endif()

sbcorla_layer(server
  SOURCES server/event_log.cpp server/problem_store.cpp server/job_board.cpp server/session_board.cpp
          server/http_json.cpp server/planning_server.cpp server/routes_page.cpp server/routes_problems.cpp
          server/routes_jobs.cpp server/routes_sessions.cpp server/routes_repository.cpp
  DEPENDS service
  PRIVATE_LIBS PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(sbcorla_server PRIVATE SBCORLA_SERVER_VERSION="${PROJECT_VERSION}")

# What applications link: every layer, and the whole public include tree.
add_library(sbcorla INTERFACE)
add_library(sbcorla::sbcorla ALIAS sbcorla)
target_include_directories(sbcorla INTERFACE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(sbcorla INTERFACE sbcorla_service)
