# Planner Arena (Debian's ompl-plannerarena, the R/Shiny app) on a study database, driven by
# headless Chromium: tests/plannerarena/run_test.sh (packages: setup.sh; playwright-core from npm
# into the build folder). Label e2e (the Release build only) and plannerarena.
add_test(NAME plannerarena_client COMMAND bash ${CMAKE_SOURCE_DIR}/tests/plannerarena/run_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(plannerarena_client PROPERTIES LABELS "e2e;plannerarena" TIMEOUT 1800 PROCESSORS 2)
