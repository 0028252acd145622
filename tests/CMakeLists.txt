find_package(GTest REQUIRED)
include(GoogleTest)

# One binary per module keeps the sanitizer and thread-sanitizer builds separable.
add_executable(wingman_sim_tests
  sim/actions_test.cc
  sim/determinism_test.cc
  sim/dynamics_test.cc
  sim/engagement_test.cc
  sim/evasion_test.cc
  sim/geometry_test.cc
  sim/initialisation_test.cc
  sim/matrix_game_test.cc
  sim/observation_test.cc
  sim/reward_test.cc
  sim/rollout_kernels_test.cc
  sim/scenario_test.cc
  sim/scripted_test.cc
  sim/shield_test.cc
)
target_link_libraries(wingman_sim_tests PRIVATE wingman::sim GTest::gtest_main)
target_include_directories(wingman_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(wingman_sim_tests DISCOVERY_TIMEOUT 60)

add_executable(wingman_ladder_tests ladder/ratings_test.cc)
target_link_libraries(wingman_ladder_tests PRIVATE wingman::ladder GTest::gtest_main)
gtest_discover_tests(wingman_ladder_tests DISCOVERY_TIMEOUT 60)

add_executable(wingman_config_tests config/config_test.cc config/strict_number_test.cc)
target_link_libraries(wingman_config_tests PRIVATE wingman::config GTest::gtest_main)
target_compile_definitions(wingman_config_tests PRIVATE WINGMAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(wingman_config_tests DISCOVERY_TIMEOUT 60)

add_executable(wingman_io_tests
  io/acmi_writer_test.cc
  io/atomic_file_test.cc
  io/plot_test.cc
  io/replay_html_test.cc
  io/run_folder_test.cc
  io/summary_json_test.cc
  io/table_test.cc
  io/trajectory_csv_test.cc
)
target_link_libraries(wingman_io_tests PRIVATE wingman::io nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(wingman_io_tests DISCOVERY_TIMEOUT 60)

add_executable(wingman_cli_tests cli/commands_test.cc cli/compare_test.cc cli/eval_test.cc cli/golden_test.cc cli/hostile_input_test.cc cli/either_side_test.cc cli/ladder_test.cc cli/output_folder_test.cc
  cli/policy_spec_test.cc cli/simulate_test.cc)
if(WINGMAN_WITH_TORCH)
  target_sources(wingman_cli_tests PRIVATE cli/recipe_test.cc cli/train_test.cc)  # training: LibTorch
endif()
target_link_libraries(wingman_cli_tests PRIVATE wingman_cli nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(wingman_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(wingman_cli_tests PRIVATE
  WINGMAN_BINARY="$<TARGET_FILE:wingman>" WINGMAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(wingman_cli_tests wingman)
gtest_discover_tests(wingman_cli_tests DISCOVERY_TIMEOUT 60)

# The replay and environment tests need no LibTorch: they also run under ThreadSanitizer.
add_executable(wingman_dist_tests dist/communicator_test.cc)
target_link_libraries(wingman_dist_tests PRIVATE wingman::dist GTest::gtest_main)
gtest_discover_tests(wingman_dist_tests DISCOVERY_TIMEOUT 60)

add_executable(wingman_rl_core_tests rl/agent_env_test.cc rl/compute_platform_test.cc rl/onednn_matmul_test.cc rl/data_parallel_test.cc rl/dense_mlp_test.cc rl/duel_env_test.cc rl/panel_kernels_test.cc rl/model_file_test.cc rl/rate_limiter_test.cc rl/replay_test.cc rl/stage_files_test.cc
  rl/provenance_test.cc rl/shield_teacher_test.cc rl/stage_coordinator_test.cc rl/sum_tree_test.cc rl/team_env_test.cc rl/weights_file_test.cc)
target_link_libraries(wingman_rl_core_tests PRIVATE wingman::rl_core GTest::gtest_main Threads::Threads)
target_compile_definitions(wingman_rl_core_tests PRIVATE WINGMAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(wingman_rl_core_tests DISCOVERY_TIMEOUT 60)

if(WINGMAN_WITH_TORCH)
  add_executable(wingman_rl_tests rl/actor_test.cc rl/dense_mlp_libtorch_test.cc rl/learner_test.cc rl/mlp_pass_test.cc rl/team_policy_test.cc rl/trainer_test.cc)
  target_include_directories(wingman_rl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(wingman_rl_tests PRIVATE wingman::rl nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(wingman_rl_tests PRIVATE WINGMAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(wingman_rl_tests PRIVATE -Wno-shadow -Wno-conversion -Wno-pedantic -Wno-unused-parameter)
  gtest_discover_tests(wingman_rl_tests DISCOVERY_TIMEOUT 120)
  # the replay viewer in headless Chromium (web/test), against pages this build's wingman writes;
  # not in the sanitizer builds, whose wingman is the same code slowed down
  if(NOT WINGMAN_SANITIZE)
    add_test(NAME Viewer.Browser COMMAND ${WINGMAN_NODE} --test ${PROJECT_SOURCE_DIR}/web/test/browser.test.mjs
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Viewer.Browser PROPERTIES TIMEOUT 300 ENVIRONMENT
      "WINGMAN_BINARY=$<TARGET_FILE:wingman>;WINGMAN_TEST_OUT=${CMAKE_BINARY_DIR}/viewer-test")
  endif()
  # the data-parallel learner and the collectives as ranks of mpirun jobs of 2 and 3,
  # on loopback (shared memory), oversubscribed on a small machine; as root, OpenMPI
  # asks for its run-as-root variables
  if(WINGMAN_WITH_MPI)
    add_executable(wingman_mpi_tests dist/mpi_main.cc dist/mpi_communicator_test.cc dist/mpi_learner_test.cc)
    target_link_libraries(wingman_mpi_tests PRIVATE wingman::rl wingman::dist GTest::gtest)
    target_include_directories(wingman_mpi_tests PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_options(wingman_mpi_tests PRIVATE -Wno-shadow -Wno-conversion -Wno-pedantic -Wno-unused-parameter)
    set(WINGMAN_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl=self,vader;OMPI_MCA_oob_tcp_if_include=lo;OMPI_MCA_rmaps_base_oversubscribe=1")
    foreach(ranks 2 3)
      add_test(NAME Mpi.Ranks${ranks} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:wingman_mpi_tests>)
      set_tests_properties(Mpi.Ranks${ranks} PROPERTIES TIMEOUT 120 ENVIRONMENT "${WINGMAN_MPI_ENV}")
    endforeach()
    # distributed eval = one-process eval; data-parallel training; a failing and a killed rank; a recipe
    add_test(NAME Mpi.Cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/mpi_cli.sh $<TARGET_FILE:wingman> ${PROJECT_SOURCE_DIR} ${MPIEXEC_EXECUTABLE})
    set_tests_properties(Mpi.Cli PROPERTIES TIMEOUT 600 ENVIRONMENT "${WINGMAN_MPI_ENV}")
  endif()
  # SIGKILL at random points of a training run, then --resume, many times over
  add_test(NAME Trainer.KillAndResume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/kill_resume.sh $<TARGET_FILE:wingman> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Trainer.KillAndResume PROPERTIES TIMEOUT 300)
  # a run owns its folder: two trainings into one, reruns, an eval into a training, --force,
  # a failing checkpoint write, SIGTERM/SIGINT/SIGKILL and --resume (docs/run-folders.md)
  add_test(NAME Cli.RunFolders COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/run_folders.sh $<TARGET_FILE:wingman> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Cli.RunFolders PROPERTIES TIMEOUT 300)
  # research/red_losses.py over a small eval, its replays, and a replay that does not match
  add_test(NAME Research.RedLosses COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/research/red_losses.sh $<TARGET_FILE:wingman> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Research.RedLosses PROPERTIES TIMEOUT 300)
  # research/compare_setups.py over two small evals, its exact test, and its errors
  add_test(NAME Research.CompareSetups COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/research/compare_setups.sh $<TARGET_FILE:wingman> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Research.CompareSetups PROPERTIES TIMEOUT 300)
  # scripts/ablation_table.py on hand-made winrates.json, and its errors
  add_test(NAME Scripts.AblationTable COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/ablation_table.sh ${PROJECT_SOURCE_DIR})
  # scripts/results_doc.py on hand-made winrates.json: the README block, docs/results.md, its errors
  add_test(NAME Scripts.ResultsDoc COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/results_doc.sh ${PROJECT_SOURCE_DIR})
  # research/seed_table.py on hand-made winrates.json of two seeds, and its errors
  add_test(NAME Research.SeedTable COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/research/seed_table.sh ${PROJECT_SOURCE_DIR})
  # research/endgames.py on hand-made records with known endgames, and its errors
  add_test(NAME Research.Endgames COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/research/endgames.sh ${PROJECT_SOURCE_DIR})
  # research/paired_cells.py on hand-made records, its exact sign test, and its errors
  add_test(NAME Research.PairedCells COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/research/paired_cells.sh ${PROJECT_SOURCE_DIR})
  # research/roles_in_training.sh on a tiny budget: both set-ups, their evals, the table, a rerun
  add_test(NAME Research.RolesInTraining COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/research/roles_in_training.sh $<TARGET_FILE:wingman> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Research.RolesInTraining PROPERTIES TIMEOUT 300)
endif()

add_executable(wingman_team_tests team/allocation_test.cc team/assignment_solver_test.cc)
target_link_libraries(wingman_team_tests PRIVATE wingman::team GTest::gtest_main)
target_include_directories(wingman_team_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(wingman_team_tests DISCOVERY_TIMEOUT 60)

# The shipped models are the bytes their provenance describes (the main job checks the same).
add_test(NAME ShippedModels.MatchSha256Sums COMMAND sha256sum --check --quiet SHA256SUMS
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/models)

# the viewer's own logic (web/src/replay_data.js) in Node, no browser
add_test(NAME Viewer.ReplayData COMMAND ${WINGMAN_NODE} --test ${PROJECT_SOURCE_DIR}/web/test/replay_data.test.mjs)

# the Python package (tests/python, pytest from Debian): one ctest per test file
if(TARGET wingman_python)
  file(GLOB WINGMAN_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${WINGMAN_PYTHON_TESTS})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME Python.${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Python.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;WINGMAN_BINARY=$<TARGET_FILE:wingman>;PYTHONDONTWRITEBYTECODE=1"
      RESOURCE_LOCK wingman_build_python)
  endforeach()
  # pip install . (pyproject.toml, setup.py) into a fresh venv, from this build; it re-runs CMake
  # in this build folder, so no test that imports build/python runs beside it
  add_test(NAME Python.PipInstall COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/pip_install.sh ${PROJECT_SOURCE_DIR}
    ${CMAKE_BINARY_DIR} ${Python3_EXECUTABLE})
  set_tests_properties(Python.PipInstall PROPERTIES TIMEOUT 600 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1"
    RESOURCE_LOCK wingman_build_python)
endif()
