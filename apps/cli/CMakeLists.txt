add_executable(sbcorla_cli main.cpp interrupt.cpp cmd_check.cpp cmd_generate.cpp cmd_potential.cpp cmd_solve.cpp cmd_chunks.cpp cmd_learn.cpp cmd_experiment.cpp cmd_params.cpp el_options.cpp run_guard.cpp)
set_target_properties(sbcorla_cli PROPERTIES OUTPUT_NAME sbcorla)
target_link_libraries(sbcorla_cli PRIVATE sbcorla CLI11::CLI11 fmt::fmt)
