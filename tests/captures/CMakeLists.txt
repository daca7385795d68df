# Captures replayed in CI (docs/replay.md): every *.gazecap of this folder on the virtual clock
# (label unit: no ptys, no daemon process, so they also run under ASan), one in real time
# through ptys into the gazed binary (e2e), and gazereplay's own
# checks (determinism, an altered velocity caught, a bad line named, --write-golden refused).
file(GLOB gazed_captures CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.gazecap)
foreach(capture ${gazed_captures})
  get_filename_component(name ${capture} NAME_WE)
  add_test(NAME Replay.${name} COMMAND gazereplay ${capture})
  set_tests_properties(Replay.${name} PROPERTIES LABELS unit TIMEOUT 120)
endforeach()

set(check ${CMAKE_CURRENT_SOURCE_DIR}/check.sh)
# Every committed capture plots (docs/figures.md): its replay's record, every figure a PNG.
if(TARGET gazeplot)
  foreach(capture ${gazed_captures})
    get_filename_component(name ${capture} NAME_WE)
    add_test(NAME Replay.Plot.${name}
             COMMAND ${check} plot $<TARGET_FILE:gazereplay> ${capture} $<TARGET_FILE:gazeplot>)
    set_tests_properties(Replay.Plot.${name} PROPERTIES LABELS unit TIMEOUT 120)
  endforeach()
endif()
set(probe ${CMAKE_CURRENT_SOURCE_DIR}/robotalk-predictive.gazecap)
foreach(what deterministic altered badline golden valonly)
  add_test(NAME Replay.Check.${what} COMMAND ${check} ${what} $<TARGET_FILE:gazereplay> ${probe})
  set_tests_properties(Replay.Check.${what} PROPERTIES LABELS unit TIMEOUT 120)
endforeach()
# Issue 13's wirings (one controller per axis, P frames, probocom J, a fault on one axis's
# line): each replays exactly (Replay.<name> above) and a copy with one velocity changed fails.
foreach(name robotalk-per-axis robotalk-pframes probocom-joints fault-axis-flood)
  add_test(NAME Replay.Check.altered.${name}
           COMMAND ${check} altered $<TARGET_FILE:gazereplay> ${CMAKE_CURRENT_SOURCE_DIR}/${name}.gazecap)
  set_tests_properties(Replay.Check.altered.${name} PROPERTIES LABELS unit TIMEOUT 120)
endforeach()

# Real time: ptys and the gazed binary (the capture's length, 8 s).
# Compared over the first second (S, read-backs, the slews, the first velocities): later the
# capture's motor replies, which answered the live commands, no longer fit those of this run
# (docs/replay.md "Real time"). With motors.in_flight 4 the read-backs' times drift apart from
# about 1.2 s (they were 3 s with 2 in flight).
# RUN_SERIAL like every e2e test: its timing (±40 ms) must not share the cores with a parallel
# ctest's other tests (it failed in one of two fresh-clone runs under `ctest -j` without it),
# and up to three attempts (realtime.sh: a late read on a busy machine fails one attempt).
add_test(NAME Replay.Realtime.robotalk-predictive
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/realtime.sh $<TARGET_FILE:gazereplay>
                 $<TARGET_FILE:gazed> ${probe})
set_tests_properties(Replay.Realtime.robotalk-predictive PROPERTIES LABELS e2e TIMEOUT 90
                     RUN_SERIAL TRUE)

gazed_add_gtest(replay_tests SOURCES compare_test.cpp input_test.cpp LIBS gazed::replay)
