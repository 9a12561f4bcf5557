# SPDX-License-Identifier: MIT
# The tests that take 2 s or more (measured: `ctest --test-dir build/release -j2`, 2 cores): they
# get the label "slow" beside their binary's, and `ctest --preset fast` (-LE slow) leaves them
# out. Included by ctest after the discovered tests (tests/CMakeLists.txt, TEST_INCLUDE_FILES).
# ctest ignores a name here that matches no test: after renaming a slow test, rename it here
# (`ctest -N -L slow` lists what is labelled).
set_tests_properties(
  ApartmentNeighbourhood.SweepsTakenUpFromALooseSolveReachTheConvergedSolution
  ApartmentNeighbourhood.WhatLeavesIsCountedOverEveryLinkToANodeOutside
  OperatorApartment.RandomCandidatesMatchForwardSolves
  OperatorScene.ColumnsEqualAForwardAnalysisOfOneLuminaire
  OperatorScene.LowRankImportanceStaysWithinItsTolerance
  TwoRoomScene.ErrorAgainstPatchSize
  TwoRoomScene.ErrorShrinksWithEpsilon
  TwoRoomScene.ErrorSplitsIntoSolveAndGather
  TwoRoomScene.HierarchicalMatchesTheDenseReference
  TwoRoomScene.LightCacheSetAsideComesBackBitForBit
  TwoRoomScene.LinksRefinedForALightingServeItsScaledCopyAndLightingsHalfAnOctaveCoarser
  TwoRoomScene.RefinementForTheLightReducesTheWorstError
  PROPERTIES LABELS "transport;slow")
set_tests_properties(
  Cli.AnalyzeApartmentWritesJsonAndCsv
  Cli.DesignLayoutReanalysesToTheSameNumbers
  Cli.DesignSearchesAgainARoomThatFailsOnGlare
  Cli.DesignWithNowhereToSetArraysAsideWarnsAndDesignsTheSame
  Cli.OperatorBuildsThenLoadsItsCache
  CliIfc.DesignAutoMeetsEveryRoomOfFzkHausAndAnalyzeAgrees
  CliIfc.LightPassesOpenDoorsOnly
  CliIfc.StoreyOfFzkHausIsAnalysedAndDesignedWithTheRestsLight
  CliIfc.UnknownStoreyOrRoomIsAnErrorListingTheModelsNames
  DesignGoal.GoalLayoutIsMetByFewerLightsRefinedJointly
  DesignGoal.PaintedRegionsGetTheirLuxAndTheCurveRecordsTheRun
  IfcExport.BadExportsWriteNothing
  IfcExport.DuplexIfc2x3FixturesAreFlowTerminalsThatRoundTrip
  IfcExport.FzkHausFixturesAreReadBackByWebIfcAndAnalyseAsTheLayout
  IfcExport.TheStatedColourTemperatureIsWritten
  ReportCli.PdfCsvAndJsonAgreeAndAPassingProjectExitsZero
  PROPERTIES LABELS "cli;slow")
set_tests_properties(
  CoverageIndexExact.MatchesNaiveReference
  CoverageKMeans.IndicesBuiltOnSeveralThreadsMatchOneBuiltAlone
  CoverageKMeans.IsReproducibleAndRecallsTheNearest
  PROPERTIES LABELS "optimize;slow")
set_tests_properties(
  GlareEstimate.RatesTheAnalysedLayoutAsTheAnalysisDidAndFollowsTheOutput
  InterreflectionReference.ApartmentRoomsMatchThePathTracer
  InterreflectionReference.FzkHausRoomsMatchThePathTracerThroughTheStairVoid
  Study.GlareObserversAreSavedAndRated
  PROPERTIES LABELS "study;slow")
