# Command-line programs of docs/architecture.md. They land in ${DECKLAND_TOOLS_DIR} (build/bin).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_package(VISP REQUIRED COMPONENTS visp_core visp_io visp_detection visp_vision)

# deckland_add_tool(name source... [LIBS lib...]): a program in build/bin, installed to bin/ (and,
# with ROS, to the package's lib directory for rosrun: the top CMakeLists.txt, DECKLAND_TOOLS).
function(deckland_add_tool name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE deckland::deckland CLI11::CLI11 ${ARG_LIBS})
  target_include_directories(${name} SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${DECKLAND_TOOLS_DIR})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set_property(GLOBAL APPEND PROPERTY DECKLAND_TOOLS ${name})
endfunction()

deckland_add_tool(deckland_pad deckland_pad.cpp LIBS PNG::PNG ${VISP_LIBRARIES})
# The reference of config/landing.yaml's keys (docs/landing_config.md) from their tables.
deckland_add_tool(deckland_config_reference deckland_config_reference.cpp)


# Perception: deckland_estimate (docs/architecture.md) and deckland_demo_views (scripts/demo's preview).
deckland_add_tool(deckland_estimate deckland_estimate.cpp LIBS nlohmann_json::nlohmann_json ${VISP_LIBRARIES})
deckland_add_tool(deckland_demo_views deckland_demo_views.cpp LIBS nlohmann_json::nlohmann_json ${VISP_LIBRARIES})
