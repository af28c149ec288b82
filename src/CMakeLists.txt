add_library(sbcorla
  model/team.cpp
  model/team_solution.cpp
  model/solution_figures.cpp
  model/validator.cpp
  io/input_error.cpp
  io/yaml_fields.cpp
  io/problem_reader.cpp
  io/problem_writer.cpp
  io/solution_file.cpp
  io/dot_export.cpp
  apps/application.cpp
  apps/app_transport.cpp
  apps/app_box_pushing.cpp
  apps/app_formation.cpp
  apps/app_limited_resource.cpp
  search/termination.cpp
  search/solver.cpp
  search/potential_solution.cpp
  search/team_assembler.cpp
  search/asymtre.cpp
  search/registry.cpp
  search/hybrid.cpp
  evolve/el_params.cpp
  evolve/genome_space.cpp
  evolve/genome.cpp
  evolve/fitness.cpp
  evolve/pruning.cpp
  evolve/selection.cpp
  evolve/el_solver.cpp
  evolve/el_trace.cpp
  chunks/harvest.cpp
  chunks/chunk_json.cpp
  chunks/chunk_text.cpp
  chunks/repository.cpp
  chunks/chunk_library.cpp
  chunks/chunk_assembler.cpp
  chunks/eca.cpp
  experiment/run_spec.cpp
  experiment/study.cpp
  experiment/csv_log.cpp
  experiment/run_record.cpp
  experiment/execute_run.cpp
  experiment/runner.cpp
  util/random.cpp
  util/sqlite.cpp
  util/atomic_file.cpp
)
add_library(sbcorla::sbcorla ALIAS sbcorla)
target_include_directories(sbcorla PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sbcorla PUBLIC sbcorla_build_flags nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp fmt::fmt SQLite::SQLite3 Threads::Threads)

