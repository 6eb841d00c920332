# SPDX-License-Identifier: MIT
# Read by ctest after the discovered test cases (TEST_INCLUDE_FILES): the longest cases start first,
# so that a fresh build directory (no Testing/Temporary/CTestCostData.txt yet: CI, a new clone)
# does not end its run with one core busy on a long case and the other idle. COST is seconds as
# measured in Release on an idle 2-core machine; ctest refines it from its own timings afterwards.
foreach(entry IN ITEMS
        "Parallel.ReproduceIsBitIdenticalForOneAndTwoJobs 34"
        "PreslidingEvidence.BreakAwayForceOfTheClassicLuGreSetUnderForceRamps 17"
        "Sweep.MpirunStoppedBySigtermOrKilledThenResumedGivesTheSameTable 17"
        "PreslidingFit.ReportedStandardErrorsCoverTheTruthOverManySeeds 13"
        "Seed001Studies.QuickRunsWriteReportsAndResultsWithStableKeys 10"
        "Cli.ReproduceFeedDriveStudiesQuick 6"
        "HardeningCsv.MillionPointsAreBinnedAndFast 5")
  separate_arguments(entry)
  list(GET entry 0 name)
  list(GET entry 1 cost)
  set_tests_properties(${name} PROPERTIES COST ${cost})
endforeach()
