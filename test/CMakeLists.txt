find_package(GTest REQUIRED)
include(GoogleTest)

# The real scans (unlabelled meshes) live beside the source tree, in ../shared/data/real; a test
# that needs one fails when it is missing.
set(PCL_DECORATION_REAL_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/real" CACHE PATH
    "Folder of the real scans the tests read (zenobia_right_forearm.ply, ...)")

# PCL headers compile slowly on two cores: keep the test binaries few, one per area.
#   pcl_decoration_add_test(<binary> <label> SOURCES <files> [ACCURACY <tests>] [TOOLS <tests>]
#                           [LONG <tests>])
# (<tests>: gtest filter patterns, Suite.Name or with *).
# Every test is labelled with its area <label> (ctest -L / -LE); the ones ACCURACY matches also with
# `accuracy` (sweeps of a stage or the pipeline over many full-size clouds against accuracy bars;
# under the sanitizers they run their first cases only, see test_support.h's sweepCases), the ones
# TOOLS matches with `tools` (they run the built programs). Those two kinds are the long ones: a
# high COST makes ctest -j start them first on a fresh clone (no CTestCostData.txt yet) instead of
# leaving one to run alone at the end; the tools first, since their option sweeps
# (RobustnessTools.*OptionValues, hundreds of tool runs) are the longest of the Release run. LONG
# marks other tests as long as those (a stage on every awkward cloud, a parameter sweep): they come
# last in the binary's discovery order, and without a COST would start after everything else.
# Every test runs with OpenMP's passive wait policy: ctest -j runs two tests (each with a thread
# per core) on two cores, and a thread that spins at a barrier while its partner is descheduled
# burns the other test's CPU. Passive waiting takes a third of the time for a tool on a small cloud
# under such load and changes no result (docs/design.md §4, testing).
set(PCL_DECORATION_TEST_ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

function(pcl_decoration_add_test name label)
  cmake_parse_arguments(arg "" "" "SOURCES;ACCURACY;TOOLS;LONG" ${ARGN})
  string(JOIN ":" arg_ACCURACY ${arg_ACCURACY})
  string(JOIN ":" arg_TOOLS ${arg_TOOLS})
  string(JOIN ":" arg_LONG ${arg_LONG})
  add_executable(${name} ${arg_SOURCES})
  # The test binaries' own code (fixtures, references, checks) compiles at -O1 in every build type:
  # it does little of the work, and -O1 compiles it a quarter faster than Release's -O3 (docs/design.md
  # §4, testing); the library and the tools it tests keep the build's flags.
  target_compile_options(${name} PRIVATE -O1)
  target_link_libraries(${name} PRIVATE pcl_decoration pcl_decoration_io pcl_decoration_visualization GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PCL_DECORATION_BINARY_DIR="${PROJECT_BINARY_DIR}"
    PCL_DECORATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PCL_DECORATION_REAL_DATA_DIR="${PCL_DECORATION_REAL_DATA_DIR}")
  # One discovery per kind (disjoint gtest filters); the labels are set by a file ctest reads after
  # the discovered tests (gtest_discover_tests' PROPERTIES cannot carry a list of labels).
  set(labels "")
  set(others "")
  if(arg_ACCURACY)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${arg_ACCURACY}" TEST_LIST ${name}_accuracy
                         PROPERTIES TIMEOUT 900 COST 1000 ENVIRONMENT ${PCL_DECORATION_TEST_ENVIRONMENT})
    string(APPEND labels "if(${name}_accuracy)\n  set_tests_properties(\${${name}_accuracy} PROPERTIES LABELS \"${label};accuracy\")\nendif()\n")
    set(others "${arg_ACCURACY}")
  endif()
  if(arg_TOOLS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${arg_TOOLS}-${others}" TEST_LIST ${name}_tools
                         PROPERTIES TIMEOUT 900 COST 2000 ENVIRONMENT ${PCL_DECORATION_TEST_ENVIRONMENT})
    string(APPEND labels "if(${name}_tools)\n  set_tests_properties(\${${name}_tools} PROPERTIES LABELS \"${label};tools\")\nendif()\n")
    set(others "${others}:${arg_TOOLS}")
  endif()
  if(arg_LONG)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${arg_LONG}-${others}" TEST_LIST ${name}_long
                         PROPERTIES TIMEOUT 900 COST 1500 ENVIRONMENT ${PCL_DECORATION_TEST_ENVIRONMENT})
    string(APPEND labels "if(${name}_long)\n  set_tests_properties(\${${name}_long} PROPERTIES LABELS \"${label}\")\nendif()\n")
    set(others "${others}:${arg_LONG}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${others}" TEST_LIST ${name}_other
                       PROPERTIES TIMEOUT 900 ENVIRONMENT ${PCL_DECORATION_TEST_ENVIRONMENT})
  string(APPEND labels "if(${name}_other)\n  set_tests_properties(\${${name}_other} PROPERTIES LABELS \"${label}\")\nendif()\n")
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake" "${labels}")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
endfunction()

