# Command-line programs of ARCHITECTURE.md.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# Perception: deckland_estimate (ARCHITECTURE.md) and deckland_demo_views (scripts/demo's preview).
find_package(VISP REQUIRED COMPONENTS visp_core visp_io)
foreach(tool deckland_estimate deckland_demo_views)
  add_executable(${tool} ${tool}.cpp)
  target_link_libraries(${tool} PRIVATE deckland::deckland CLI11::CLI11 nlohmann_json::nlohmann_json
                                        ${VISP_LIBRARIES})
  target_include_directories(${tool} SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
  target_compile_options(${tool} PRIVATE -Wall -Wextra)
  set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${DECKLAND_TOOLS_DIR})
  install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
