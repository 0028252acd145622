cmake_minimum_required(VERSION 3.20)
project(wingman VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the Python module links the static libraries
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WINGMAN_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(WINGMAN_BUILD_BENCH "Build the Google Benchmark suite" ${PROJECT_IS_TOP_LEVEL})
option(WINGMAN_WITH_TORCH "Build the LibTorch learner (wingman::rl); OFF leaves the simulator, writers and CLI" ON)
set(WINGMAN_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread")
option(WINGMAN_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)
option(WINGMAN_BUILD_PYTHON "Build the wingman Python module (pybind11, for Debian's python3)" ON)
option(WINGMAN_WITH_MPI "Join MPI jobs that mpirun starts (OpenMPI from Debian): data-parallel train, distributed eval" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# PIC alone keeps GCC's semantic interposition, which stops it inlining calls between
# exported functions: the simulator ran 1.3-1.4x slower (docs/speed.md, bench/compare.sh).
# Nothing here is interposed at run time, so the promise costs nothing.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()
if(WINGMAN_SANITIZE)
  add_compile_options(-fsanitize=${WINGMAN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${WINGMAN_SANITIZE})
endif()
if(WINGMAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WINGMAN_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
# oneDNN, the learner's GEMMs (rl/onednn_matmul.h): Debian's libdnnl-dev. Found by
# hand: its CMake config asks for OpenCL (the package's GPU runtime), which we do not use.
find_package(OpenMP REQUIRED)  # oneDNN's runtime: rl/onednn_matmul.cc sets its thread count
find_library(DNNL_LIBRARY dnnl REQUIRED)
find_path(DNNL_INCLUDE_DIR dnnl.hpp REQUIRED)
add_library(DNNL::dnnl SHARED IMPORTED)
set_target_properties(DNNL::dnnl PROPERTIES IMPORTED_LOCATION ${DNNL_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${DNNL_INCLUDE_DIR})

# --- wingman::sim: the simulator core. No LibTorch, no I/O. --------------------
add_library(wingman_sim
  src/sim/actions.cc
  src/sim/dynamics.cc
  src/sim/engagement.cc
  src/sim/evasion.cc
  src/sim/events.cc
  src/sim/geometry.cc
  src/sim/initialisation.cc
  src/sim/matrix_game.cc
  src/sim/observation.cc
  src/sim/policy.cc
  src/sim/reward.cc
  src/sim/rng.cc
  src/sim/rollout_kernels.cc
  src/sim/scenario.cc
  src/sim/scripted.cc
  src/sim/shield.cc
)
add_library(wingman::sim ALIAS wingman_sim)
target_include_directories(wingman_sim PUBLIC src)
target_link_libraries(wingman_sim PRIVATE fmt::fmt)
# No FMA contraction: the SIMD rollouts then do the scalar reference's arithmetic to the bit.
target_compile_options(wingman_sim PRIVATE -ffp-contract=off)
string(TOLOWER "${CMAKE_SYSTEM_PROCESSOR}" wingman_processor)
if(wingman_processor MATCHES "^(x86_64|amd64)$")
  # one translation unit per instruction set, chosen at run time (sim/rollout_kernels.h);
  # libmvec is glibc's vector math (the lanes' sin, cos, acos and exp)
  target_sources(wingman_sim PRIVATE src/sim/rollout_kernels_avx2.cc src/sim/rollout_kernels_avx512.cc)
  target_compile_definitions(wingman_sim PRIVATE WINGMAN_SIMD_KERNELS=1)
  set_source_files_properties(src/sim/rollout_kernels_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(src/sim/rollout_kernels_avx512.cc PROPERTIES COMPILE_OPTIONS "-mavx512f")
  target_link_libraries(wingman_sim PRIVATE mvec)
endif()

# --- wingman::dist: the collectives of a multi-process job; MPI when mpirun started it. No LibTorch.
add_library(wingman_dist
  src/dist/communicator.cc
  src/dist/mpi.cc
)
add_library(wingman::dist ALIAS wingman_dist)
target_include_directories(wingman_dist PUBLIC src)
target_link_libraries(wingman_dist PRIVATE fmt::fmt)
if(WINGMAN_WITH_MPI)
  enable_language(C)  # FindMPI probes the C bindings with the C compiler
  find_package(MPI COMPONENTS C)
  if(NOT MPI_C_FOUND)
    message(FATAL_ERROR "OpenMPI not found: run scripts/setup.sh (openmpi-bin, libopenmpi-dev), or configure with -DWINGMAN_WITH_MPI=OFF")
  endif()
  target_link_libraries(wingman_dist PRIVATE MPI::MPI_C)
  # the C API only: OpenMPI's mpi.h would pull in the deprecated C++ bindings
  target_compile_definitions(wingman_dist PRIVATE WINGMAN_WITH_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

# --- wingman::rl_core: replay, training environments, the trained policies'
# inference, stage files. No LibTorch.
add_library(wingman_rl_core
  src/rl/agent_env.cc
  src/rl/compute_platform.cc
  src/rl/data_parallel.cc
  src/rl/dense_layer.cc
  src/rl/dense_mlp.cc
  src/rl/duel_env.cc
  src/rl/model_archive.cc
  src/rl/model_file.cc
  src/rl/network_policy.cc
  src/rl/onednn_matmul.cc
  src/rl/panel_kernels.cc
  src/rl/provenance.cc
  src/rl/rate_limiter.cc
  src/rl/replay.cc
  src/rl/shield_teacher.cc
  src/rl/stage_coordinator.cc
  src/rl/stage_files.cc
  src/rl/sum_tree.cc
  src/rl/team_env.cc
  src/rl/team_policy.cc
  src/rl/weights_file.cc
)
add_library(wingman::rl_core ALIAS wingman_rl_core)
target_link_libraries(wingman_rl_core PUBLIC wingman::sim wingman::team wingman::dist nlohmann_json::nlohmann_json
  PRIVATE wingman::io fmt::fmt spdlog::spdlog DNNL::dnnl OpenMP::OpenMP_CXX)
# the commit a model's provenance names, checked at every build (cmake/commit.cmake)
add_custom_target(wingman_commit_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/wingman_commit.h
          -P ${PROJECT_SOURCE_DIR}/cmake/commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/wingman_commit.h)
add_dependencies(wingman_rl_core wingman_commit_header)
target_include_directories(wingman_rl_core PRIVATE ${CMAKE_BINARY_DIR}/generated)

# --- wingman::team: role and target allocation (paper Table I). No LibTorch.
add_library(wingman_team
  src/team/allocation.cc
  src/team/assignment_solver.cc
)
add_library(wingman::team ALIAS wingman_team)
target_link_libraries(wingman_team PUBLIC wingman::sim)

# --- wingman::ladder: ratings from cross-play results (Bradley-Terry / Elo with
# bootstrap intervals). Plain numbers: no simulator, no LibTorch.
add_library(wingman_ladder src/ladder/ratings.cc)
add_library(wingman::ladder ALIAS wingman_ladder)
target_include_directories(wingman_ladder PUBLIC src)

# --- wingman::config: TOML presets, validation, --set overrides. ---------------
add_library(wingman_config
  src/config/config.cc
  src/config/learner.cc
  src/config/strict_number.cc
)
add_library(wingman::config ALIAS wingman_config)
target_link_libraries(wingman_config PUBLIC wingman::sim PRIVATE tomlplusplus::tomlplusplus fmt::fmt)

# --- the browser viewer (web/), bundled by esbuild and linked into wingman::io. --
find_program(WINGMAN_NODE node)
if(NOT WINGMAN_NODE)
  message(FATAL_ERROR "Node.js not found: the replay viewer (web/) is bundled at build time; run scripts/setup.sh")
endif()
file(GLOB WINGMAN_VIEWER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/src/*)
set(WINGMAN_VIEWER_BUNDLE ${CMAKE_BINARY_DIR}/viewer/viewer.js)
add_custom_command(
  OUTPUT ${WINGMAN_VIEWER_BUNDLE}
  COMMAND ${WINGMAN_NODE} ${PROJECT_SOURCE_DIR}/web/build.mjs --out ${WINGMAN_VIEWER_BUNDLE}
  DEPENDS ${PROJECT_SOURCE_DIR}/web/build.mjs ${PROJECT_SOURCE_DIR}/web/package-lock.json ${WINGMAN_VIEWER_SOURCES}
  COMMENT "Bundling the replay viewer (web/) with esbuild"
  VERBATIM)
add_custom_target(wingman_viewer_bundle DEPENDS ${WINGMAN_VIEWER_BUNDLE})
set_source_files_properties(src/io/viewer_bundle.cc PROPERTIES
  OBJECT_DEPENDS ${WINGMAN_VIEWER_BUNDLE}
  COMPILE_DEFINITIONS "WINGMAN_VIEWER_BUNDLE=\"${WINGMAN_VIEWER_BUNDLE}\"")

# --- wingman::io: writers for recordings (CSV, JSON, Tacview ACMI, gnuplot, HTML). ---
add_library(wingman_io
  src/io/acmi_writer.cc
  src/io/atomic_file.cc
  src/io/plot.cc
  src/io/recording_files.cc
  src/io/replay_html.cc
  src/io/run_folder.cc
  src/io/table.cc
  src/io/summary_json.cc
  src/io/trajectory_csv.cc
  src/io/viewer_bundle.cc
)
add_dependencies(wingman_io wingman_viewer_bundle)
# the version and the commit (generated/wingman_commit.h, at every build) a run records in its manifest
set_source_files_properties(src/io/run_folder.cc PROPERTIES COMPILE_DEFINITIONS "WINGMAN_VERSION=\"${PROJECT_VERSION}\"")
add_dependencies(wingman_io wingman_commit_header)
target_include_directories(wingman_io PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_library(wingman::io ALIAS wingman_io)
target_link_libraries(wingman_io PUBLIC wingman::sim PRIVATE nlohmann_json::nlohmann_json fmt::fmt)

# --- wingman::rl: the LibTorch learner (the only code that includes torch). ----
if(WINGMAN_WITH_TORCH)
  find_package(Torch REQUIRED)
  add_library(wingman_rl
    src/rl/actor.cc
    src/rl/adam_step.cc
    src/rl/learner.cc
    src/rl/learner_checkpoint.cc
    src/rl/model_io.cc
    src/rl/mlp_pass.cc
    src/rl/q_network.cc
    src/rl/trainer.cc
  )
  add_library(wingman::rl ALIAS wingman_rl)
  target_link_libraries(wingman_rl PUBLIC wingman::rl_core wingman::team wingman::config wingman::io ${TORCH_LIBRARIES}
    PRIVATE fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)
  # torch's headers trip our stricter warnings
  target_compile_options(wingman_rl PRIVATE -Wno-shadow -Wno-conversion -Wno-pedantic -Wno-unused-parameter)
endif()

# --- the command-line tool. ----------------------------------------------------
add_library(wingman_cli
  src/cli/config_command.cc
  src/cli/errors.cc
  src/cli/eval.cc
  src/cli/eval_report.cc
  src/cli/ladder.cc
  src/cli/model_command.cc
  src/cli/output_folder.cc
  src/cli/simulate.cc
  src/cli/policy_spec.cc
)
target_link_libraries(wingman_cli PUBLIC wingman::sim wingman::team wingman::config wingman::io wingman::dist
  wingman::ladder wingman::rl_core CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
if(WINGMAN_WITH_TORCH)
  target_sources(wingman_cli PRIVATE src/cli/compare.cc src/cli/recipe.cc src/cli/train.cc)
  target_link_libraries(wingman_cli PUBLIC wingman::rl)
  target_compile_definitions(wingman_cli PUBLIC WINGMAN_WITH_TORCH=1)
  target_compile_options(wingman_cli PRIVATE -Wno-shadow -Wno-conversion -Wno-pedantic -Wno-unused-parameter)
endif()
add_executable(wingman src/cli/main.cc)
target_link_libraries(wingman PRIVATE wingman_cli)

# --- the Python package: python/wingman around the _wingman extension, in build/python/.
if(WINGMAN_WITH_TORCH AND WINGMAN_BUILD_PYTHON AND NOT WINGMAN_SANITIZE AND NOT WINGMAN_FUZZ)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, whose numpy and torch the package uses
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(wingman_python MODULE src/python/module.cc)
  set_target_properties(wingman_python PROPERTIES OUTPUT_NAME _wingman
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/wingman)
  target_link_libraries(wingman_python PRIVATE wingman_cli)
  target_compile_options(wingman_python PRIVATE -Wno-shadow -Wno-conversion -Wno-pedantic -Wno-unused-parameter)
  file(GLOB WINGMAN_PYTHON_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/wingman/*.py)
  set(WINGMAN_PYTHON_COPIES)
  foreach(f ${WINGMAN_PYTHON_FILES})
    get_filename_component(name ${f} NAME)
    set(copy ${CMAKE_BINARY_DIR}/python/wingman/${name})
    add_custom_command(OUTPUT ${copy} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${copy} DEPENDS ${f})
    list(APPEND WINGMAN_PYTHON_COPIES ${copy})
  endforeach()
  add_custom_target(wingman_python_files ALL DEPENDS ${WINGMAN_PYTHON_COPIES})
  add_dependencies(wingman_python wingman_python_files)
endif()

if(WINGMAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WINGMAN_BUILD_BENCH AND NOT WINGMAN_SANITIZE AND NOT WINGMAN_FUZZ)
  add_subdirectory(bench)
endif()
if(WINGMAN_FUZZ)
  add_subdirectory(fuzz)
endif()
