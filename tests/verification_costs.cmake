# verification_costs.cmake — included by ctest after the discovered gtest cases (tests/CMakeLists.txt):
# the COST of the long verification tests, their seconds on one core in the CI run of session 14, so that
# `ctest -j2` schedules the longest first. Only the order depends on these numbers, never a result.
set_tests_properties(Tang.EfgFollowsTangAtTheCjSpeed2374 Tang.EfgFollowsTangAbove1200
                     Tang.EfgFollowsTangBelow600 PROPERTIES COST 180)
set_tests_properties(Fracture.ConjugateGatherKeepsTheForcesWorkEqualToTheStressWork PROPERTIES COST 163)
set_tests_properties(Dynamic.MovingStepLoadAmplificationAndRing PROPERTIES COST 162)
set_tests_properties(Dynamic.CjTaylorLoadAtTheNotchStation PROPERTIES COST 129)
set_tests_properties(Plastic.PulledTubeFollowsUniaxialReference PROPERTIES COST 111)
set_tests_properties(Dynamic.PinnedTubeSwingsAtTimoshenkosFrequencyAndClampedFaster PROPERTIES COST 130)
set_tests_properties(Dynamic.SpringEndedTubeSwingsAtTheSpringBeamsFrequency PROPERTIES COST 100)
set_tests_properties(Dynamic.BreathingFrequencyFreeShortTube PROPERTIES COST 52)
set_tests_properties(Dynamic.FreeVibrationWithThroughWallInertiaConservesEnergyOver20000Steps PROPERTIES COST 140)
set_tests_properties(Tang.ThroughWallInertiaFollowsTangWithScaledRotaryInertia PROPERTIES COST 90)
set_tests_properties(Dynamic.ThroughWallInertiaIsStableWithPinnedEnds PROPERTIES COST 70)
