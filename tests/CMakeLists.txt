# One test executable per module, mirroring the source tree. Every test is labelled "fast" or
# "slow" (2 s or more on this 2-core machine): `ctest -L fast` (or `-LE slow`) runs the quick ones.
include(GoogleTest)

# vfit_add_test(NAME SOURCES … LIBS … [SLOW gtest-pattern…]): the SLOW patterns (e.g.
# "Cusick.*") are labelled slow, the rest fast.
function(vfit_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;SLOW" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main vfit_warnings)
  set(props TIMEOUT 600)
  if(T_SLOW)
    list(JOIN T_SLOW ":" slow)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${slow}" PROPERTIES ${props} LABELS slow)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${slow}" PROPERTIES ${props} LABELS fast)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props} LABELS fast)
  endif()
endfunction()

vfit_add_test(test_core SOURCES core/test_mesh.cpp core/test_mesh_io.cpp core/test_atomic_file.cpp core/test_folder_lock.cpp core/test_npy.cpp core/test_json_fields.cpp core/test_points_under_cloth.cpp LIBS vfit::core)
vfit_add_test(test_body SOURCES body/test_target.cpp body/test_body_model.cpp body/test_measurements.cpp
              body/test_body_fit.cpp body/test_body_dataset.cpp LIBS vfit::body vfit::render
              SLOW BodyFit.RefusesRequestsOutsideTheModel BodyDataset.DeterministicFromTheSeed)
vfit_add_test(test_patterns SOURCES patterns/test_pattern.cpp patterns/test_panel_mesh.cpp LIBS vfit::patterns)
vfit_add_test(test_sim SOURCES sim/test_energies.cpp sim/test_cloth_sim.cpp sim/test_drape.cpp sim/test_cusick.cpp sim/test_static_equilibrium.cpp sim/test_cantilever.cpp sim/test_welding.cpp sim/test_self_intersections.cpp sim/test_untangle.cpp
              LIBS vfit::sim vfit::body SLOW Cusick.* CoarseToFineDrape.* SmallAndLarge/CoarseDrape.* Continuation.* SkirtDrape.* SelfContact.* ClothSim.BendingSolvesTakeTheExactStepsOrComeToTheSameRest Cantilever.BendingLengthRuleRecoversTheFabricsBendingLength)
target_compile_definitions(test_sim PRIVATE VFIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
vfit_add_test(test_linalg SOURCES linalg/test_linalg.cpp LIBS vfit::linalg)
vfit_add_test(test_render SOURCES render/test_render.cpp LIBS vfit::render)
vfit_add_test(test_learn SOURCES learn/test_learn.cpp LIBS vfit::learn)
vfit_add_test(test_refine SOURCES refine/test_refine.cpp LIBS vfit::refine vfit::sim vfit::body)
vfit_add_test(test_fit SOURCES fit/test_fit.cpp LIBS vfit::fit vfit::sim vfit::learn vfit::pipeline)
vfit_add_test(test_pipeline SOURCES pipeline/test_pipeline.cpp LIBS vfit::pipeline
              SLOW Continuation.* DrapeDataset.AResumedRunSkipsFinishedDrapesAndRedoesTheRestIdentically
                   DrapeDataset.AReferenceOnADatasetBodyIsPartOfTheFolder)
target_compile_definitions(test_pipeline PRIVATE VFIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The CLI on bad inputs (issue 17): exit code 1, a clear message, nothing written.
add_test(NAME Cli.BadInputsFailCleanly COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_bad_input.sh $<TARGET_FILE:vfit> ${CMAKE_SOURCE_DIR})
set_tests_properties(Cli.BadInputsFailCleanly PROPERTIES TIMEOUT 600 LABELS slow)
add_test(NAME Cli.VersionNamesTheBuiltRevision COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/version_revision.sh $<TARGET_FILE:vfit> ${CMAKE_SOURCE_DIR})
set_tests_properties(Cli.VersionNamesTheBuiltRevision PROPERTIES LABELS fast)
# Install and export (issue 16): cmake --install into a temporary prefix, a consumer project built
# against it with find_package(vfit).
add_test(NAME Install.ConsumerBuildsAgainstAnInstalledPrefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(Install.ConsumerBuildsAgainstAnInstalledPrefix PROPERTIES TIMEOUT 600 LABELS slow)
# The Python module (issue 16), with pytest, when it is built.
if(TARGET vfit_python)
  add_test(NAME Python.Module COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Module PROPERTIES TIMEOUT 600 LABELS slow
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VFIT=$<TARGET_FILE:vfit>;VFIT_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endif()
# A real single-node Slurm (issue 16): the drape array, merge, train, scancel and resume.
# Skipped (exit 77) where Slurm or munge is missing or cannot start.
add_test(NAME Slurm.ArrayMergesToTheSerialDatasetAndResumesAfterScancel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm.sh $<TARGET_FILE:vfit> ${CMAKE_SOURCE_DIR})
set_tests_properties(Slurm.ArrayMergesToTheSerialDatasetAndResumesAfterScancel PROPERTIES TIMEOUT 900 LABELS slow SKIP_RETURN_CODE 77)
# The fitting page (issue 15): a fixture that trains the dress's four sizes on 6 bodies, the API
# tests (pytest), and a real browser (headless Chromium + puppeteer-core; skipped without them).
set(VFIT_WEB_TEST_DIR ${CMAKE_BINARY_DIR}/test-web)
add_test(NAME Web.Rules COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web/make_rules.sh $<TARGET_FILE:vfit> ${CMAKE_SOURCE_DIR} ${VFIT_WEB_TEST_DIR})
set_tests_properties(Web.Rules PROPERTIES FIXTURES_SETUP web_rules TIMEOUT 900 LABELS slow)
if(Python3_EXECUTABLE)
  add_test(NAME Web.Api COMMAND ${Python3_EXECUTABLE} -m pytest -q -s -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/web/test_serve.py)
  set_tests_properties(Web.Api PROPERTIES FIXTURES_REQUIRED web_rules TIMEOUT 600 LABELS slow
    ENVIRONMENT "VFIT=$<TARGET_FILE:vfit>;VFIT_WEB_RULES=${VFIT_WEB_TEST_DIR}/rules;VFIT_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endif()
add_test(NAME Web.Browser COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web/test_browser.sh $<TARGET_FILE:vfit> ${CMAKE_SOURCE_DIR}
                                   ${VFIT_WEB_TEST_DIR}/rules ${VFIT_WEB_TEST_DIR}/page.png)
set_tests_properties(Web.Browser PROPERTIES FIXTURES_REQUIRED web_rules TIMEOUT 600 LABELS slow SKIP_RETURN_CODE 77)
# Mutation fuzzing of the readers (issue 17): a few seconds per reader here; bench/fuzz.sh runs longer.
add_executable(fuzz_readers fuzz/fuzz_readers.cpp)
target_link_libraries(fuzz_readers PRIVATE vfit::learn vfit::patterns vfit::sim vfit::body vfit_warnings)
add_test(NAME Fuzz.Readers COMMAND fuzz_readers --runs 4000 --seed 1 --regressions ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions)
set_tests_properties(Fuzz.Readers PROPERTIES TIMEOUT 600 LABELS slow)