# Foundation: generator, evaluation, pictures.
# The fork's density bar measures the generator's uniformity on 150k points (the same generator
# code runs under the sanitizers in the other SyntheticLimbFork tests, on fewer points).
pcl_decoration_add_test(test_foundation foundation SOURCES test_synthetic_limb.cpp test_evaluation.cpp
  ACCURACY SyntheticLimbFork.DensityIsUniformOnTheMainLimbTheBranchAndTheCrotch LimbGraft.RealBareLimb
  TOOLS Evaluation.ToolPrintsJsonAndRefusesBadInput)
pcl_decoration_add_test(test_visualization visualization SOURCES test_render.cpp
  TOOLS Render.ToolRendersUnlabelledCloudAndRefusesMissingInput)

# The installed package is found and used by an outside project.
add_test(NAME InstallConsumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(InstallConsumer PROPERTIES TIMEOUT 900 LABELS "install" COST 500
  ENVIRONMENT ${PCL_DECORATION_TEST_ENVIRONMENT})
# The Python module from the installed prefix: the segment tool's labels bit for bit, its keywords
# and errors, and the Open3D example (python/, examples/python/).
if(TARGET pcl_decoration_python)
  add_test(NAME PythonModule
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_module_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${PCL_DECORATION_PYTHON_EXECUTABLE})
  set_tests_properties(PythonModule PROPERTIES TIMEOUT 300 LABELS "install;python" COST 500
    ENVIRONMENT ${PCL_DECORATION_TEST_ENVIRONMENT})
endif()
pcl_decoration_add_test(test_profiles profiles SOURCES test_profiles.cpp)
pcl_decoration_add_test(test_medial_axis medial_axis SOURCES test_medial_axis.cpp
  ACCURACY MedialAxis.AccuracyOnGeneratorLimbs)
# DenseNoisyScanSmoothsTheNoiseAway: the smoothed heights' spread and the error on a 400k-point
# noisy scan (accuracy); its one-thread rerun is HeightRefinement.DeterministicAnyThreadCount's
# check, which runs under the sanitizers.
pcl_decoration_add_test(test_base_surface base_surface SOURCES test_base_surface.cpp
  ACCURACY BSplineSurface.FollowsTheTrueBackgroundOnEveryPreset HeightRefinement.TrueCentrelineAlsoNearTheFloor
           HeightRefinement.PresetsWithinThreeHundredthsOfTheLabellingFloor
           HeightRefinement.FreshVariationsWithinThreeHundredthsOfTheFloor
           HeightRefinement.DenseNoisyScanSmoothsTheNoiseAway HeightRefinement.DenseScanErrorDoesNotGrowWithTheDensity)
# PipelineRefined.Real*: the labels of the real scans (100k points each) under an equivalent
# encoding or skeleton, checks of accuracy; the same stages run under the sanitizers on every
# synthetic limb, awkward cloud and file of the other tests.
pcl_decoration_add_test(test_segmentation segmentation SOURCES test_segmentation.cpp
  ACCURACY Pipeline.ArmPresetMeetsTarget Pipeline.OtherDecoratedPresetsMeetTarget Pipeline.BeadsPresetMeetsTarget
           Pipeline.PlainTubeIsAlmostNeverFlagged Pipeline.VariationsNotTunedOn
           PipelineRefined.DecoratedPresetsWithinTheLabellingFloor PipelineRefined.PlainTubeAlmostNeverFlagged
           PipelineRefined.VariationsNotTunedOn PipelineRefined.GraftedReal*
           PipelineRefined.Real* PipelineRefined.ForkedLimb*
           PipelineRefined.BareReal* PipelineRefined.TemplateSampleSeedsTheWholeCloud
           ChunkedSegmentation.ALongArmInSlabsWithinHalfAPercentOfTheOnePieceRun)
pcl_decoration_add_test(test_robustness robustness SOURCES test_robustness.cpp test_robustness_tools.cpp test_invariants.cpp
  TOOLS RobustnessTools.*
  LONG Robustness.EveryStageOnEveryAwkwardCloud RobustnessParameters.Pipeline RobustnessParameters.MedialAxisEstimation
       Invariants.EveryStageIsIdenticalAcrossRunsAndThreadCounts Invariants.RigidMotionAndUniformScaleChangeAtMostHalfAPercent)
# The hole-filling target tests are accuracy bars (density, coverage, volume within 15 %) on
# full-size presets. Under the sanitizers the filling on scan holes runs in
# HoleFilling.SameOutputForAnyThreadCount (the elliptic scan with holes, 30k points), and the tool
# test fills and meshes a 40k arm.
pcl_decoration_add_test(test_hole_filling hole_filling SOURCES test_hole_filling.cpp
  ACCURACY HoleFilling.ArmMeetsTheTargets HoleFilling.ArmInMillimetresOtherSeedMeetsTheTargets
           HoleFilling.ThinBandsMeetTheTargets HoleFilling.EllipticUnevenScanWithHolesMeetsTheTargets
  TOOLS HoleFilling.ToolWritesFilledAndParts)
