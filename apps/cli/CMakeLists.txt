# The command as a library (the fuzz target runs it in-process) and the binary around it.
add_library(sbcorla_cli_lib STATIC run_cli.cpp interrupt.cpp file_plan.cpp open_repository.cpp validators.cpp
            cmd_check.cpp cmd_generate.cpp cmd_potential.cpp cmd_solve.cpp cmd_chunks.cpp cmd_learn.cpp
            cmd_experiment.cpp cmd_params.cpp cmd_online.cpp cmd_simulate.cpp cmd_serve.cpp solver_flags.cpp run_guard.cpp solver_options.cpp
            draw_solution.cpp cmd_tune.cpp study_progress.cpp)
target_include_directories(sbcorla_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sbcorla_cli_lib PUBLIC sbcorla sbcorla_server sbcorla_cluster CLI11::CLI11 fmt::fmt)
target_compile_definitions(sbcorla_cli_lib PRIVATE SBCORLA_VERSION="${PROJECT_VERSION}"
                           SBCORLA_WEB_ROOT="${CMAKE_BINARY_DIR}/web")  # where the web page is bundled
add_executable(sbcorla_cli main.cpp)
set_target_properties(sbcorla_cli PROPERTIES OUTPUT_NAME sbcorla)
target_link_libraries(sbcorla_cli PRIVATE sbcorla_cli_lib)
